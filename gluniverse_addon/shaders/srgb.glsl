/* Linear to sRGB (IEC 61966-2-1), applied once, only where the target expects display values. */
vec3 glu_encode(vec3 c, float to_srgb)
{
  if (to_srgb < 0.5) {
    return c;
  }
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
