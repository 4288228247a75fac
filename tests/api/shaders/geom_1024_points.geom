#version 450
// maxGeometryOutputVertices: 1024 points from one input point, one per pixel
// of the 32x32 target (row-major), each with one output component. glslang
// stops max_vertices at its default 256: the test sets OutputVertices to 1024
// in the SPIR-V.
layout(points) in;
layout(points, max_vertices = 256) out;
layout(location = 0) flat out float value;
void main() {
  for (int i = 0; i < 1024; ++i) {
    vec2 pixel = vec2(float(i % 32) + 0.5, float(i / 32) + 0.5);
    gl_Position = vec4(pixel / 16.0 - 1.0, 0.0, 1.0);
    value = float((i * 7) % 251 + 1) / 255.0;
    EmitVertex();
  }
}
