// Planar shadows: the bodies flattened onto the ground along the key light (u_matrix is the
// view-projection times that flattening), instanced like body.vert. They only mark the stencil
// buffer; the ground is then drawn darker where it is marked.
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec4 i_row0;
layout(location = 3) in vec4 i_row1;
layout(location = 4) in vec4 i_row2;

uniform mat4 u_matrix;

void main() {
  vec4 p = vec4(a_position, 1.0);
  gl_Position = u_matrix * vec4(dot(i_row0, p), dot(i_row1, p), dot(i_row2, p), 1.0);
}
