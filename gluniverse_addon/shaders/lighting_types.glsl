/* Uniform blocks of the GL-Universe lighting model (std140, every member a vec4).
 * Filled by gluniverse_addon/core/lighting.py: pack_light() and pack_material(). */
struct GluLight {
  vec4 position;       /* xyz: point light position (eye-relative) or unit direction; w: 1 = directional */
  vec4 ambient;        /* rgb: La */
  vec4 color;          /* rgb: Lc, diffuse and specular */
  vec4 attenuation;    /* kc, kl, kq, unused */
  vec4 global_ambient; /* rgb: Ga */
  vec4 model;          /* x: 0 = Blinn-Phong, 1 = Phong */
};
struct GluMaterial {
  vec4 emissive;       /* rgb: Me */
  vec4 ambient;        /* rgb: Ma */
  vec4 diffuse;        /* rgb: Md */
  vec4 specular;       /* rgb: Ms; w: shininess alpha */
};
