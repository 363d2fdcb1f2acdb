/* The ring annulus: view-space position for glu_ring_shade. */
void main()
{
  vec4 view_pos = mat4(rv.mv0, rv.mv1, rv.mv2, rv.mv3) * vec4(pos, 1.0);
  v_position = view_pos.xyz;
  gl_Position = mat4(rv.pr0, rv.pr1, rv.pr2, rv.pr3) * view_pos;
}
