// Bodies: unit primitives and meshes, instanced. Per instance: the model matrix as three rows
// (unit shape -> world, scale included), the normal matrix (inverse transpose of its linear
// part, computed on the CPU) as three columns, the colour (display values, alpha) and flags.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 i_row0;
layout(location = 3) in vec4 i_row1;
layout(location = 4) in vec4 i_row2;
layout(location = 5) in vec3 i_normal0;
layout(location = 6) in vec3 i_normal1;
layout(location = 7) in vec3 i_normal2;
layout(location = 8) in vec4 i_color;
layout(location = 9) in float i_flags;

uniform mat4 u_view_proj;

out vec3 v_world;
out vec3 v_normal;
out vec4 v_color;  // linear rgb, alpha
flat out int v_flags;

void main() {
  vec4 p = vec4(a_position, 1.0);
  vec3 world = vec3(dot(i_row0, p), dot(i_row1, p), dot(i_row2, p));
  v_world = world;
  v_normal = mat3(i_normal0, i_normal1, i_normal2) * a_normal;
  v_color = vec4(i_color.rgb * i_color.rgb, i_color.a);  // gamma 2 (common.glsl)
  v_flags = int(i_flags + 0.5);
  gl_Position = u_view_proj * vec4(world, 1.0);
}
