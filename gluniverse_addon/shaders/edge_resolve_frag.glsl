/* The edge pixels of the frame: the average of the jittered passes (premultiplied alpha) over the sky
 * saved before the first pass; drawn over the frame's rectangles, leaving the other pixels as they are. */
void main()
{
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (texelFetch(edge_mask, p, 0).r < 0.5) {
    discard;
  }
  vec4 layer = texelFetch(pass_sum, p, 0) * weight;
  fragColor = vec4(layer.rgb + (1.0 - layer.a) * texelFetch(sky, p, 0).rgb, 1.0);
}
