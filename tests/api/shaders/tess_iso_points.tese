#version 450
// Isolines in point mode: each domain point at (u, v) of the control
// points' rectangle (0: the (0,0) corner, 2: the (1,1) corner).
layout(isolines, equal_spacing, point_mode) in;
layout(location = 0) out vec4 color;
void main() {
  vec4 lo = gl_in[0].gl_Position, hi = gl_in[2].gl_Position;
  gl_Position = vec4(mix(lo.xy, hi.xy, gl_TessCoord.xy), 0.0, 1.0);
  color = vec4(1.0, gl_TessCoord.x, gl_TessCoord.y, 1.0);
}
