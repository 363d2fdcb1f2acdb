/* A copy of the bound frame's source texture (the sky under the edge pixels, before the bodies). */
void main()
{
  fragColor = texelFetch(source_frame, ivec2(gl_FragCoord.xy), 0);
}
