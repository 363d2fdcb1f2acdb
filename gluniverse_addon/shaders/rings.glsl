/* Saturn's rings as a lighting term (docs/phenomena.md; float64 reference glsl_reference/rings.py).
 * Filled by gluniverse_addon/core/rings.py: pack() and profile().  Any length unit, any frame:
 * points, the centre and the pole share the shading space (eye-relative, float64-subtracted). */
struct GluRings {
  vec4 centre; /* xyz: Saturn's centre */
  vec4 pole;   /* xyz: unit ring-plane normal (Saturn's north pole); w: Sun angular radius (rad) */
  vec4 radii;  /* x: equatorial a, y: polar c, z: ring inner radius, w: ring outer radius */
  vec4 table;  /* x: texel count of the radial table (rgb albedo, a normal optical depth); y: P0 of the physical
                * photometry's phase law (0: the report's Lambert sphere), z: its surge amplitude B0, w: width h */
};
/* glu: functions */

#define GLU_RING_MU_MIN 1e-6
#define GLU_RING_PHASE_N 3.3       /* core/rings.py PHASE_EXPONENT: Dones et al. 1993's power law */

/* The radial table at radius r: rgb albedo, a normal optical depth; zero outside the rings.
 * Texel centres at (i + 0.5)/n of the span, linear between them, clamped at the ends. */
vec4 glu_ring_sample(sampler2D table, float r, GluRings rg)
{
  float u = (r - rg.radii.z) / (rg.radii.w - rg.radii.z);
  if (!(u >= 0.0 && u <= 1.0)) {
    return vec4(0.0);
  }
  float n = rg.table.x;
  float x = clamp(u * n - 0.5, 0.0, n - 1.0);
  float i0 = floor(x);
  float i1 = min(i0 + 1.0, n - 1.0);
  vec4 a = texelFetch(table, ivec2(int(i0), 0), 0);
  vec4 b = texelFetch(table, ivec2(int(i1), 0), 0);
  return mix(a, b, x - i0);
}

float glu_ring_transmission(float tau, float mu)
{
  return exp(-tau / max(abs(mu), GLU_RING_MU_MIN));
}

/* Lambert-sphere phase function at the angle between L and V (unit), 1 for an isotropic scatterer. */
float glu_ring_phase(vec3 L, vec3 V)
{
  float c = dot(L, V);
  float a = atan(length(cross(L, V)), c);
  return 0.84882636 * (sin(a) + (3.14159265 - a) * c);             /* 8/(3 pi) */
}

/* The physical photometry's ring-particle phase function at the angle a between L and V (unit):
 * P0 (1 - a/pi)^n (Dones et al. 1993's power law, P0 its zero-phase value times the albedo scale) times
 * Hapke's shadow-hiding surge 1 + B0 / (1 + tan(a/2) / h). */
float glu_ring_phase_physical(vec3 L, vec3 V, GluRings rg)
{
  float a = atan(length(cross(L, V)), dot(L, V));
  float x = max(1.0 - a * 0.31830988618379067, 0.0);
  return rg.table.y * pow(x, GLU_RING_PHASE_N) * (1.0 + rg.table.z / (1.0 + tan(0.5 * a) / rg.table.w));
}

/* (1 - exp(-d)) / d for d >= 0 without cancellation: a series below 0.05 (error < 1e-9). */
float glu_ring_expm1_ratio(float d)
{
  if (d < 0.05) {
    return 1.0 - d * (0.5 - d * (0.16666667 - d * (0.041666668 - d * 0.0083333333)));
  }
  return (1.0 - exp(-d)) / d;
}

/* Single-scattering I/F of the layer (isotropic phase), mu_v = n.V and mu_s = n.L with their signs. */
vec3 glu_ring_reflectance(vec3 albedo, float tau, float mu_v, float mu_s)
{
  float mu = max(abs(mu_v), GLU_RING_MU_MIN);
  float mu0 = abs(mu_s);
  if (!(mu0 > 0.0)) {
    return vec3(0.0);
  }
  float m0 = max(mu0, GLU_RING_MU_MIN);
  float f;
  if (mu_v * mu_s >= 0.0) {
    float s = tau * (1.0 / mu + 1.0 / m0);
    float one_minus = s * glu_ring_expm1_ratio(s);
    f = mu0 / (mu + mu0) * one_minus;
  }
  else {
    float x = tau / mu;
    float y = tau / m0;
    float d = abs(y - x);
    f = x * exp(-min(x, y)) * glu_ring_expm1_ratio(d);
  }
  return 0.25 * albedo * f;
}

/* Area of the circular segment of a circle of squared radius rad2 cut by a chord of half-length h
 * at distance di from the centre, theta = atan(h, di): rad2 (theta - sin cos).  Small segments use
 * the series 4/3 t^3 - 4/15 t^5 + 8/315 t^7 (the difference cancels in float32, and GPU atan is
 * often accurate only to ~1e-5 relative). */
