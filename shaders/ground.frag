// Ground: a light floor with an anti-aliased grid (minor lines every metre, faded out where they
// crowd, major lines every five, the x axis red and the y axis green), lit by the key light
// unless the stencil marks it shadowed (u_shadowed), fading into the background with distance.
in vec3 v_world;

uniform vec3 u_light_dir;
uniform float u_grid;      // 1: draw the grid
uniform float u_shadowed;  // 1: the key light is blocked here
// Overlays drawn once into a floor texture (roadmaps of planar robots, renderer.cpp), over the
// rectangle u_floor_rect (min x, min y, max x, max y): premultiplied display colour + coverage.
uniform float u_floor_on;
uniform vec4 u_floor_rect;
uniform sampler2D u_floor;

out vec4 frag_color;

void main() {
  const vec3 floor_color = vec3(0.80, 0.80, 0.78) * vec3(0.80, 0.80, 0.78);  // linear
  const vec3 minor_color = vec3(0.62 * 0.62);
  const vec3 major_color = vec3(0.48 * 0.48, 0.48 * 0.48, 0.50 * 0.50);
  const vec3 x_color = vec3(0.75 * 0.75, 0.30 * 0.30, 0.30 * 0.30);
  const vec3 y_color = vec3(0.30 * 0.30, 0.62 * 0.62, 0.32 * 0.32);
  vec3 c = floor_color;
  if (u_grid > 0.5) {
    vec2 p = v_world.xy;
    vec2 d = max(fwidth(p), vec2(1e-6));  // metres per pixel, once for every line below
    vec2 g1 = abs(fract(p - 0.5) - 0.5) / d;               // pixels to the nearest 1 m line
    vec2 g5 = abs(fract(p * 0.2 - 0.5) - 0.5) * 5.0 / d;   // ... 5 m line
    vec2 ga = abs(p) / d;                                   // ... axis
    float minor = (1.0 - clamp(min(g1.x, g1.y) + 0.5, 0.0, 1.0)) *
                  (1.0 - smoothstep(0.15, 0.45, max(d.x, d.y)));
    float major = 1.0 - clamp(min(g5.x, g5.y), 0.0, 1.0);
    c = mix(c, minor_color, minor * 0.8);
    c = mix(c, major_color, major * 0.9);
    c = mix(c, x_color, (1.0 - clamp(ga.y - 0.5, 0.0, 1.0)) * 0.8);
    c = mix(c, y_color, (1.0 - clamp(ga.x - 0.5, 0.0, 1.0)) * 0.8);
  }
  float key = max(u_light_dir.z, 0.0) * (1.0 - u_shadowed);
  vec3 lit = c * (vec3(0.42, 0.44, 0.48) + vec3(1.0, 0.96, 0.88) * 0.75 * key);
  if (u_floor_on > 0.5) {
    vec2 uv = (v_world.xy - u_floor_rect.xy) / (u_floor_rect.zw - u_floor_rect.xy);
    if (uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0) {
      vec4 o = texture(u_floor, uv);
      if (o.a > 0.004) lit = mix(lit, to_linear(o.rgb / o.a), min(o.a * 1.3, 1.0));
    }
  }
  frag_color = vec4(to_srgb(apply_fog(lit, v_world)), 1.0);
}
