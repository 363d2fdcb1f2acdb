/* One triangle covering the screen; the fragment stage finds each pixel's direction. */
void main()
{
  v_ndc = pos;
  gl_Position = vec4(pos, 0.9999, 1.0);
}
