#version 450
// Composites: matrix inverses, boolean vectors, integer vectors, whole-struct
// and whole-array copies, dynamic vector inserts, 2D shared arrays, out-parameters.
layout(local_size_x = 4, local_size_y = 4) in;
struct Pair { ivec2 a; float b[3]; };
layout(std430, set = 0, binding = 0) readonly buffer In { mat4 m4; mat3 m3; Pair pairs[4]; } src;
layout(std430, set = 0, binding = 1) writeonly buffer Out { float f[]; } dst;
layout(std430, set = 0, binding = 2) writeonly buffer OutI { int i[]; } dsti;
shared int grid[4][4];

void split(float x, out float whole, out float frac) { whole = floor(x); frac = x - whole; }

void main() {
  uint lin = gl_LocalInvocationIndex;
  uvec2 lid = gl_LocalInvocationID.xy;
  grid[lid.y][lid.x] = int(lin) * 3;
  barrier();
  uint fb = lin * 48u, ib = lin * 16u;
  mat4 inv4 = inverse(src.m4);
  mat4 id4 = src.m4 * inv4;
  for (int c = 0; c < 4; ++c) for (int r = 0; r < 4; ++r) dst.f[fb + uint(c * 4 + r)] = id4[c][r];
  mat3 inv3 = inverse(src.m3);
  mat3 id3 = inv3 * src.m3;
  for (int c = 0; c < 3; ++c) for (int r = 0; r < 3; ++r) dst.f[fb + 16u + uint(c * 3 + r)] = id3[c][r];
  dst.f[fb + 25u] = determinant(src.m4);
  Pair p = src.pairs[lin & 3u];            // whole-struct copy from a buffer
  Pair q[2] = Pair[2](p, src.pairs[0]);    // array of structs in Function storage
  q[lin & 1u].b[1] += 100.0;
  dst.f[fb + 26u] = q[0].b[1] + q[1].b[2];
  vec4 v = vec4(1.0, 2.0, 3.0, 4.0);
  v[lin & 3u] = -1.0;                      // dynamic insert into a vector value
  v.y += 0.5;
  dst.f[fb + 27u] = v.x + v.y * 10.0 + v.z * 100.0 + v.w * 1000.0;
  bvec3 gt = greaterThan(vec3(v.xyz), vec3(1.5));
  vec3 sel = mix(vec3(7.0), vec3(9.0), gt);
  dst.f[fb + 28u] = sel.x + sel.y + sel.z;
  dst.f[fb + 29u] = any(gt) ? 1.0 : 0.0;
  dst.f[fb + 30u] = all(gt) ? 1.0 : 0.0;
  float w, fr;
  split(float(lin) * 1.25, w, fr);
  dst.f[fb + 31u] = w + fr * 10.0;
  ivec3 iv = ivec3(int(lin), -2, 5) * ivec3(3, int(lin), -1) + p.a.xyx;
  uvec4 uv = uvec4(lin) << uvec4(0u, 1u, 2u, 31u);
  dsti.i[ib + 0u] = iv.x; dsti.i[ib + 1u] = iv.y; dsti.i[ib + 2u] = iv.z;
  dsti.i[ib + 3u] = int(uv.x ^ uv.y ^ uv.z ^ uv.w);
  dsti.i[ib + 4u] = grid[(lid.y + 1u) & 3u][(lid.x + 2u) & 3u];
  dsti.i[ib + 5u] = int(clamp(uvec2(lin, 20u - lin), uvec2(2u), uvec2(9u)).y);
}
