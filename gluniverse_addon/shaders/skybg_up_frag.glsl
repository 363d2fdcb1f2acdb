/* The unresolved sky drawn at a fraction of the frame's resolution, brought up to it by bilinear
 * filtering (the map's texels span tens of frame pixels, so nothing is lost) and added to the frame. */
void main()
{
  fragColor = vec4(texture(small_sky, gl_FragCoord.xy * inv_size).rgb, 0.0);
}
