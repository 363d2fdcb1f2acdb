/* Zero: clears the rectangles of a buffer that only they are read from. */
void main()
{
  fragColor = vec4(0.0);
}
