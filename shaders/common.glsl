// Shared by the fragment shaders that light and colour: display <-> linear colour, and the fog
// that fades everything into the background far from the scene. Prepended after #version.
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
