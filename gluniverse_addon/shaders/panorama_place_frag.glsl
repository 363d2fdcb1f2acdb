/* A face's texel into its place in the panorama's atlas (the viewport is the face's rectangle there). */
void main()
{
  fragColor = texelFetch(face, ivec2(gl_FragCoord.xy - offset), 0);
}
