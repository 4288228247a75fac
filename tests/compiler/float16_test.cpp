// float16 arithmetic (shaderFloat16) against double arithmetic rounded once
// to the compiler's _Float16 here (libgcc's conversion: to nearest, ties to
// even): + - * / sqrt are exact in double, so the reference is the correctly
// rounded half; ties, overflow to infinity, denormal results and inputs,
// signed zeros, infinities and NaNs, conversions from float and integers,
// bitcasts through packFloat2x16 / unpackFloat2x16, packHalf2x16, vectors,
// dot, and built-ins (exp2 and sin within one half ulp: they are float32
// approximations rounded to half).
#include <cmath>
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class Float16 : public testing::TestWithParam<Config> {};

struct In {
  uint32_t a, b;
  float x;
  int32_t i;
};

constexpr uint32_t kResults = 24;

uint16_t h(double d) {
  _Float16 v = static_cast<_Float16>(d);
  uint16_t b;
  std::memcpy(&b, &v, 2);
  return b;
}
double val(uint16_t bits) {
  _Float16 v;
  std::memcpy(&v, &bits, 2);
  return static_cast<double>(v);
}
bool is_nan16(uint16_t v) { return (v & 0x7c00) == 0x7c00 && (v & 0x3ff); }

// What a result must be: for each 16-bit half (or the whole word), the
// expected half, with a tolerance in ulps; NaN matches any NaN.
struct Want {
  uint32_t bits = 0;
  enum Kind { kWord, kHalf, kTwoHalves, kAny } kind = kWord;
  int ulps = 0;
  uint32_t alt = ~0u;  // kHalf: another acceptable result
};

bool half_ok(uint16_t got, uint16_t want, int ulps) {
  if (is_nan16(want)) return is_nan16(got);
  if (got == want) return true;
  if (ulps == 0 || is_nan16(got)) return false;
  auto ordered = [](uint16_t v) { return (v & 0x8000) ? -int(v & 0x7fff) : int(v); };  // -0 and +0 are 0 apart
  return std::abs(ordered(got) - ordered(want)) <= ulps;
}
bool ok(uint32_t got, const Want& w) {
  switch (w.kind) {
    case Want::kWord: return got == w.bits;
    case Want::kHalf:
      return (got >> 16) == 0 && (half_ok(uint16_t(got), uint16_t(w.bits), w.ulps) ||
                                  (w.alt != ~0u && half_ok(uint16_t(got), uint16_t(w.alt), w.ulps)));
    case Want::kTwoHalves: return half_ok(uint16_t(got), uint16_t(w.bits), w.ulps) && half_ok(uint16_t(got >> 16), uint16_t(w.bits >> 16), w.ulps);
    default: return true;
  }
}

