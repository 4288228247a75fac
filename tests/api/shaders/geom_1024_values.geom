#version 450
// maxGeometryOutputVertices x maxGeometryTotalOutputComponents at once, as
// the validation layer counts them: 1024 points of one component and no
// gl_PerVertex (no position: nothing to see, the statistics count them).
// glslang stops max_vertices at 256: the test sets 1024 in the SPIR-V.
layout(points) in;
layout(points, max_vertices = 256) out;
layout(location = 0) flat out float value;
void main() {
  for (int i = 0; i < 1024; ++i) {
    value = float(i);
    EmitVertex();
  }
}
