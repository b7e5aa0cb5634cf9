// Lighting: a hemisphere ambient (sky above, warm ground bounce below), a key light, a cool
// fill light from the opposite side, a little Blinn-Phong specular, and a height term that
// darkens what is near the floor (a cheap stand-in for ambient occlusion). Shadows fall on the
// ground (planar projection, renderer.cpp), not on bodies. Highlighted bodies get a red tint
// and a rim; ghosts are desaturated and translucent.
in vec3 v_world;
in vec3 v_normal;
in vec4 v_color;
flat in int v_flags;

uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform vec3 u_fill_dir;
uniform float u_two_sided;

out vec4 frag_color;

void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (u_two_sided > 0.5 && dot(n, v) < 0.0) n = -n;
  vec3 base = v_color.rgb;  // linear already (body.vert)
  bool ghost = (v_flags & 2) != 0;
  bool high = (v_flags & 1) != 0;
  if (ghost) base = mix(base, vec3(dot(base, vec3(0.3, 0.59, 0.11))), 0.35);

  float hemi = 0.5 + 0.5 * n.z;
  vec3 ambient = mix(vec3(0.20, 0.18, 0.16), vec3(0.42, 0.46, 0.52), hemi);
  float occlusion = mix(0.55, 1.0, clamp(v_world.z * 1.7, 0.0, 1.0));
  float key = max(dot(n, u_light_dir), 0.0);
  float fill = max(dot(n, u_fill_dir), 0.0);
  vec3 h = normalize(u_light_dir + v);
  float s = max(dot(n, h), 0.0);
  s *= s;  // ^2
  s *= s;  // ^4
  s *= s;  // ^8
  s *= s;  // ^16
  s *= s;  // ^32: the highlight's exponent, by squaring (no pow)

  vec3 c = base * (ambient * occlusion + vec3(1.0, 0.96, 0.88) * 1.05 * key +
                   vec3(0.55, 0.62, 0.75) * 0.22 * fill) +
           vec3(0.25 * s);
  if (high) {
    float rim = 1.0 - max(dot(n, v), 0.0);
    rim *= rim;
    c = mix(c, vec3(0.9, 0.08, 0.02), 0.6) + vec3(1.0, 0.3, 0.05) * (0.12 + rim);
  }
  frag_color = vec4(to_srgb(apply_fog(c, v_world)), v_color.a);
}
