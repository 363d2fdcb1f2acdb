/* The unresolved sky on a UV sphere at infinity (rotation only): each vertex is a direction and
 * its equirectangular J2000-ecliptic map coordinate. */
void main()
{
  v_uv = uv;
  vec4 clip = sky.projection * vec4(mat3(sky.rotation) * dir, 0.0);
  clip.z = 0.9999 * clip.w;   /* just inside the far plane; clipping keeps the part in front (w > 0) */
  gl_Position = clip;
}
