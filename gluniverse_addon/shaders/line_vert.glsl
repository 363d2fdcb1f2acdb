/* Overlay geometry built on the CPU in float64 (camera-relative) and handed over in NDC. */
void main()
{
  v_color = color;
  v_shape = shape;
  gl_Position = vec4(pos, 1.0);
}
