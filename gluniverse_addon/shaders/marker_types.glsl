/* The markers' per-frame block: the bodies' eye-space centres (float64 on the CPU, cast to float32),
 * their radii and colours; the vertex stage projects them and keeps the discs smaller than a marker. */
struct GluMarkers {
  mat4 projection;  /* camera -> clip */
  vec4 viewport;    /* width, height (px), marker radius (px), 1 = perspective projection */
  vec4 eye[16];     /* xyz: the body's centre, camera-relative; w: its radius */
  vec4 colour[16];  /* rgb: the marker's colour; a: 1 where the slot holds a body */
};
