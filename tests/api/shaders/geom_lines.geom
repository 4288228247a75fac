#version 450
// Each point becomes two horizontal line strips of 6 pixels, on its row and 4
// rows below, cut by EndPrimitive (without the cut a third, slanted line
// would join them).
layout(points) in;
layout(line_strip, max_vertices = 4) out;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 color;
void main() {
  vec2 c = gl_in[0].gl_Position.xy;  // a pixel centre
  const float px = 1.0 / 16.0;
  for (int row = 0; row < 2; ++row) {
    for (int end = 0; end < 2; ++end) {
      gl_Position = vec4(c.x + (end == 0 ? -3.0 : 3.0) * px, c.y + float(row) * 4.0 * px, 0.0, 1.0);
      color = vcolor[0];
      EmitVertex();
    }
    EndPrimitive();
  }
}
