// Ground: a light floor with an anti-aliased grid (minor lines every metre, major every five,
// the x and y axes tinted), shadowed by the key light, fading into the background with
// distance.
in vec3 v_world;
in vec4 v_light_clip;

uniform vec3 u_light_dir;
uniform float u_grid;  // 1: draw the grid

out vec4 frag_color;

float grid_line(vec2 coord, float width) {
  vec2 d = fwidth(coord);
  vec2 g = abs(fract(coord - 0.5) - 0.5) / max(d, vec2(1e-6));
  return 1.0 - clamp(min(g.x, g.y) - width + 1.0, 0.0, 1.0);
}

void main() {
  const vec3 floor_color = vec3(0.80, 0.80, 0.78) * vec3(0.80, 0.80, 0.78);  // linear
  const vec3 minor_color = vec3(0.62 * 0.62);
  const vec3 major_color = vec3(0.48 * 0.48, 0.48 * 0.48, 0.50 * 0.50);
  const vec3 x_color = vec3(0.75 * 0.75, 0.30 * 0.30, 0.30 * 0.30);
  const vec3 y_color = vec3(0.30 * 0.30, 0.62 * 0.62, 0.32 * 0.32);
  vec3 c = floor_color;
  if (u_grid > 0.5) {
    // Fade the minor lines where they get denser than a few pixels apart.
    float minor_fade = 1.0 - smoothstep(0.15, 0.45, max(fwidth(v_world.x), fwidth(v_world.y)));
    float minor = grid_line(v_world.xy, 0.5) * minor_fade;
    float major = grid_line(v_world.xy / 5.0, 1.0);
    c = mix(c, minor_color, minor * 0.8);
    c = mix(c, major_color, major * 0.9);
    vec2 axis = abs(v_world.xy) / max(fwidth(v_world.xy), vec2(1e-6));
    c = mix(c, x_color, (1.0 - clamp(axis.y - 0.5, 0.0, 1.0)) * 0.8);
    c = mix(c, y_color, (1.0 - clamp(axis.x - 0.5, 0.0, 1.0)) * 0.8);
  }
  float shadow = shadow_factor(v_light_clip);
  float key = max(u_light_dir.z, 0.0);
  vec3 lit = c * (vec3(0.42, 0.44, 0.48) + vec3(1.0, 0.96, 0.88) * 0.75 * key * shadow);
  frag_color = vec4(to_srgb(apply_fog(lit, v_world)), 1.0);
}
