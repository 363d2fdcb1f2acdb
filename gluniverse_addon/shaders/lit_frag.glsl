/* Textured bodies lit by the report's model; view space, so the eye is the origin.
 * Eclipse shadows: the visible part of the Sun's disc at the fragment's true position scales the
 * light's colour, i.e. the diffuse and specular terms (docs/lighting.md, "Eclipses"). */
#include "lighting.glsl"
#include "srgb.glsl"

void main()
{
  vec3 T = texture(albedo, v_uv).rgb;
  GluLight lgt = light;
  lgt.color.rgb *= glu_sunlight(v_object * xf.true_scale.xyz, shadows);
  vec3 c = glu_shade(v_position, v_normal, T, vec3(0.0), lgt, material);
  fragColor = vec4(glu_encode(c, xf.target.x), 1.0);
}
