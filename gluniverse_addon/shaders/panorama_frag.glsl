/* One pixel of a panoramic frame: its view direction by the camera's law (core/panorama.py, Cycles'
 * laws), the cube face that sees that direction best, and a bilinear lookup in that face's place in the
 * atlas (texelFetch: the filtering is exact in float32 and never reads past the face's drawn margin). */

vec3 glu_axis_angle(float theta, float c, float s)
{
  float st = sin(theta);
  return vec3(c * st, s * st, -cos(theta));
}

/* The camera-space direction of image point uv ([0, 1]^2); w = 0 where the image shows nothing. */
vec4 glu_pano_direction(vec2 uv)
{
  int kind = int(u_pano.lens.x + 0.5);
  if (kind == 2) {                          /* EQUIRECTANGULAR */
    float lon = mix(u_pano.ranges.z, u_pano.ranges.w, uv.x);
    float lat = mix(u_pano.ranges.x, u_pano.ranges.y, uv.y);
    return vec4(cos(lat) * sin(lon), sin(lat), -cos(lat) * cos(lon), 1.0);
  }
  if (kind == 3) {                          /* MIRRORBALL: r = sin(theta / 2) */
    vec2 q = 2.0 * uv - 1.0;
    float rr = dot(q, q);
    float nz = sqrt(max(1.0 - rr, 0.0));
    return vec4(2.0 * nz * q, 1.0 - 2.0 * nz * nz, rr <= 1.0 ? 1.0 : 0.0);
  }
  vec2 p;
  float r, theta;
  bool valid;
  if (kind == 0) {                          /* FISHEYE_EQUIDISTANT */
    p = 2.0 * uv - 1.0;
    r = length(p);
    theta = r * 0.5 * u_pano.lens.y;
    valid = r <= 1.0;
  }
  else {                                    /* FISHEYE_EQUISOLID */
    p = (uv - 0.5) * u_pano.sensor.xy;
    r = length(p);
    float f = u_pano.lens.z;
    theta = 2.0 * asin(clamp(r / (2.0 * f), 0.0, 1.0));
    valid = r <= 2.0 * f * sin(0.25 * u_pano.lens.y) && r <= 2.0 * f;
  }
  vec2 cs = r > 0.0 ? p / r : vec2(1.0, 0.0);
  return vec4(glu_axis_angle(theta, cs.x, cs.y), valid ? 1.0 : 0.0);
}

void main()
{
  vec2 uv = (gl_FragCoord.xy - u_pano.origin.xy) / u_pano.sensor.zw;
  vec4 d = glu_pano_direction(uv);
  if (d.w == 0.0) {
    fragColor = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  /* The face with the largest depth along the ray is the one whose frustum holds it nearest its middle. */
  int faces = int(u_pano.lens.w + 0.5);
  int best = 0;
  float best_depth = -2.0;
  vec3 best_local = vec3(0.0, 0.0, -1.0);
  for (int i = 0; i < faces; i++) {
    vec3 local = vec3(dot(u_pano.rotation[3 * i].xyz, d.xyz), dot(u_pano.rotation[3 * i + 1].xyz, d.xyz),
                      dot(u_pano.rotation[3 * i + 2].xyz, d.xyz));
    if (-local.z > best_depth) {
      best_depth = -local.z;
      best = i;
      best_local = local;
    }
  }
  vec2 ab = best_local.xy / best_depth;
  vec4 crop = u_pano.crop[best];
  vec2 size = u_pano.texels[best].xy;
  ivec2 place = ivec2(u_pano.texels[best].zw);
  /* Texel centres sit at (k + 0.5) / size of the crop. */
  vec2 t = (ab - crop.xy) / (crop.zw - crop.xy) * size - 0.5;
  vec2 t0 = floor(t);
  vec2 f = t - t0;
  ivec2 lo = clamp(ivec2(t0), ivec2(0), ivec2(size) - 1);
  ivec2 hi = clamp(ivec2(t0) + 1, ivec2(0), ivec2(size) - 1);
  vec4 c00 = texelFetch(atlas, place + lo, 0);
  vec4 c10 = texelFetch(atlas, place + ivec2(hi.x, lo.y), 0);
  vec4 c01 = texelFetch(atlas, place + ivec2(lo.x, hi.y), 0);
  vec4 c11 = texelFetch(atlas, place + hi, 0);
  fragColor = vec4(mix(mix(c00, c10, f.x), mix(c01, c11, f.x), f.y).rgb, 1.0);
}
