// Line and point overlays. Compiled twice: with POINTS defined, points are round (discarded
// outside the disc, a darker rim) when u_points is 1; without it there is no discard at all,
// so llvmpipe keeps its early depth test for the thousands of roadmap edges.
in vec4 v_color;

uniform float u_points;

out vec4 frag_color;

void main() {
  vec4 c = v_color;
#ifdef POINTS
  if (u_points > 0.5) {
    vec2 d = gl_PointCoord * 2.0 - 1.0;
    float r = dot(d, d);
    if (r > 1.0) discard;
    c.rgb *= mix(1.0, 0.6, smoothstep(0.45, 0.9, r));
  }
#endif
  frag_color = c;
}
