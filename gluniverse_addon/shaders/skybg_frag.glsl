/* The unresolved sky: the diffuse map times the background gain (sky.target.w). */
#include "srgb.glsl"

void main()
{
  vec3 c = texture(diffuse_map, v_uv).rgb * sky.target.w;
  fragColor = vec4(glu_encode(c, sky.target.x), 0.0);
}
