#version 450
// Vectors and matrices from a std140 UBO (column- and row-major) and an std430 SSBO.
layout(local_size_x = 8) in;
layout(std140, set = 0, binding = 0) uniform U {
  mat4 m;                   // column-major, stride 16
  layout(row_major) mat3 r; // row-major, stride 16
  vec3 v3[4];               // array stride 16
  mat2 m2;
} u;
layout(std430, set = 0, binding = 1) writeonly buffer O { float o[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  vec4 v = vec4(float(i), 1.0, -2.0, 0.5);
  uint k = 0u;
  uint base = i * 64u;
  vec4 mv = u.m * v;            for (int c = 0; c < 4; ++c) o[base + k++] = mv[c];
  vec4 vm = v * u.m;            for (int c = 0; c < 4; ++c) o[base + k++] = vm[c];
  vec3 rv = u.r * v.xyz;        for (int c = 0; c < 3; ++c) o[base + k++] = rv[c];
  mat4 mm = u.m * transpose(u.m);
  o[base + k++] = mm[1][2];
  o[base + k++] = mm[3][0];
  o[base + k++] = dot(v, vec4(u.v3[i & 3u], 1.0));
  vec3 cr = cross(u.v3[1], u.v3[2]); for (int c = 0; c < 3; ++c) o[base + k++] = cr[c];
  o[base + k++] = length(u.v3[3]);
  vec3 nv = normalize(u.v3[0] + vec3(1.0)); for (int c = 0; c < 3; ++c) o[base + k++] = nv[c];
  o[base + k++] = determinant(u.m2);
  mat2 inv = inverse(u.m2);
  o[base + k++] = inv[0][0]; o[base + k++] = inv[0][1]; o[base + k++] = inv[1][0]; o[base + k++] = inv[1][1];
  o[base + k++] = determinant(u.r);
  mat3 outer = outerProduct(u.v3[1], u.v3[2]);
  o[base + k++] = outer[2][1];
  o[base + k++] = v[i & 3u];                  // dynamic component index
  o[base + k++] = u.m[i & 3u][(i + 1u) & 3u]; // dynamic matrix indices (memory)
  vec4 sw = v.wzyx * 2.0;       for (int c = 0; c < 4; ++c) o[base + k++] = sw[c];
  mat3 mr = mat3(u.r) * 2.0;
  o[base + k++] = mr[0][1];
  float count = float(k);
  o[base + k++] = count;
}
