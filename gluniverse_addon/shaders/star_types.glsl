/* Per-frame sky parameters, formed on the CPU (float64, rotation only) and cast to float32. */
struct GluSky {
  mat4 rotation;    /* world -> camera, rotation only: the sky is at infinity */
  mat4 projection;  /* camera -> clip (the caller's, jitter included) */
  vec4 viewport;    /* width, height (px), 1 / width, 1 / height */
  vec4 psf;         /* x: energy scale, y: core sigma (px), z: halo sigma (px), w: halo fraction */
  vec4 target;      /* x: 1 = encode sRGB (viewport), y: footprint threshold, z: max radius (px), w: background gain */
  vec4 weighting;   /* x: 1 = each star at the centre pixel's angular size wherever it is (a panorama's faces) */
};
