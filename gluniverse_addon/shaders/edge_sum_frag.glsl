/* Adds one supersampling pass into the accumulation buffer (ADDITIVE_PREMULT), at the edge pixels only. */
void main()
{
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (texelFetch(edge_mask, p, 0).r < 0.5) {
    discard;
  }
  fragColor = texelFetch(pass_frame, p, 0);
}
