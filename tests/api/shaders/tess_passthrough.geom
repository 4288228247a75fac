#version 450
// After tessellation: each triangle passed on in its own colour (blue from
// the evaluation stage's green).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
layout(location = 0) in vec4 color[];
layout(location = 0) out vec4 gcolor;
void main() {
  for (int i = 0; i < 3; ++i) {
    gl_Position = gl_in[i].gl_Position;
    gcolor = vec4(0.0, 1.0, color[i].g, 1.0);
    EmitVertex();
  }
}
