/* The atmosphere shell (a sphere at the top radius, front faces from outside, back faces from
 * inside): in-scattered light along the pixel's ray, added (blend ADDITIVE_PREMULT, depth test on,
 * depth writes off, after the opaque bodies).  View space: the eye at the origin. */
void main()
{
  vec3 d = normalize(v_position);
  vec3 o = u_atmosphere.eye.xyz;
  vec3 sun;
  if (lgt_block.position.w > 0.5) {
    sun = normalize(lgt_block.position.xyz);
  }
  else {
    vec3 centre = -o / u_atmosphere.scale.x;                /* the planet's centre in view space */
    sun = normalize(lgt_block.position.xyz - centre);
  }
  vec3 c = glu_atmosphere(atm_lut, o, d, sun, u_atmosphere);
  fragColor = vec4(glu_encode(lgt_block.color.rgb * c, tv.target.x), 0.0);
}
