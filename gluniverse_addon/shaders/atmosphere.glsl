/* Single-scattering atmosphere (docs/phenomena.md; float64 reference glsl_reference/atmosphere.py).
 * Filled by gluniverse_addon/core/atmosphere.py: pack().  Lengths in km, relative to the planet's
 * centre; the result is I/F per unit solar irradiance (multiply by the light colour, add). */
struct GluAtmosphere {
  vec4 radii;    /* x: planet radius, y: top of the shell, z: Rayleigh scale height, w: Mie scale height */
  vec4 rayleigh; /* rgb: Rayleigh scattering (1/km); w: march samples */
  vec4 mie;      /* x: Mie scattering, y: Mie extinction (1/km), z: asymmetry g */
  vec4 scale;    /* x: km per shading-space unit (for callers converting positions); y, z: LUT texels (x_mu, x_r) */
  vec4 eye;      /* xyz: the eye relative to the planet's centre, km, in the shading space's axes */
};
/* glu: functions */

/* Column densities (Rayleigh, Mie) from radius r toward cos(zenith) mu to the top of the shell, from
 * the table core/atmosphere.py builds once (Bruneton 2017's coordinates with x_mu read as
 * 1 - sqrt(1 - x_mu); texel i holds i/(n - 1); bilinear).  The caller excludes rays that meet the ground. */
vec2 glu_atm_columns(sampler2D lut, float r, float mu, GluAtmosphere atm)
{
  float R = atm.radii.x, top = atm.radii.y;
  float H = sqrt((top - R) * (top + R));
  float rho = sqrt(max(0.0, (r - R) * (r + R)));
  float d = max(0.0, -r * mu + sqrt(max(0.0, top * top - r * r * (1.0 - mu * mu))));
  float d_min = top - r, d_max = rho + H;
  float x_mu = clamp((d - d_min) / max(d_max - d_min, 1e-30), 0.0, 1.0);
  vec2 n = atm.scale.yz;
  vec2 x = clamp(vec2(1.0 - sqrt(1.0 - x_mu), rho / H) * (n - 1.0), vec2(0.0), n - 1.0);
  vec2 i0 = floor(x);
  vec2 i1 = min(i0 + 1.0, n - 1.0);
  vec2 f = x - i0;
  vec2 a = mix(texelFetch(lut, ivec2(i0), 0).xy, texelFetch(lut, ivec2(i1.x, i0.y), 0).xy, f.x);
  vec2 b = mix(texelFetch(lut, ivec2(i0.x, i1.y), 0).xy, texelFetch(lut, ivec2(i1), 0).xy, f.x);
  return mix(a, b, f.y);
}

/* (1 - exp(-d)) / d per channel, d >= 0, without cancellation (a series below 0.05). */
vec3 glu_atm_expm1_ratio(vec3 d)
{
  vec3 series = 1.0 - d * (0.5 - d * (0.16666667 - d * (0.041666668 - d * 0.0083333333)));
  vec3 direct = (1.0 - exp(-d)) / max(d, vec3(1e-30));
  return mix(direct, series, lessThan(d, vec3(0.05)));
}

/* Both roots of |o + t d| = R for unit d (stable forms); false when the line misses. */
bool glu_atm_sphere(vec3 o, vec3 d, float R, out float t0, out float t1)
{
  float b = dot(o, d);
  vec3 f = o - b * d;
  float disc = R * R - dot(f, f);
  if (disc < 0.0) {
    return false;
  }
  float lo = length(o);
  float c = (lo - R) * (lo + R);
  float q = -(b + ((b >= 0.0) ? sqrt(disc) : -sqrt(disc)));
  float ta = (q != 0.0) ? c / q : 0.0;
  float tb = q;
  t0 = min(ta, tb);
  t1 = max(ta, tb);
  return true;
}

/* In-scattered I/F (rgb) along the ray o + t d, t > 0 (o: eye relative to the planet's centre, km;
 * d, sun: unit).  The ray stops at the ground.  Midpoint march (each step's source times exp(-tau)
 * integrated across the step), optical depth to the Sun from the table. */