float glu_ring_segment(float rad2, float h, float di)
{
  float t = atan(h, di);
  if (t < 0.05) {
    float t2 = t * t;
    return rad2 * t * t2 * (1.3333333 - t2 * (0.26666667 - t2 * 0.025396825));
  }
  return rad2 * t - di * h;
}

/* Fraction of a disc of angular radius R hidden by a disc of radius r at separation d. */
float glu_ring_overlap(float R, float r, float d)
{
  if (R <= 0.0) {
    return (d < r) ? 1.0 : 0.0;
  }
  if (d >= R + r) {
    return 0.0;
  }
  if (d <= abs(R - r)) {
    float m = min(R, r) / R;
    return min(1.0, m * m);
  }
  float h = sqrt(max(0.0, (R + r - d) * (d + R - r) * (d - R + r) * (d + R + r))) / (2.0 * d);
  float d1 = ((d - r) * (d + r) + R * R) / (2.0 * d);
  float area = glu_ring_segment(R * R, h, d1) + glu_ring_segment(r * r, h, d - d1);
  return clamp(area / (3.14159265 * R * R), 0.0, 1.0);
}

/* Vector v in the space where the planet's ellipsoid is the unit sphere. */
vec3 glu_ring_scaled(vec3 v, GluRings rg)
{
  float z = dot(v, rg.pole.xyz);
  return (v - z * rg.pole.xyz) / rg.radii.x + (z / rg.radii.y) * rg.pole.xyz;
}

/* Visible fraction of the Sun from P (shading space) past the planet's ellipsoid; L toward the Sun.
 * Only the limb distance delta = sep - rho needs full precision (the penumbra is ~1e-3 rad wide):
 * it comes from sin/cos of the difference, because GPU asin/acos are often good to ~1e-4 only. */
float glu_planet_shadow_on_ring(vec3 P, vec3 L, GluRings rg)
{
  vec3 p = glu_ring_scaled(P - rg.centre.xyz, rg);
  vec3 d = normalize(glu_ring_scaled(L, rg));
  float dist = length(p);
  if (!(dist > 1.0)) {
    return 0.0;
  }
  float s_rho = 1.0 / dist;
  float c_rho = sqrt((dist - 1.0) * (dist + 1.0)) / dist;
  vec3 c = -p / dist;
  float s_sep = length(cross(d, c));
  float c_sep = dot(d, c);
  float delta = atan(s_sep * c_rho - c_sep * s_rho, c_sep * c_rho + s_sep * s_rho);
  float rho = atan(s_rho, c_rho);
  return 1.0 - glu_ring_overlap(rg.pole.w, rho, rho + delta);
}

/* Sunlight fraction reaching P (on or inside the planet) through the rings; L toward the Sun. */
float glu_ring_shadow_on_planet(sampler2D table, vec3 P, vec3 L, GluRings rg)
{
  if (!(rg.radii.w > 0.0)) {
    return 1.0;                                     /* no rings (rings.NO_RINGS): bodies other than Saturn */
  }
  vec3 p = P - rg.centre.xyz;
  float pz = dot(p, rg.pole.xyz);
  float lz = dot(L, rg.pole.xyz);
  /* No crossing, or one beyond 4 outer radii (never inside the rings for |p| <= a): no rings.
   * This also keeps t finite when the Sun is in the ring plane. */
  if (!(pz * lz < 0.0) || !(abs(pz) < abs(lz) * 4.0 * rg.radii.w)) {
    return 1.0;
  }
  vec3 q = p - (pz / lz) * L;
  float r = length(q - dot(q, rg.pole.xyz) * rg.pole.xyz);
  return glu_ring_transmission(glu_ring_sample(table, r, rg).a, lz);
}

/* A point P of the ring plane seen along V (unit, toward the eye) lit from L (unit, toward the Sun):
 * rgb = I/F (Lambert-sphere phase, or the physical photometry's where table.y > 0) times the planet's shadow (multiply by the light colour), a = opacity
 * 1 - exp(-tau/|n.V|) (blend ALPHA_PREMULT: colour + (1 - a) * behind). */
vec4 glu_ring_shade(sampler2D table, vec3 P, vec3 V, vec3 L, GluRings rg)
{
  vec3 p = P - rg.centre.xyz;
  float r = length(p - dot(p, rg.pole.xyz) * rg.pole.xyz);
  vec4 s = glu_ring_sample(table, r, rg);
  float mu_v = dot(rg.pole.xyz, V);
  float mu_s = dot(rg.pole.xyz, L);
  float phase = (rg.table.y > 0.0) ? glu_ring_phase_physical(L, V, rg) : glu_ring_phase(L, V);
  vec3 c = glu_ring_reflectance(s.rgb, s.a, mu_v, mu_s) * (phase * glu_planet_shadow_on_ring(P, L, rg));
  return vec4(c, 1.0 - glu_ring_transmission(s.a, mu_v));
}
