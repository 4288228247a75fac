#version 450
// Reads a std430 uniform block (uniformBufferStandardLayout) and a scalar
// storage block (scalarBlockLayout) and writes every member, as floats, in order.
#extension GL_EXT_scalar_block_layout : require
layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 0) uniform U {
  float a[4];   // stride 4 (std140 would be 16)
  vec3 b;       // offset 16
  float c;      // offset 28, packed into b's last four bytes
  vec2 d[2];    // offset 32, stride 8
} u;
layout(scalar, set = 0, binding = 1) buffer S {
  float e;      // offset 0
  vec3 f[2];    // offset 4, stride 12
  vec2 g;       // offset 28
  mat2x3 h;     // offset 36, columns of 12 bytes
} s;
layout(std430, set = 0, binding = 2) buffer O { float o[]; };
void main() {
  uint k = 0;
  for (int i = 0; i < 4; ++i) o[k++] = u.a[i];
  for (int i = 0; i < 3; ++i) o[k++] = u.b[i];
  o[k++] = u.c;
  for (int i = 0; i < 2; ++i) { o[k++] = u.d[i].x; o[k++] = u.d[i].y; }
  o[k++] = s.e;
  for (int i = 0; i < 2; ++i) for (int j = 0; j < 3; ++j) o[k++] = s.f[i][j];
  o[k++] = s.g.x; o[k++] = s.g.y;
  for (int i = 0; i < 2; ++i) for (int j = 0; j < 3; ++j) o[k++] = s.h[i][j];
  // A store through the scalar layout: f[1] = f[0] + 1.
  s.f[1] = s.f[0] + vec3(1.0);
}
