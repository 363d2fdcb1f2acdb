/* The Sun's unlit core: the light's colour, no shading (as in 2016). */
#include "srgb.glsl"

void main()
{
  fragColor = vec4(glu_encode(light.color.rgb, xf.target.x), 1.0);
}
