// Doubles (shaderFloat64) against C++ double arithmetic done here, bit for
// bit: + - * / sqrt are correctly rounded in both, so they must agree
// exactly; the other functions are computed here with the formula (and the
// operation order) the Vulkan/GLSL definition gives, and Mosaic's defined
// results where SPIR-V leaves them open (saturating conversions, frexp of
// inf/NaN gives exponent 0, every NaN result the canonical quiet NaN
// 0x7ff8000000000000 except for sign-bit ops, which keep the payload).
// Inputs: zeros of both signs, denormals, infinities, a NaN with a payload,
// values that need all 53 bits, pairs that differ only in the low word.
#include <cmath>
#include <limits>
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class Float64 : public testing::TestWithParam<Config> {};

struct In {
  double a, b, c;
  float f;
  int32_t i;
  uint32_t u;
  uint32_t pad;
  int64_t l;
};
static_assert(sizeof(In) == 48);

constexpr uint32_t kResults = 64;
constexpr double kPush = -0.3;
constexpr double kSpecValue = 0.1;  // replaces the shader's 0.5
constexpr uint64_t kCanonicalNan = 0x7ff8000000000000ull;

uint64_t dbits(double d) { uint64_t u; std::memcpy(&u, &d, 8); return u; }
double from_bits(uint64_t u) { double d; std::memcpy(&d, &u, 8); return d; }
// An arithmetic result: NaN is canonical.
uint64_t arith(double d) { return std::isnan(d) ? kCanonicalNan : dbits(d); }
uint64_t word(uint32_t v) { return v; }

double dmin(double x, double y) { return y < x ? y : x; }  // GLSL min: y < x ? y : x
double dmax(double x, double y) { return x < y ? y : x; }

// Column-major dmat3 of the memory buffer: m[c][r] = 10c + r + 0.25; the
// row-major one rm[c][r] = 100 + 10c + r; v3 = (1000, 1001, 1002).
double mem_m(int c, int r) { return 10.0 * c + r + 0.25; }
double mem_rm(int c, int r) { return 100.0 + 10.0 * c + r; }
double mem_v3(int k) { return 1000.0 + k; }
constexpr double kMemS = 0.125, kMemV2[2] = {7.0, 8.0};
constexpr double kUbD[2] = {1.5, -2.75}, kUbU3[3] = {3.0, 4.0, 5.5};

