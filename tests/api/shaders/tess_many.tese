#version 450
// The quad of control points 0-3; red = output 19's total / 255 (210), green =
// output 7's value / 255 (8).
layout(quads, equal_spacing, ccw) in;
layout(location = 0) in float value[];
layout(location = 1) in float total[];
layout(location = 0) out vec4 color;
void main() {
  float u = gl_TessCoord.x, v = gl_TessCoord.y;
  vec4 a = mix(gl_in[0].gl_Position, gl_in[1].gl_Position, u);
  vec4 b = mix(gl_in[3].gl_Position, gl_in[2].gl_Position, u);
  gl_Position = mix(a, b, v);
  color = vec4(total[19] / 255.0, value[7] / 255.0, 0.0, 1.0);
}
