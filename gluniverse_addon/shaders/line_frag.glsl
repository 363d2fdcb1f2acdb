/* Antialiased lines and discs: coverage from the distance (px) to the centre line or centre,
 * with a one-pixel ramp; shape.xy is the offset from it, shape.z the half width or radius. */
#include "srgb.glsl"

void main()
{
  float coverage = clamp(v_shape.z + 0.5 - length(v_shape.xy), 0.0, 1.0);
  if (coverage <= 0.0) {
    discard;
  }
  fragColor = vec4(glu_encode(v_color.rgb, target.x), v_color.a * coverage);
}
