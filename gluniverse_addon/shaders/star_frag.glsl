/* Two-Gaussian point-spread function (core + halo) holding the star's whole energy, sampled at
 * the pixel centre, so a faint star is a correctly placed sub-pixel dot; blended additively. */
#include "srgb.glsl"

void main()
{
  float sc = sky.psf.y;
  float sh = sky.psf.z;
  float h = sky.psf.w;
  float d2 = dot(v_offset, v_offset);
  float psf = (1.0 - h) / (6.2831853 * sc * sc) * exp(-0.5 * d2 / (sc * sc))
            + h / (6.2831853 * sh * sh) * exp(-0.5 * d2 / (sh * sh));
  fragColor = vec4(glu_encode(v_flux * psf, sky.target.x), 0.0);
}
