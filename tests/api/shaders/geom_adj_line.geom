#version 450
// Lines with adjacency: the rectangle spanned by vertices 0 and 3 (the
// neighbours), in the colour of vertex 2 plus gl_PrimitiveIDIn / 255 in alpha.
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 color;
void main() {
  vec2 a = gl_in[0].gl_Position.xy, b = gl_in[3].gl_Position.xy;
  vec2 corner[4] = vec2[](vec2(a.x, a.y), vec2(b.x, a.y), vec2(a.x, b.y), vec2(b.x, b.y));
  for (int i = 0; i < 4; ++i) {
    gl_Position = vec4(corner[i], 0.0, 1.0);
    color = vec4(vcolor[2].rgb, float(gl_PrimitiveIDIn) / 255.0);
    EmitVertex();
  }
}
