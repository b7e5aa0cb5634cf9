// Shared by the fragment shaders that light and colour: display <-> linear colour, the fog that
// fades everything into the background far from the scene. Prepended after the #version line.
//
// Gamma 2 stands in for sRGB's curve (a square and a square root instead of two pow() per
// channel): on llvmpipe pow() is a large share of a fragment's cost, and the difference is a
// few levels in the darkest shades.
vec3 to_linear(vec3 c) { return c * c; }
vec3 to_srgb(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }

uniform vec3 u_background;   // linear
uniform vec3 u_fog_center;   // world
uniform vec2 u_fog_range;    // start, end distance from u_fog_center in the ground plane

vec3 apply_fog(vec3 c, vec3 world) {
  float d = length(world.xy - u_fog_center.xy);
  float f = smoothstep(u_fog_range.x, u_fog_range.y, d);
  return mix(c, u_background, f);
}

// Shadow of the key light: one lookup of the hardware-compared depth map with linear filtering,
// i.e. a 2x2 percentage-closer filter (soft by one texel), free of acne with the normal-offset
// bias applied in the vertex shader.
uniform sampler2DShadow u_shadow_map;
uniform float u_shadow_on;

float shadow_factor(vec4 light_clip) {
  if (u_shadow_on < 0.5) return 1.0;
  vec3 p = light_clip.xyz / light_clip.w * 0.5 + 0.5;
  if (p.x <= 0.0 || p.x >= 1.0 || p.y <= 0.0 || p.y >= 1.0 || p.z >= 1.0) return 1.0;
  return texture(u_shadow_map, p);
}
