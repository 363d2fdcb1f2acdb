/* A term mesh (ring annulus, atmosphere shell, glare quad): view-space position for the fragment. */
void main()
{
  vec4 view_pos = mat4(tv.mv0, tv.mv1, tv.mv2, tv.mv3) * vec4(pos, 1.0);
  v_position = view_pos.xyz;
  gl_Position = mat4(tv.pr0, tv.pr1, tv.pr2, tv.pr3) * view_pos;
}
