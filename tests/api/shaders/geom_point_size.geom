#version 450
// shaderTessellationAndGeometryPointSize: each input point goes on with
// gl_PointSize 1, 3 or 8 (by gl_PrimitiveIDIn % 3) and its colour.
layout(points) in;
layout(points, max_vertices = 1) out;
layout(location = 0) in vec4 vcolor[];
layout(location = 0) out vec4 color;
void main() {
  const float sizes[3] = float[](1.0, 3.0, 8.0);
  gl_Position = gl_in[0].gl_Position;
  gl_PointSize = sizes[gl_PrimitiveIDIn % 3];
  color = vcolor[0];
  EmitVertex();
}