std::vector<Want> reference(const In& x) {
  const uint16_t ab = uint16_t(x.a), bb = uint16_t(x.b);
  const double A = val(ab), B = val(bb);
  const bool finite = std::isfinite(A);
  std::vector<Want> r(kResults);
  auto half = [](uint16_t v, int ulps = 0) { return Want{v, Want::kHalf, ulps}; };
  auto two = [](uint16_t lo, uint16_t hi, int ulps = 0) { return Want{uint32_t(lo) | (uint32_t(hi) << 16), Want::kTwoHalves, ulps}; };
  auto word = [](uint32_t v) { return Want{v, Want::kWord, 0}; };
  const Want any{0, Want::kAny, 0};
  r[0] = half(h(A + B));
  r[1] = half(h(A - B));
  r[2] = half(h(A * B));
  r[3] = half(h(A / B));
  r[4] = half(h(std::sqrt(A)));
  r[5] = half(h(double(x.x)));
  const uint16_t prod = h(A * B);
  r[6] = is_nan16(prod) ? any : word(bits(float(val(prod))));
  r[7] = half(h(val(prod) + B));
  r[7].alt = h(A * B + B);  // spirv-opt may contract a * b + b to an fma (SPIR-V allows it): exact in double, one rounding
  r[8] = two(uint16_t(ab & 0x7fff), uint16_t(ab ^ 0x8000));
  r[9] = word((A < B ? 1u : 0u) | (A == B ? 2u : 0u) | (std::isnan(A) ? 4u : 0u) | (std::isinf(A) ? 8u : 0u) | (A >= B ? 16u : 0u));
  r[10] = two(h(B < A ? B : A), h(A < B ? B : A));  // GLSL: min is y < x ? y : x, max x < y ? y : x
  r[11] = std::isnan(A) ? any : half(h(std::min(std::max(A, -1.0), 1.0)));
  r[12] = finite ? word(uint32_t(int32_t(A))) : any;
  r[13] = half(h(double(x.i)));
  r[14] = half(h(double(uint16_t(x.i))));
  r[15] = two(h(double(x.x)), h(-double(x.x)));
  r[16] = two(ab, bb);
  r[17] = half(h(A + B));
  r[18] = half(h(std::exp2(A)), 1);
  r[19] = finite && std::fabs(A) <= 3.14159 ? half(h(std::sin(A)), 1) : any;
  r[20] = half(h(A * 0.00146484375));  // 1.5 * 2^-10, exact in half: the product needs rounding
  r[21] = half(h(A * B + B * A + 0.5), 1);  // float32 sums, then rounded: within one ulp
  r[22] = two(h(A * B), h(B * B));
  r[23] = two(h(std::floor(A)), h(A * 3.0));
  return r;
}

std::vector<In> inputs() {
  const uint16_t edge[] = {0x0000, 0x8000, 0x3c00, 0xbc00, 0x3c01, 0x7bff, 0xfbff, 0x0001, 0x03ff, 0x0400,
                           0x7c00, 0xfc00, 0x7e00, 0x3555, 0x4248, 0x5bff, 0x1000, 0x8001};
  const float floats[] = {65504.0f, 65519.99f, 65520.0f, 65536.0f, 1.0f + 0x1p-11f, 1.0f + 3 * 0x1p-11f, 0x1p-25f,
                          3 * 0x1p-25f, 0x1p-24f, 1e-8f, -5.5f, 0.1f, -INFINITY, 0x1.ffep-15f, 6.1e-5f, -0.0f};
  const int32_t ints[] = {65504, 65519, 65520, 2049, 2051, -4097, 0, -1, 0x7fffffff, int32_t(0x80000000), 65535, 12345};
  std::mt19937 rng(1616);
  std::vector<In> v;
  for (uint16_t a : edge)
    for (uint16_t b : edge) {
      size_t k = v.size();
      v.push_back({a, b, floats[k % 16], ints[k % 12]});
    }
  while (v.size() < 512) {
    uint32_t r = rng();
    float f = std::ldexp(float(rng() % 4096) + 0.5f * float(r & 1), int(rng() % 40) - 36) * ((r & 2) ? -1.0f : 1.0f);
    v.push_back({uint32_t(rng() & 0xffff), uint32_t(rng() & 0xffff), f, int32_t(rng()) >> (rng() % 24)});
  }
  return v;
}

TEST_P(Float16, ArithmeticConversionsAndBuiltinsRoundedOnce) {
  const std::vector<In> in = inputs();
  const uint32_t n = uint32_t(in.size());
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(size_t(n) * kResults * 4)};
  RunSpec rs;
  rs.shader = "float16";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  int failures = 0;
  for (uint32_t g = 0; g < n && failures < 40; ++g) {
    const std::vector<Want> want = reference(in[g]);
    for (uint32_t k = 0; k < kResults; ++k) {
      if (ok(o[g * kResults + k], want[k])) continue;
      ++failures;
      ADD_FAILURE() << "invocation " << g << " result " << k << std::hex << ": a=0x" << in[g].a << " b=0x" << in[g].b
                    << " x=" << std::hexfloat << in[g].x << std::dec << " i=" << in[g].i << std::hex << " got 0x"
                    << o[g * kResults + k] << " want 0x" << want[k].bits;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, Float16, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
