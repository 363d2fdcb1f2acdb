/* The viewport composite: the frame drawn in linear light, encoded to sRGB once, so additive sky
 * light and antialiasing add in linear light as in rendered frames.  Same size: texel = fragment. */
#include "srgb.glsl"

void main()
{
  vec3 c = texelFetch(linear_frame, ivec2(gl_FragCoord.xy), 0).rgb;
  fragColor = vec4(glu_encode(c, 1.0), 1.0);
}
