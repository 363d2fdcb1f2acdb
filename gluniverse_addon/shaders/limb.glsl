/* The Sun's colour across the disc (a 5772 K blackbody darkened toward the limb per wavelength) and its
 * glare (docs/phenomena.md; float64 reference glsl_reference/limb.py).
 * Filled by gluniverse_addon/core/limb.py: pack(). */
struct GluLimb {
  vec4 a0; /* rgb: C_k, the disc's linear sRGB colour is sum_k C_k mu^k (disc-mean luminance 1), k = 0..5 */
  vec4 a1;
  vec4 a2;
  vec4 a3;
  vec4 a4;
  vec4 a5;
  vec4 glare; /* x: Sun angular radius (rad), y: glare strength at the limb, z: glare extent (Sun radii) */
  vec4 centre; /* xyz: the Sun's centre in view space; w: its radius in the same units */
};
/* glu: functions */

/* The Sun's linear sRGB colour at mu = N.V (the disc's mean has luminance 1). */
vec3 glu_limb_darkening(float mu, GluLimb lb)
{
  float m = clamp(mu, 0.0, 1.0);
  return lb.a0.rgb + m * (lb.a1.rgb + m * (lb.a2.rgb + m * (lb.a3.rgb + m * (lb.a4.rgb + m * lb.a5.rgb))));
}

/* Glare at angle theta (rad) from the Sun's centre, outside the disc: 0 when the strength is 0. */
float glu_sun_glare(float theta, GluLimb lb)
{
  float x = theta / lb.glare.x;
  float X = lb.glare.z;
  if (!(lb.glare.y > 0.0) || !(x > 1.0) || !(x < X)) {
    return 0.0;
  }
  float inv2 = 1.0 / (X * X);
  return lb.glare.y * (1.0 / (x * x) - inv2) / (1.0 - inv2);
}
