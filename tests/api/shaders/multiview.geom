#version 450
#extension GL_EXT_multiview : require
// multiviewGeometryShader: each triangle moved 4 pixels to the right per view.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
void main() {
  for (int i = 0; i < 3; ++i) {
    gl_Position = gl_in[i].gl_Position + vec4(0.25 * float(gl_ViewIndex), 0.0, 0.0, 0.0);
    EmitVertex();
  }
}
