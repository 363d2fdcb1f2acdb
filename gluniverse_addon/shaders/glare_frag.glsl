/* The Sun's glare: a view-facing quad around the Sun (term_shaders.glare_vertices), glare by the
 * angle from the Sun's centre, times the light's colour, added (blend ADDITIVE_PREMULT, depth test
 * on, depth writes off).  Zero inside the disc: the disc itself is the Sun's own shader. */
void main()
{
  vec3 a = normalize(v_position);
  vec3 b = normalize(u_limb.centre.xyz);
  float theta = atan(length(cross(a, b)), dot(a, b));
  fragColor = vec4(glu_encode(glu_sun_glare(theta, u_limb) * lgt_block.color.rgb, tv.target.x), 0.0);
}
