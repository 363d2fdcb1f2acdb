void main()
{
  vec4 view_pos = xf.model_view * vec4(pos, 1.0);
  v_position = view_pos.xyz;
  v_normal = mat3(xf.normal_matrix) * nor;
  v_uv = uv;
  v_object = pos;
  gl_Position = xf.projection * view_pos;
}
