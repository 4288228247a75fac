#version 450
// Barycentric over the three control points, vertex 0's colour (clockwise).
layout(triangles, fractional_odd_spacing, cw) in;
layout(location = 0) in vec4 tcolor[];
layout(location = 0) out vec4 color;
void main() {
  gl_Position = gl_TessCoord.x * gl_in[0].gl_Position + gl_TessCoord.y * gl_in[1].gl_Position +
                gl_TessCoord.z * gl_in[2].gl_Position;
  color = tcolor[0];
}
