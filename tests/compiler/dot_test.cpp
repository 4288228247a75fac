// Integer dot products (shaderIntegerDotProduct) against a reference computed
// here with 128-bit integers: signed, unsigned and mixed, plain (wrapping to 32
// bits) and accumulate-saturate, on 32-bit vectors and 4x8-bit packed values.
// Inputs mix random words with the extremes that saturate.
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class Dot : public testing::TestWithParam<Config> {};

using i128 = __int128;

int64_t as_signed(uint32_t v) { return int32_t(v); }

// Component k of an operand: word k of a vector, or byte k of a packed word.
int64_t component(const uint32_t* v, bool packed, int k, bool is_signed) {
  if (!packed) return is_signed ? as_signed(v[k]) : int64_t(v[k]);
  uint32_t byte = (v[0] >> (8 * k)) & 0xff;
  return is_signed ? int64_t(int8_t(byte)) : int64_t(byte);
}

uint32_t reference(int which, const uint32_t* w) {
  const bool acc = (which % 6) >= 3, packed = which >= 6;
  const int kind = which % 3;  // 0 signed, 1 unsigned, 2 signed x unsigned
  const bool a_signed = kind != 1, b_signed = kind == 0;
  const uint32_t* a = packed ? &w[9] : &w[0];
  const uint32_t* b = packed ? &w[10] : &w[4];
  i128 sum = 0;
  for (int k = 0; k < 4; ++k)
    sum += i128(component(a, packed, k, a_signed)) * i128(component(b, packed, k, b_signed));
  if (!acc) return uint32_t(uint64_t(sum));  // the low 32 bits
  if (a_signed) {
    sum += as_signed(w[8]);
    if (sum > INT32_MAX) sum = INT32_MAX;
    if (sum < INT32_MIN) sum = INT32_MIN;
    return uint32_t(int32_t(sum));
  }
  sum += w[8];
  return sum > UINT32_MAX ? UINT32_MAX : uint32_t(sum);
}

TEST_P(Dot, AllFormsAgainstWideReference) {
  const uint32_t n = 64;
  std::mt19937 rng(99);
  const uint32_t extremes[] = {0, 1, 0x7fffffffu, 0x80000000u, 0xffffffffu, 0x7f7f7f7fu, 0x80808080u, 0xff00ff00u};
  std::vector<uint32_t> in(n * 11);
  for (uint32_t g = 0; g < n; ++g)
    for (uint32_t k = 0; k < 11; ++k) {
      // The first invocations take extremes only (every vector form saturates
      // somewhere), the rest random words or small values.
      uint32_t r = rng();
      in[g * 11 + k] = g < 16 ? extremes[(g * 7 + k * 3) % 8] : (r & 1) ? r : (r >> 20) - 2048;
    }
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(n * 12 * 4)};
  RunSpec rs;
  rs.shader = "dot";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  for (uint32_t g = 0; g < n; ++g)
    for (int r = 0; r < 12; ++r)
      EXPECT_EQ(o[g * 12 + r], reference(r, &in[g * 11])) << "invocation " << g << " result " << r;
}

INSTANTIATE_TEST_SUITE_P(All, Dot, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