vec3 glu_atmosphere(sampler2D lut, vec3 o, vec3 d, vec3 sun, GluAtmosphere atm)
{
  float R = atm.radii.x;
  float top = atm.radii.y;
  float t0, t1;
  if (!glu_atm_sphere(o, d, top, t0, t1) || !(t1 > 0.0)) {
    return vec3(0.0);
  }
  float g0, g1;
  if (glu_atm_sphere(o, d, R, g0, g1) && g0 > 0.0) {
    t1 = min(t1, g0);
  }
  t0 = max(t0, 0.0);
  /* march in u = distance from the ray's closest point to the centre: r^2 = |f|^2 + u^2 */
  float b = dot(o, d);
  vec3 f = o - b * d;
  float f2 = dot(f, f);
  float fs = dot(f, sun);
  float ds_ = dot(d, sun);
  int n = int(atm.rayleigh.w);
  float step = (t1 - t0) / float(n);
  float HR = atm.radii.z, HM = atm.radii.w;
  vec3 bR = atm.rayleigh.rgb;
  float bMs = atm.mie.x, bMe = atm.mie.y, g = atm.mie.z;
  float cth = ds_;
  float pR = 0.0596831 * (1.0 + cth * cth);                       /* 3/(16 pi) */
  float denom = 1.0 + g * g - 2.0 * g * cth;
  float pM = 0.1193662 * (1.0 - g * g) * (1.0 + cth * cth) /      /* 3/(8 pi), Cornette-Shanks */
             ((2.0 + g * g) * denom * sqrt(denom));
  vec3 tau_cam = vec3(0.0);
  vec3 sum = vec3(0.0);
  for (int i = 0; i < n; i++) {
    float u = b + t0 + (float(i) + 0.5) * step;
    float r = sqrt(f2 + u * u);
    float rhoR = exp((R - r) / HR);
    float rhoM = exp((R - r) / HM);
    vec3 dtau = (bR * rhoR + bMe * rhoM) * step;
    vec3 tau_before = tau_cam;
    vec3 through = glu_atm_expm1_ratio(dtau);   /* exp(-tau) across the step, extinction held constant */
    tau_cam += dtau;
    float mu = (fs + u * ds_) / r;
    if (mu < 0.0 && r * r * (1.0 - mu * mu) < R * R) {
      continue;                                                     /* the planet hides the Sun */
    }
    vec2 col = glu_atm_columns(lut, r, mu, atm);
    vec3 tau_sun = bR * col.x + bMe * col.y;
    sum += (bR * rhoR * pR + bMs * rhoM * pM) * exp(-(tau_before + tau_sun)) * through * step;
  }
  return 3.14159265 * sum;
}

/* Transmittance (rgb) of the same ray to where it leaves the shell or meets the ground. */
vec3 glu_atmosphere_transmittance(vec3 o, vec3 d, GluAtmosphere atm)
{
  float R = atm.radii.x;
  float t0, t1;
  if (!glu_atm_sphere(o, d, atm.radii.y, t0, t1) || !(t1 > 0.0)) {
    return vec3(1.0);
  }
  float g0, g1;
  if (glu_atm_sphere(o, d, R, g0, g1) && g0 > 0.0) {
    t1 = min(t1, g0);
  }
  t0 = max(t0, 0.0);
  float b = dot(o, d);
  vec3 f = o - b * d;
  float f2 = dot(f, f);
  int n = int(atm.rayleigh.w);
  float step = (t1 - t0) / float(n);
  vec3 tau = vec3(0.0);
  for (int i = 0; i < n; i++) {
    float u = b + t0 + (float(i) + 0.5) * step;
    float r = sqrt(f2 + u * u);
    tau += (atm.rayleigh.rgb * exp((R - r) / atm.radii.z) + atm.mie.y * exp((R - r) / atm.radii.w)) * step;
  }
  return exp(-tau);
}