std::vector<uint64_t> reference(const In& x) {
  const double a = x.a, b = x.b, c = x.c;
  std::vector<uint64_t> r(kResults);
  r[0] = arith(a + b);
  r[1] = arith(a - b);
  r[2] = arith(a * b);
  r[3] = arith(a / b);
  {
    double m = std::fmod(a, b);  // exact; GLSL mod has the sign of b
    if (m != 0.0 && std::signbit(m) != std::signbit(b)) m += b;
    r[4] = arith(m);
  }
  r[5] = dbits(a) ^ (1ull << 63);
  r[6] = dbits(a) & ~(1ull << 63);
  r[7] = arith(a > 0 ? 1.0 : a < 0 ? -1.0 : a);
  r[8] = arith(std::floor(a));
  r[9] = arith(std::ceil(a));
  r[10] = arith(std::trunc(a));
  r[11] = arith(std::round(a));
  r[12] = arith(std::nearbyint(a));
  r[13] = arith(a - std::floor(a));
  r[14] = arith(std::sqrt(a));
  r[15] = arith(1.0 / std::sqrt(a));
  r[16] = arith(dmin(a, b));
  r[17] = arith(dmax(a, b));
  r[18] = arith(dmin(dmax(a, b), c));
  r[19] = arith(a * (1.0 - c) + b * c);
  r[20] = arith(a < b ? 0.0 : 1.0);
  {
    double t = dmin(dmax((a - b) / (c - b), 0.0), 1.0);
    r[21] = arith(t * t * (3.0 - 2.0 * t));
  }
  {
    double p = a * b;  // the spec's fma precision: OpFMul then OpFAdd
    r[22] = arith(p + c);
  }
  r[23] = arith(std::ldexp(a, ((x.i % 64) + 64) % 64));  // GLSL % on int: OpSMod
  {
    int e = 0;
    double m = std::isfinite(a) ? std::frexp(a, &e) : a;
    r[24] = arith(m);
    r[25] = word(uint32_t(e));
  }
  r[26] = arith(a - std::trunc(a));
  r[27] = arith(std::trunc(a));
  r[28] = arith(double(x.f));
  {
    float f = float(a);
    uint32_t fb;
    std::memcpy(&fb, &f, 4);
    r[29] = word(std::isnan(f) ? 0x7fc00000u : fb);
  }
  r[30] = word(std::isnan(a) ? 0u : a >= 2147483647.0 ? 0x7fffffffu : a <= -2147483648.0 ? 0x80000000u : uint32_t(int32_t(a)));
  r[31] = word(!(a > 0.0) ? 0u : a >= 4294967295.0 ? 0xffffffffu : uint32_t(a));
  r[32] = arith(double(x.i));
  r[33] = arith(double(x.u));
  r[34] = arith(double(x.l));  // rounds to nearest even beyond 2^53
  r[35] = arith(double(uint64_t(x.l)));
  r[36] = std::isnan(a) ? 0 : a >= 9223372036854775808.0 ? 0x7fffffffffffffffull
        : a <= -9223372036854775808.0 ? 0x8000000000000000ull : uint64_t(int64_t(a));
  r[37] = !(a > 0.0) ? 0 : a >= 18446744073709551616.0 ? ~0ull : uint64_t(a);
  r[38] = word((a < b ? 1u : 0u) | (a <= b ? 2u : 0u) | (a > b ? 4u : 0u) | (a >= b ? 8u : 0u) | (a == b ? 16u : 0u) |
               (a != b ? 32u : 0u) | (std::isnan(a) ? 64u : 0u) | (std::isinf(a) ? 128u : 0u) |
               (!(a >= b) ? 256u : 0u) | (b < a ? 512u : 0u) | (std::isnan(b) || std::isnan(c) ? 1024u : 0u));
  const bool pick = a < b;  // OpSelect keeps the bits (NaN payloads too)
  r[39] = dbits(pick ? a : b);
  r[40] = pick ? dbits(c) : arith(c * 2.0);
  // Vectors v = (a, b, c), w = (b, c, a), u = (c, a, b); dot products sum in order.
  const double v[3] = {a, b, c}, w[3] = {b, c, a}, u[3] = {c, a, b};
  auto dot = [](const double* p, const double* q) { return (p[0] * q[0] + p[1] * q[1]) + p[2] * q[2]; };
  r[41] = arith(std::sqrt(dot(v, v)));
  r[42] = arith(dot(v, w));
  r[43] = arith(v[1] * w[2] - w[1] * v[2]);
  r[44] = arith(v[0] * w[1] - w[0] * v[1]);
  r[45] = arith(v[1] * (1.0 / std::sqrt(dot(v, v))));
  {
    const double d[3] = {v[0] - w[0], v[1] - w[1], v[2] - w[2]};
    r[46] = arith(std::sqrt(dot(d, d)));
  }
  r[47] = arith(v[2] - (2.0 * dot(w, v)) * w[2]);
  {
    const double eta = 0.5, d = dot(w, v);
    const double k = 1.0 - (eta * eta) * (1.0 - d * d);
    r[48] = k < 0.0 ? dbits(0.0) : arith(eta * v[0] - (eta * d + std::sqrt(k)) * w[0]);
  }
  r[49] = dot(u, w) < 0.0 ? dbits(v[1]) : dbits(v[1]) ^ (1ull << 63);
  {
    // Laplace expansion along column 0 of the columns (v, w, u).
    const double* m[3] = {v, w, u};
    auto det2 = [](double m00, double m01, double m10, double m11) { return m00 * m11 - m10 * m01; };
    double t0 = m[0][0] * det2(m[1][1], m[1][2], m[2][1], m[2][2]);
    double t1 = m[0][1] * det2(m[1][0], m[1][2], m[2][0], m[2][2]);
    double t2 = m[0][2] * det2(m[1][0], m[1][1], m[2][0], m[2][1]);
    r[50] = arith((t0 - t1) + t2);
  }
  {
    const double inv_det = 1.0 / (a * 1.0 - c * b);  // dmat2 columns (a, b), (c, 1)
    r[51] = arith(1.0 * inv_det);
    r[52] = arith(-c * inv_det);
  }
  {
    const double row1[3] = {v[1], w[1], u[1]}, row2[3] = {v[2], w[2], u[2]};
    r[53] = arith(dot(row1, w));
    r[54] = arith(dot(w, u));
    r[55] = arith(dot(row1, row2));
  }
  r[56] = arith((v[2] * w[1]) * 3.0);
  {
    double arr[4] = {a, b, c, kPush};
    arr[x.u & 3] += 1.0;
    r[57] = arith(arr[(x.u + 1) & 3] - arr[x.u & 3]);
  }
  r[58] = arith(b - a * kSpecValue);
  const int ci = int(x.u % 3), ri = int((x.u / 3) % 3);
  r[59] = arith(mem_m(ci, ri) + mem_rm(ci, ri) * 1000.0);
  {
    double mv = (mem_m(0, 1) * mem_v3(0) + mem_m(1, 1) * mem_v3(1)) + mem_m(2, 1) * mem_v3(2);
    double rv = (mem_rm(0, 0) * mem_v3(0) + mem_rm(1, 0) * mem_v3(1)) + mem_rm(2, 0) * mem_v3(2);
    r[60] = arith(mv + rv);
  }
  r[61] = arith((mem_v3(ci) + kMemS) + kMemV2[1]);
  r[62] = arith(kUbD[x.u & 1] + kUbU3[2]);
  r[63] = (dbits(a) >> 32) | (dbits(a) << 32);
  return r;
}

