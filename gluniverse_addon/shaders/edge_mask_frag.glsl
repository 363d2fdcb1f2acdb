/* Marks the pixels whose samples may see different surfaces (draw/supersample.py), by v_band.w:
 * 0: a body: within the margin (v_band.y + v_band.z * depth, in unit-sphere units) of its silhouette, in
 *    the body's unit-sphere space (the ellipsoid is the unit sphere there, so a ray's closest approach m
 *    is 1 exactly on the outline; the mesh's outline lies in [v_band.x, 1]);
 * 1: the whole box (a body reaching behind the near plane);
 * 2: the rings: where the ray meets their plane (z = 0 in a space where the outer radius is 1) within the
 *    margin, widened by 1 / |cos| of the incidence, of [v_band.x, 1]: the rings' area, whose sharp
 *    inner structure and planet shadow also want every sample.
 * Writes `value`. */
void main()
{
  vec3 o = v_ray_o.xyz;
  vec3 d = v_ray_d.xyz;
  if (v_band.w < 0.5) {
    float t = -dot(o, d) / max(dot(d, d), 1e-30);
    float m = length(o + t * d);
    float depth = max(-(v_ray_o.w + t * v_ray_d.w), 0.0);
    float reach = v_band.y + v_band.z * depth;
    if (m < v_band.x - reach || m > 1.0 + reach) {
      discard;
    }
  }
  else if (v_band.w > 1.5) {
    float cos_i = abs(d.z) / max(length(d), 1e-30);
    if (cos_i > 1e-6) {
      float t = -o.z / d.z;
      float rho = length((o + t * d).xy);
      float depth = max(-(v_ray_o.w + t * v_ray_d.w), 0.0);
      float reach = (v_band.y + v_band.z * depth) / cos_i;
      if (t < 0.0 || rho < v_band.x - reach || rho > 1.0 + reach) {
        discard;
      }
    }
  }
  fragColor = vec4(value);
}
