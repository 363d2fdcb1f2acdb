/* Supersampling on the GPU: one jittered pass, weighted, added into the accumulation buffer. */
void main()
{
  fragColor = weight * texelFetch(pass_frame, ivec2(gl_FragCoord.xy), 0);
}
