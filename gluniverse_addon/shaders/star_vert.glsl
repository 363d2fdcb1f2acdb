/* A catalogue star as a screen-aligned quad at infinity whose size follows its point-spread
 * footprint: the quad reaches where the PSF falls below sky.target.y (at least 3 core sigmas). */
void main()
{
  vec3 view_dir = mat3(sky.rotation) * dir;
  /* A panorama's face: a pixel at angle a from the axis spans cos^3 a of the centre pixel's solid angle.  The
   * star is drawn at the centre pixel's angular size there (its quad and PSF cos^-1.5 a wider, in centre
   * pixels): it covers the same part of the panorama and brings the same light wherever it falls. */
  float cos_a = max(-view_dir.z / length(view_dir), 0.1);
  float widen = sky.weighting.x > 0.5 ? pow(cos_a, -1.5) : 1.0;
  float energy = sky.psf.x * dot(flux, vec3(0.2126, 0.7152, 0.0722));
  float sc = sky.psf.y;
  float sh = sky.psf.z;
  float h = sky.psf.w;
  float thr = sky.target.y;
  float core_peak = energy * (1.0 - h) / (6.2831853 * sc * sc);
  float halo_peak = energy * h / (6.2831853 * sh * sh);
  float r_core = sc * sqrt(2.0 * log(max(core_peak / thr, 90.0)));
  float r_halo = sh * sqrt(2.0 * log(max(halo_peak / thr, 1.0)));
  float radius = min(max(r_core, r_halo) + 0.5, sky.target.z);
  vec4 clip = sky.projection * vec4(view_dir, 0.0);
  v_offset = corner * radius;
  v_flux = flux * sky.psf.x;
  if (clip.w <= 0.0) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);   /* behind the eye: outside the clip volume */
    return;
  }
  clip.xy += corner * (radius * widen) * 2.0 * sky.viewport.zw * clip.w;
  clip.z = 0.9999 * clip.w;                  /* just inside the far plane; no depth test anyway */
  gl_Position = clip;
}
