/* The panorama resample's parameters (draw/panorama.py), float32 from float64 on the CPU. */
struct GluPanorama {
  vec4 rotation[18];  /* per face: rows right, up, back of camera -> face view space (xyz) */
  vec4 crop[6];       /* per face: a0, b0, a1, b1 of its image plane at unit distance */
  vec4 texels[6];     /* per face: width, height (texels), x, y of its place in the atlas */
  vec4 lens;          /* x: kind (core.panorama.KIND_CODES), y: fov (rad), z: focal length (mm), w: faces */
  vec4 sensor;        /* x, y: sensor width, height (mm); z, w: image width, height (px) */
  vec4 ranges;        /* latitude min, max, longitude min, max (rad) */
  vec4 origin;        /* x, y: the frame's lower left corner in the target (px) */
};