std::vector<In> inputs() {
  const double edge[] = {0.0, -0.0, 1.0, std::nextafter(1.0, 2.0), -1.5, 0.5, 2.5, -2.5, 3.5,
                         1.0 / 3.0, 9007199254740991.0, 0.1, 1e300, -1e-300,
                         std::numeric_limits<double>::denorm_min(), from_bits(0x000fffffffffffffull),
                         std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                         from_bits(0xfff8000000000123ull), 3.0e9, -3.0e9, 1.0e19, -123456789.987654321, 0.75};
  const float floats[] = {0.0f, 1.5f, -0.0f, std::numeric_limits<float>::quiet_NaN(), INFINITY, 1e-40f, 3.4e38f, 0.1f};
  const int32_t ints[] = {0, 1, -1, INT32_MIN, INT32_MAX, 63, -64, 12345};
  const int64_t longs[] = {0, -1, (int64_t(1) << 53) + 1, INT64_MIN, INT64_MAX, 123456789012345678ll, -3, 1ll << 40};
  const size_t n = std::size(edge);
  std::vector<In> out;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      In x{};
      x.a = edge[i];
      x.b = edge[j];
      x.c = edge[(i * 7 + j * 3) % n];
      size_t k = out.size();
      x.f = floats[k % 8];
      x.i = ints[(k / 8) % 8];
      x.u = uint32_t(k * 2654435761u);
      x.l = longs[(k / 3) % 8];
      out.push_back(x);
    }
  std::mt19937_64 rng(64);
  while (out.size() < 1024) {  // random finite doubles of every magnitude
    In x{};
    auto any = [&] {
      double d = from_bits(rng());
      return std::isfinite(d) ? d : 1.25;
    };
    x.a = any();
    x.b = (rng() & 1) ? any() : x.a * 0.75;
    x.c = double(int64_t(rng())) / 1e10;
    x.f = float(x.c);
    x.i = int32_t(rng());
    x.u = uint32_t(rng());
    x.l = int64_t(rng()) >> (rng() & 63);
    out.push_back(x);
  }
  return out;
}

struct MemBuffer {  // std430 layout of binding 2 (offsets from glslang)
  double m[3][4];
  double rm[3][4];  // row-major: rm[row][col]
  double v3[3];
  double s;
  double v2[2];
  double pad[2];
  double wrm[3][4];
  double wm[3][4];
  double wv[2];
};
static_assert(offsetof(MemBuffer, rm) == 96 && offsetof(MemBuffer, v3) == 192 && offsetof(MemBuffer, s) == 216 &&
              offsetof(MemBuffer, v2) == 224 && offsetof(MemBuffer, wrm) == 256 && offsetof(MemBuffer, wm) == 352 &&
              offsetof(MemBuffer, wv) == 448);

