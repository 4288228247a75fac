#version 450
// shaderTessellationAndGeometryPointSize: isolines in point mode (one line of
// two segments: u = 0, 1/2, 1), each point placed from a table and given
// gl_PointSize 1, 3 or 8.
layout(isolines, equal_spacing, point_mode) in;
layout(location = 0) out vec4 color;
void main() {
  const vec2 pixel[3] = vec2[](vec2(6.5, 6.5), vec2(16.5, 8.5), vec2(12.0, 22.0));
  const float sizes[3] = float[](1.0, 3.0, 8.0);
  int i = int(round(gl_TessCoord.x * 2.0));
  gl_Position = vec4(pixel[i] / 16.0 - 1.0, 0.0, 1.0);
  gl_PointSize = sizes[i];
  color = vec4(i == 0 ? 1.0 : 0.0, i == 1 ? 1.0 : 0.0, i == 2 ? 1.0 : 0.0, 1.0);
}
