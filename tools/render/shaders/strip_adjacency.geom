#version 450
// Triangles with adjacency drawn as their triangle (inputs 0, 2, 4), each
// corner's colour the mean of its own and that of the adjacent vertex that
// follows it (1, 3, 5), so every input shows in the image.
layout(triangles_adjacency) in;
layout(triangle_strip, max_vertices = 3) out;
layout(location = 0) in vec4 v_color[];
layout(location = 0) out vec4 g_color;
void main() {
  for (int i = 0; i < 6; i += 2) {
    gl_Position = gl_in[i].gl_Position;
    g_color = 0.5 * (v_color[i] + v_color[i + 1]);
    EmitVertex();
  }
}
