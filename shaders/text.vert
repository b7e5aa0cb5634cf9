// Labels: screen-space quads (pixels, origin top-left) from stb_easy_font.
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec4 a_color;

uniform vec2 u_viewport;

out vec4 v_color;

void main() {
  v_color = a_color;
  vec2 ndc = a_pixel / u_viewport * 2.0 - 1.0;
  gl_Position = vec4(ndc.x, -ndc.y, 0.0, 1.0);
}
