/* Textured bodies lit by the report's model; view space, so the eye is the origin. */
#include "lighting.glsl"
#include "srgb.glsl"

void main()
{
  vec3 T = texture(albedo, v_uv).rgb;
  vec3 c = glu_shade(v_position, v_normal, T, vec3(0.0), light, material);
  fragColor = vec4(glu_encode(c, xf.target.x), 1.0);
}
