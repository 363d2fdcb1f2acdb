/* Full-screen triangle: one fragment per lighting sample. */
void main()
{
  gl_Position = vec4(pos, 0.0, 1.0);
}
