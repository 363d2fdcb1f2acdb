/* Per-draw matrices, formed on the CPU in float64 (camera-relative) and cast to float32. */
struct GluTransform {
  mat4 model_view;     /* object to view space; the eye is at the origin */
  mat4 projection;
  mat4 normal_matrix;  /* inverse-transpose of model_view's 3x3, in the upper 3x3 */
  vec4 target;         /* x: 1 = encode sRGB in the shader (viewport), 0 = linear (files) */
  vec4 true_scale;     /* xyz: true km per object unit along each axis (eclipse shadows) */
};
