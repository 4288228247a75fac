#version 450
// maxGeometryTotalOutputComponents: 128 vertices x 8 components (two vec4s)
// = 1024; points over the first four rows of the 32x32 target.
layout(points) in;
layout(points, max_vertices = 128) out;
layout(location = 0) flat out vec4 a;
layout(location = 1) flat out vec4 b;
void main() {
  for (int i = 0; i < 128; ++i) {
    vec2 pixel = vec2(float(i % 32) + 0.5, float(i / 32) + 0.5);
    gl_Position = vec4(pixel / 16.0 - 1.0, 0.0, 1.0);
    a = vec4(float(i) / 255.0, 0.0, 0.25, 0.5);
    b = vec4(0.0, float(127 - i) / 255.0, 0.5, 0.5);
    EmitVertex();
  }
}
