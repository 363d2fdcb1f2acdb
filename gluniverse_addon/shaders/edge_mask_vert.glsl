/* A body's screen box for the edge mask (draw/supersample.py), on the far plane (depth 1: drawn into a
 * depth buffer cleared to 0 it opens the box's edge pixels to the next pass).  ray_o / ray_d are the
 * pixel ray in the body's unit-sphere space (xyz) and its view-space depth terms (w); both are affine
 * in NDC, so linear interpolation over the box is exact. */
void main()
{
  v_ray_o = ray_o;
  v_ray_d = ray_d;
  v_band = band;
  gl_Position = vec4(pos, 1.0, 1.0);
}
