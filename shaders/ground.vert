// The ground plane z = 0: one quad spanning u_extent (min x, min y, max x, max y).
layout(location = 0) in vec2 a_corner;  // in [0, 1]^2

uniform vec4 u_extent;
uniform mat4 u_view_proj;

out vec3 v_world;

void main() {
  vec3 world = vec3(mix(u_extent.xy, u_extent.zw, a_corner), 0.0);
  v_world = world;
  gl_Position = u_view_proj * vec4(world, 1.0);
}
