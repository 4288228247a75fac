#version 450
// maxGeometryTotalOutputComponents as the validation layer counts it (the
// Location variables and gl_PerVertex's 7 components): 64 vertices x (4 + 4 +
// 1 + 7) = 1024; points over the first two rows of the 32x32 target.
layout(points) in;
layout(points, max_vertices = 64) out;
layout(location = 0) flat out vec4 a;
layout(location = 1) flat out vec4 b;
layout(location = 2) flat out float c;
void main() {
  for (int i = 0; i < 64; ++i) {
    vec2 pixel = vec2(float(i % 32) + 0.5, float(i / 32) + 0.5);
    gl_Position = vec4(pixel / 16.0 - 1.0, 0.0, 1.0);
    a = vec4(float(i) / 255.0, 0.0, 0.25, 0.5);
    b = vec4(0.0, float(127 - i) / 255.0, 0.5, 0.5);
    c = 0.125;
    EmitVertex();
  }
}