TEST_P(Float64, ArithmeticConversionsFunctionsAndLayoutsAgainstCppDouble) {
  const std::vector<In> in = inputs();
  const uint32_t n = uint32_t(in.size());
  MemBuffer mem{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      mem.m[c][r] = mem_m(c, r);
      mem.rm[r][c] = mem_rm(c, r);
    }
  for (int k = 0; k < 3; ++k) mem.v3[k] = mem_v3(k);
  mem.s = kMemS;
  mem.v2[0] = kMemV2[0];
  mem.v2[1] = kMemV2[1];
  double ubo[8] = {kUbD[0], 0, kUbD[1], 0, kUbU3[0], kUbU3[1], kUbU3[2], 0};
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(size_t(n) * kResults * 8),
                              Buffer::of(std::vector<MemBuffer>{mem}), Buffer::of(std::vector<double>(ubo, ubo + 8))};
  RunSpec rs;
  rs.shader = "float64";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.push.resize(8);
  std::memcpy(rs.push.data(), &kPush, 8);
  const uint64_t spec = dbits(kSpecValue);
  rs.spec[0] = {uint32_t(spec), uint32_t(spec >> 32)};
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint64_t> o = bufs[1].as<uint64_t>();
  int failures = 0;
  for (uint32_t g = 0; g < n && failures < 40; ++g) {
    const std::vector<uint64_t> want = reference(in[g]);
    for (uint32_t k = 0; k < kResults; ++k) {
      const uint64_t got = o[size_t(g) * kResults + k];
      if (got == want[k]) continue;
      ++failures;
      ADD_FAILURE() << "invocation " << g << " result " << k << ": a=" << in[g].a << " b=" << in[g].b << " c=" << in[g].c
                    << std::hex << " (a=0x" << dbits(in[g].a) << ") got 0x" << got << " (" << from_bits(got)
                    << ") want 0x" << want[k] << " (" << from_bits(want[k]) << ")";
    }
  }
  const MemBuffer after = bufs[2].as<MemBuffer>()[0];
  EXPECT_EQ(after.wrm[0][2], 42.5);  // row-major [col 2][row 0]: row 0, 16 bytes in
  EXPECT_EQ(after.wm[1][2], -7.25);
  EXPECT_EQ(dbits(after.wv[0]), dbits(in[0].a));
  EXPECT_EQ(after.wv[1], kPush);
  EXPECT_EQ(after.m[1][2], mem.m[1][2]);  // nothing else written
  EXPECT_EQ(after.rm[0][2], mem.rm[0][2]);
}

// Every ordered and unordered compare (float64_compare.spvasm) on pairs of
// edge values: NaN, signed zeros, infinities, denormals, low-word-only differences.
TEST_P(Float64, EveryCompareOrderedAndUnordered) {
  std::vector<double> pairs;
  for (const In& x : inputs()) {
    pairs.push_back(x.a);
    pairs.push_back(x.b);
  }
  const uint32_t n = uint32_t(pairs.size() / 2);
  std::vector<Buffer> bufs = {Buffer::of(pairs), Buffer::zeros(size_t(n) * 4)};
  RunSpec rs;
  rs.shader = "float64_compare";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  int failures = 0;
  for (uint32_t g = 0; g < n && failures < 20; ++g) {
    const double a = pairs[2 * g], b = pairs[2 * g + 1];
    const bool u = std::isnan(a) || std::isnan(b);
    const uint32_t want = (a == b ? 1u : 0u) | (a != b ? 2u : 0u) | (a < b ? 4u : 0u) | (a <= b ? 8u : 0u) |
                          (a > b ? 16u : 0u) | (a >= b ? 32u : 0u) | (u || a == b ? 64u : 0u) |
                          (!u && a != b ? 128u : 0u) | (u || a < b ? 256u : 0u) | (u || a <= b ? 512u : 0u) |
                          (u || a > b ? 1024u : 0u) | (u || a >= b ? 2048u : 0u);
    if (o[g] == want) continue;
    ++failures;
    ADD_FAILURE() << "a=" << a << " b=" << b << std::hex << " got 0x" << o[g] << " want 0x" << want;
  }
}

INSTANTIATE_TEST_SUITE_P(All, Float64, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
