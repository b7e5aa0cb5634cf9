// Depth-only pass from the key light, instanced like body.vert.
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec4 i_row0;
layout(location = 3) in vec4 i_row1;
layout(location = 4) in vec4 i_row2;

uniform mat4 u_light_view_proj;

void main() {
  vec4 p = vec4(a_position, 1.0);
  gl_Position = u_light_view_proj * vec4(dot(i_row0, p), dot(i_row1, p), dot(i_row2, p), 1.0);
}
