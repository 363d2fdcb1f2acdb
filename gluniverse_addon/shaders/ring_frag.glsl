/* Saturn's rings in view space (the eye at the origin): I/F from glu_ring_shade times the light's
 * colour and attenuation, premultiplied (blend ALPHA_PREMULT, depth test on, depth writes off,
 * drawn after the opaque bodies).  The ring block's centre and pole are in view space. */
void main()
{
  vec3 P = v_position;
  vec3 L;
  float att;
  if (lgt_block.position.w > 0.5) {
    L = normalize(lgt_block.position.xyz);
    att = 1.0;
  }
  else {
    vec3 to_light = lgt_block.position.xyz - P;
    float d = length(to_light);
    L = to_light / max(d, 1e-30);
    att = 1.0 / (lgt_block.attenuation.x + (lgt_block.attenuation.y + lgt_block.attenuation.z * d) * d);
  }
  vec4 s = glu_ring_shade(ring_table, P, normalize(-P), L, u_rings);
  fragColor = vec4(glu_encode(att * lgt_block.color.rgb * s.rgb, tv.target.x), s.a);
}
