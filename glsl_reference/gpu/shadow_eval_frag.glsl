/* Shadow contract evaluator: sample i lives at texel (i % width, i / width).
 * mode 0: glu_covered_by(a.xyz, b.w, c.xyz, c.w) with a = point -> Sun, c = point -> occluder
 * mode 1: glu_disc_covered(a.x, a.y, a.z)   (R, r, d in radians)
 * mode 2: glu_sunlight(a.xyz, shadows)       (a = point in the block's frame, km) */
#include "shadows.glsl"

void main()
{
  ivec2 texel = ivec2(gl_FragCoord.xy);
  vec4 a = texelFetch(a_tex, texel, 0);
  vec4 b = texelFetch(b_tex, texel, 0);
  vec4 c = texelFetch(c_tex, texel, 0);
  float value;
  if (mode == 0) {
    value = glu_covered_by(a.xyz, b.w, c.xyz, c.w);
  }
  else if (mode == 1) {
    value = glu_disc_covered(a.x, a.y, a.z);
  }
  else {
    value = glu_sunlight(a.xyz, shadows);
  }
  fragColor = vec4(value, 0.0, 0.0, 1.0);
}
