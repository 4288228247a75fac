#version 450
// Control points 0-3 are the quad's corners; red = invocation 31's total,
// green = control point 31's green (fractional even spacing, clockwise).
layout(quads, fractional_even_spacing, cw) in;
layout(location = 1) in float green[];
layout(location = 2) in float total[];
layout(location = 0) out vec4 color;
void main() {
  float u = gl_TessCoord.x, v = gl_TessCoord.y;
  vec4 a = mix(gl_in[0].gl_Position, gl_in[1].gl_Position, u);
  vec4 b = mix(gl_in[3].gl_Position, gl_in[2].gl_Position, u);
  gl_Position = mix(a, b, v);
  color = vec4(total[31], green[31], 0.0, 1.0);
}
