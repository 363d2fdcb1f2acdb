/* The Sun's surface: its emissive colour times the disc's colour at mu (limb.glsl).  mu comes from the
 * pixel's ray and the true sphere (impact parameter over the radius), not from the mesh: the mesh is drawn
 * circumscribing the sphere and the fragments outside the true limb are dropped, so the outline and the
 * darkening at it are exact at any tessellation and meet the glare, which starts at the true limb. */
#include "srgb.glsl"

void main()
{
  float s = length(cross(u_limb.centre.xyz, normalize(v_position))) / u_limb.centre.w;
  if (s > 1.0) {
    discard;
  }
  vec3 c = material.emissive.rgb * glu_limb_darkening(sqrt(max(1.0 - s * s, 0.0)), u_limb);
  fragColor = vec4(glu_encode(c, xf.target.x), 1.0);
}
