/* The unresolved sky: an equirectangular J2000-ecliptic map looked up along each pixel's
 * world direction (rows from the south pole up, column 0 at longitude 0). */
#include "srgb.glsl"

void main()
{
  vec4 h = sky.inv_clip * vec4(v_ndc, 1.0, 1.0);
  vec3 d = normalize(h.xyz / h.w);
  float u = atan(d.y, d.x) * 0.15915494 + 0.5;   /* 0.5 shift: the map is uploaded rolled by half a turn */
  float v = asin(clamp(d.z, -1.0, 1.0)) * 0.31830989 + 0.5;
  vec3 c = texture(diffuse_map, vec2(u, v)).rgb * sky.target.w;
  fragColor = vec4(glu_encode(c, sky.target.x), 0.0);
}
