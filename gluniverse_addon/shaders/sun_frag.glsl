/* The Sun's surface: the report's model (emissive times the texture) darkened toward the limb by
 * the Neckel & Labs (1994) polynomial, normalised to its disc mean so the disc's light is unchanged. */
#include "lighting.glsl"
#include "srgb.glsl"

void main()
{
  vec3 T = texture(albedo, v_uv).rgb;
  vec3 c = glu_shade(v_position, v_normal, T, vec3(0.0), light, material);
  c *= glu_limb_darkening(dot(normalize(v_normal), normalize(-v_position)), u_limb);
  fragColor = vec4(glu_encode(c, xf.target.x), 1.0);
}
