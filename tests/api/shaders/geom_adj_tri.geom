#version 450
// Triangles with adjacency: the rectangle spanned by adjacent vertices 1 and 3,
// in the colour of adjacent vertex 5 (the triangle's own vertices 0, 2, 4 are
// not drawn), so each of the six inputs must arrive in its place.
layout(triangles_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 color;
void main() {
  vec2 a = gl_in[1].gl_Position.xy, b = gl_in[3].gl_Position.xy;
  vec2 corner[4] = vec2[](vec2(a.x, a.y), vec2(b.x, a.y), vec2(a.x, b.y), vec2(b.x, b.y));
  for (int i = 0; i < 4; ++i) {
    gl_Position = vec4(corner[i], 0.0, 1.0);
    color = vcolor[5];
    EmitVertex();
  }
}
