#version 450
// Doubles (shaderFloat64): arithmetic, compares, conversions, GLSL.std.450
// functions, vectors, matrices and every memory class; 64 results per
// invocation (integers as the words of a double), compared with C++ double
// math in tests/compiler/float64_test.cpp.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8) in;
struct In {
  double a;
  double b;
  double c;
  float f;
  int i;
  uint u;
  uint pad;
  int64_t l;
};
layout(std430, set = 0, binding = 0) readonly buffer A { In v[]; } inp;
layout(std430, set = 0, binding = 1) writeonly buffer B { double r[]; } outp;
// Layouts: a column-major and a row-major dmat3 (columns / rows 32 bytes
// apart), a dvec3, a double and a dvec2 at their std430 offsets 192, 216, 224.
layout(std430, set = 0, binding = 2) buffer M {
  dmat3 m;
  layout(row_major) dmat3 rm;
  dvec3 v3;
  double s;
  dvec2 v2;
  layout(row_major) dmat3 wrm;  // written by invocation 0 only (256, 352, 448)
  dmat3 wm;
  dvec2 wv;
} mem;
// std140: array elements 16 bytes apart, the dvec3 at 32.
layout(std140, set = 0, binding = 3) uniform U { double d[2]; dvec3 u3; } ub;
layout(push_constant) uniform P { double k; } pc;
layout(constant_id = 0) const double kSpec = 0.5lf;
shared dvec2 sh[8];

double bits(uint lo, uint hi) { return packDouble2x32(uvec2(lo, hi)); }
double word(uint v) { return packDouble2x32(uvec2(v, 0u)); }
double word64(uint64_t v) { return packDouble2x32(unpackUint2x32(v)); }

void main() {
  uint g = gl_GlobalInvocationID.x;
  In x = inp.v[g];
  double a = x.a, b = x.b, c = x.c;
  uint o = g * 64u;
  outp.r[o + 0] = a + b;
  outp.r[o + 1] = a - b;
  outp.r[o + 2] = a * b;
  outp.r[o + 3] = a / b;
  outp.r[o + 4] = mod(a, b);
  outp.r[o + 5] = -a;
  outp.r[o + 6] = abs(a);
  outp.r[o + 7] = sign(a);
  outp.r[o + 8] = floor(a);
  outp.r[o + 9] = ceil(a);
  outp.r[o + 10] = trunc(a);
  outp.r[o + 11] = round(a);
  outp.r[o + 12] = roundEven(a);
  outp.r[o + 13] = fract(a);
  outp.r[o + 14] = sqrt(a);
  outp.r[o + 15] = inversesqrt(a);
  outp.r[o + 16] = min(a, b);
  outp.r[o + 17] = max(a, b);
  outp.r[o + 18] = clamp(a, b, c);
  outp.r[o + 19] = mix(a, b, c);
  outp.r[o + 20] = step(b, a);
  outp.r[o + 21] = smoothstep(b, c, a);
  outp.r[o + 22] = fma(a, b, c);
  outp.r[o + 23] = ldexp(a, x.i % 64);
  int e;
  outp.r[o + 24] = frexp(a, e);
  outp.r[o + 25] = word(uint(e));
  double whole;
  outp.r[o + 26] = modf(a, whole);
  outp.r[o + 27] = whole;
  outp.r[o + 28] = double(x.f);
  outp.r[o + 29] = word(floatBitsToUint(float(a)));
  outp.r[o + 30] = word(uint(int(a)));
  outp.r[o + 31] = word(uint(a));
  outp.r[o + 32] = double(x.i);
  outp.r[o + 33] = double(x.u);
  outp.r[o + 34] = double(x.l);
  outp.r[o + 35] = double(uint64_t(x.l));
  outp.r[o + 36] = word64(uint64_t(int64_t(a)));
  outp.r[o + 37] = word64(uint64_t(a));
  bvec2 lt = lessThan(dvec2(a, b), dvec2(b, a));
  outp.r[o + 38] = word((a < b ? 1u : 0u) | (a <= b ? 2u : 0u) | (a > b ? 4u : 0u) | (a >= b ? 8u : 0u) |
                        (a == b ? 16u : 0u) | (a != b ? 32u : 0u) | (isnan(a) ? 64u : 0u) | (isinf(a) ? 128u : 0u) |
                        (!(a >= b) ? 256u : 0u) | (lt.y ? 512u : 0u) | (any(isnan(dvec2(b, c))) ? 1024u : 0u));
  dvec2 sel = a < b ? dvec2(a, c) : dvec2(b, c * 2.0lf);
  outp.r[o + 39] = sel.x;
  outp.r[o + 40] = sel.y;
  dvec3 v = dvec3(a, b, c), w = dvec3(b, c, a), u = dvec3(c, a, b);
  outp.r[o + 41] = length(v);
  outp.r[o + 42] = dot(v, w);
  dvec3 cr = cross(v, w);
  outp.r[o + 43] = cr.x;
  outp.r[o + 44] = cr.z;
  outp.r[o + 45] = normalize(v).y;
  outp.r[o + 46] = distance(v, w);
  outp.r[o + 47] = reflect(v, w).z;
  outp.r[o + 48] = refract(v, w, 0.5lf).x;
  outp.r[o + 49] = faceforward(v, w, u).y;
  dmat3 mm = dmat3(v, w, u);
  outp.r[o + 50] = determinant(mm);
  dmat2 inv = inverse(dmat2(a, b, c, 1.0lf));
  outp.r[o + 51] = inv[0][0];
  outp.r[o + 52] = inv[1][0];
  outp.r[o + 53] = (mm * w).y;
  outp.r[o + 54] = (w * mm).z;
  outp.r[o + 55] = (mm * transpose(mm))[2][1];
  outp.r[o + 56] = (outerProduct(v, w) * 3.0lf)[1][2];
  double arr[4] = double[4](a, b, c, pc.k);
  arr[x.u & 3u] += 1.0lf;
  outp.r[o + 57] = arr[(x.u + 1u) & 3u] - arr[x.u & 3u];
  uint lid = gl_LocalInvocationID.x;
  sh[lid] = dvec2(a, b);
  outp.r[o + 58] = sh[lid].y - sh[lid].x * kSpec;
  uint ci = x.u % 3u, ri = (x.u / 3u) % 3u;
  outp.r[o + 59] = mem.m[ci][ri] + mem.rm[ci][ri] * 1000.0lf;
  outp.r[o + 60] = (mem.m * mem.v3).y + (mem.rm * mem.v3).x;
  outp.r[o + 61] = mem.v3[ci] + mem.s + mem.v2.y;
  outp.r[o + 62] = ub.d[x.u & 1u] + ub.u3.z;
  uvec2 halves = unpackDouble2x32(a);
  outp.r[o + 63] = bits(halves.y, halves.x);
  if (g == 0u) {
    mem.wrm[2][0] = 42.5lf;
    mem.wm[1][2] = -7.25lf;
    mem.wv = dvec2(a, pc.k);
  }
}
