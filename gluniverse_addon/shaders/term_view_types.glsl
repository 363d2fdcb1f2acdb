/* Matrices of the term draws (rings, atmosphere shell, Sun glare), formed in float64 on the CPU and
 * cast: columns of model-view (mesh to view space, the eye at the origin) and of the projection;
 * target.x: 1 = encode sRGB in the shader.  Filled by draw/term_shaders.py view_block(). */
struct GluTermView {
  vec4 mv0;
  vec4 mv1;
  vec4 mv2;
  vec4 mv3;
  vec4 pr0;
  vec4 pr1;
  vec4 pr2;
  vec4 pr3;
  vec4 target;
};
