/* Lighting contract evaluator: sample i lives at texel (i % width, i / width). */
#include "lighting.glsl"

void main()
{
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec3 P = texelFetch(position_tex, texel, 0).xyz;
  vec3 n = texelFetch(normal_tex, texel, 0).xyz;
  vec3 T = texelFetch(albedo_tex, texel, 0).rgb;
  fragColor = vec4(glu_shade(P, n, T, vec3(0.0), light, material), 1.0);
}
