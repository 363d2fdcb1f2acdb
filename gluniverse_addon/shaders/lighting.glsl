/* The GL-Universe lighting model: the one lighting function every lit shader includes.
 *
 * color = Me*T + Ga*Ma*T + att * (La*Ma*T + Md*T*Lc*max(N.L, 0) + Ms*Lc*spec)
 *
 * Coordinates are camera-relative: the CPU subtracts the eye in float64 before anything
 * reaches the GPU, so P, eye and the light position are small where precision matters.
 * The block parameters are named lgt/mtl: Blender defines the uniform-block
 * names `light` and `material` as macros.
 * Hard cases (docs/lighting.md): |n|^2 <= 1e-20 gives N = 0; a light at the point gives
 * L = 0 and att = 1/kc; |L + V|^2 <= 1e-12 gives no Blinn-Phong highlight; spec = x^alpha
 * only where N.L > 0 and x > 0 (never pow(0, 0), never a highlight on the unlit side). */

vec3 glu_unit_or_zero(vec3 v)
{
  float len2 = dot(v, v);
  return (len2 > 0.0) ? v * inversesqrt(len2) : vec3(0.0);
}

vec3 glu_shade(vec3 P, vec3 n, vec3 T, vec3 eye, GluLight lgt, GluMaterial mtl)
{
  vec3 L;
  float att;
  if (lgt.position.w > 0.5) {
    L = lgt.position.xyz;
    att = 1.0;
  }
  else {
    vec3 to_light = lgt.position.xyz - P;
    float d = length(to_light);
    L = (d > 0.0) ? to_light / d : vec3(0.0);
    att = 1.0 / (lgt.attenuation.x + (lgt.attenuation.y + lgt.attenuation.z * d) * d);
  }
  vec3 V = glu_unit_or_zero(eye - P);
  float n2 = dot(n, n);
  vec3 N = (n2 > 1e-20) ? n * inversesqrt(n2) : vec3(0.0);

  float ndl = dot(N, L);
  float x;
  if (lgt.model.x > 0.5) {
    x = dot(2.0 * ndl * N - L, V);
  }
  else {
    vec3 h = L + V;
    float h2 = dot(h, h);
    x = (h2 > 1e-12) ? dot(N, h) * inversesqrt(h2) : 0.0;
  }
  /* x <= 1 for unit vectors; min() keeps rounding from lifting x^4096 above 1. */
  float spec = (ndl > 0.0 && x > 0.0) ? pow(min(x, 1.0), mtl.specular.w) : 0.0;

  vec3 ambient = lgt.global_ambient.rgb * mtl.ambient.rgb * T;
  vec3 local = lgt.ambient.rgb * mtl.ambient.rgb * T +
               mtl.diffuse.rgb * T * lgt.color.rgb * max(ndl, 0.0) +
               mtl.specular.rgb * lgt.color.rgb * spec;
  return mtl.emissive.rgb * T + ambient + att * local;
}
