/* One marker disc (two triangles, corner = (+-1, +-1)) per body slot, where the body lies in front of
 * the eye and its disc is smaller than the marker: the dot sits at the disc's centre, at the depth of
 * the sphere's nearest point (so a nearer body hides it).  Other slots fall outside the clip volume. */
void main()
{
  int i = int(slot + 0.5);
  vec3 e = markers.eye[i].xyz;
  float r = markers.eye[i].w;
  float d = length(e);
  float radius = markers.viewport.z;
  v_color = vec4(markers.colour[i].rgb, 1.0);
  v_shape = vec3(0.0);
  if (markers.colour[i].a == 0.0 || e.z >= 0.0 || d <= r) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    return;
  }
  float s = r / d;                                  /* < 1 here: the sine of the disc's angular radius */
  float scale = markers.projection[1][1] * markers.viewport.y * 0.5;
  float disc = (markers.viewport.w > 0.5) ? s / sqrt(1.0 - s * s) * scale : r * scale;
  if (disc >= radius) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    return;
  }
  vec4 clip = markers.projection * vec4(e, 1.0);
  vec4 near = markers.projection * vec4(e * (1.0 - min(1.0, 1.01 * s)), 1.0);
  vec2 offset = corner * (radius + 1.0);
  v_shape = vec3(offset, radius);
  gl_Position = vec4(clip.xy / clip.w + offset * 2.0 / markers.viewport.xy, clamp(near.z / near.w, -1.0, 1.0), 1.0);
}
