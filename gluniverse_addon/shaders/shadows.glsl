/* Eclipse shadows: the part of the Sun's disc a point sees past the other spheres of the scene.
 *
 * Exact circle-circle overlap of the Sun's angular disc (R) and an occluder's (r), centres d
 * apart, in the atan2 form (docs/lighting.md, "Eclipses"):
 *   A = R^2 atan(h, d1) + r^2 atan(h, d2) - d h,  covered = A / (pi R^2).
 * float32: d = 2 asin(|u - v| / 2) from unit vectors, never acos(dot(u, v)), which is 2 % wrong
 * at 1e-3 rad; R^2 - r^2 as (R - r)(R + r); small arcsines from their series (GPU asin() has an
 * absolute, not relative, error: on llvmpipe 0.05 % wrong at 2e-4 rad, the Sun seen from Uranus).  Conventions shared with core/shadows.py and
 * glsl_reference/shadows.py: a point inside the Sun sees all of it, inside an occluder none;
 * an occluder whose centre is farther than the Sun's hides nothing; radius 0 = unused slot;
 * covered parts add, visible >= 0.  The fraction multiplies the light's diffuse and specular
 * terms (multiply lgt.color by it before glu_shade()).
 *
 * GluShadows is a std140 uniform block, every member a vec4, filled by
 * core.shadows.shadow_block(): centres in the shaded body's object frame (body-fixed axes,
 * origin at its centre) in km of TRUE geometry; p_true_km is the fragment's object-space
 * position scaled to the body's true radii. */
#ifndef GLU_SHADOWS_TYPES
#define GLU_SHADOWS_TYPES
struct GluShadows {
  vec4 sun;   /* xyz: Sun centre (km, body-fixed, from the body's centre); w: Sun radius km */
  vec4 occ0;  /* xyz: occluder centre; w: its radius km (0: slot unused) */
  vec4 occ1;
  vec4 occ2;
  vec4 occ3;
  vec4 info;  /* x: number of occluders in use (0-4); yzw unused */
};
#endif

#ifndef GLU_SHADOWS_FUNCTIONS
#define GLU_SHADOWS_FUNCTIONS
/* asin(x) for 0 <= x <= 1, to a few ulp relative also for tiny x. */
float glu_asin(float x)
{
  if (x < 0.125) {
    float x2 = x * x;
    return x + x * x2 * (1.0 / 6.0 + x2 * (3.0 / 40.0 + x2 * (5.0 / 112.0 + x2 * (35.0 / 1152.0))));
  }
  return asin(x);
}

float glu_disc_covered(float R, float r, float d)
{
  if (R <= 0.0) {
    return (d < r) ? 1.0 : 0.0;
  }
  if (d >= R + r) {
    return 0.0;
  }
  if (d <= abs(R - r)) {
    float m = min(R, r) / R;
    return min(m * m, 1.0);
  }
  float k = (R + r - d) * (d + R - r) * (d - R + r) * (d + R + r);
  float h = sqrt(max(k, 0.0)) / (2.0 * d);
  float d1 = (d * d + (R - r) * (R + r)) / (2.0 * d);
  float area = R * R * atan(h, d1) + r * r * atan(h, d - d1) - d * h;
  return clamp(area / (3.14159265358979 * R * R), 0.0, 1.0);
}

float glu_covered_by(vec3 to_sun, float sun_radius, vec3 to_occ, float occ_radius)
{
  float ls = length(to_sun);
  float lo = length(to_occ);
  if (occ_radius <= 0.0 || ls <= sun_radius) {
    return 0.0;
  }
  if (lo <= occ_radius) {
    return 1.0;
  }
  if (lo > ls) {
    return 0.0;
  }
  float R = glu_asin(sun_radius / ls);
  float r = glu_asin(occ_radius / lo);
  float d = 2.0 * glu_asin(min(0.5 * length(to_sun / ls - to_occ / lo), 1.0));
  return glu_disc_covered(R, r, d);
}

float glu_sunlight(vec3 p_true_km, GluShadows sh)
{
  int n = int(sh.info.x + 0.5);
  if (n <= 0) {
    return 1.0;
  }
  vec3 to_sun = sh.sun.xyz - p_true_km;
  float covered = glu_covered_by(to_sun, sh.sun.w, sh.occ0.xyz - p_true_km, sh.occ0.w);
  if (n > 1) {
    covered += glu_covered_by(to_sun, sh.sun.w, sh.occ1.xyz - p_true_km, sh.occ1.w);
  }
  if (n > 2) {
    covered += glu_covered_by(to_sun, sh.sun.w, sh.occ2.xyz - p_true_km, sh.occ2.w);
  }
  if (n > 3) {
    covered += glu_covered_by(to_sun, sh.sun.w, sh.occ3.xyz - p_true_km, sh.occ3.w);
  }
  return clamp(1.0 - covered, 0.0, 1.0);
}
#endif
