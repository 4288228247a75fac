// Hand-written SPIR-V for what GLSL does not produce directly: OpPhi (with a
// swap on a back edge), merge-less branches to continue/merge, switch case
// fall-through into a phi, cases that jump straight to the merge, OpUnreachable.
#include "harness.h"

namespace mosaic::test {
namespace {

class Asm : public testing::TestWithParam<Config> {};

TEST_P(Asm, NestedLoopsWithPhis) {
  const uint32_t n = 16;
  std::vector<uint32_t> in(n);
  for (uint32_t i = 0; i < n; ++i) in[i] = (i * 5) % 13;
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(n * 4)};
  RunSpec rs;
  rs.shader = "phi_loops";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  for (uint32_t g = 0; g < n; ++g) {
    uint32_t acc = 0;
    for (uint32_t i = 0; i < in[g]; ++i)
      for (uint32_t j = 0; j <= i; ++j)
        if ((j & 1) == 0) acc += j;
    EXPECT_EQ(o[g], acc) << g;
  }
}

TEST_P(Asm, SwitchFallThroughPhisAndSwap) {
  const uint32_t n = 16;
  std::vector<uint32_t> in(n);
  for (uint32_t i = 0; i < n; ++i) in[i] = i * 3 + 1;
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(n * 4)};
  RunSpec rs;
  rs.shader = "switch_phi";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  for (uint32_t g = 0; g < n; ++g) {
    uint32_t x = in[g];
    uint32_t r = 0;
    switch (x & 3) {
      case 0: r = x + 1 + 10; break;
      case 1: r = 10; break;
      case 2: r = 100; break;
      default: r = 7; break;
    }
    EXPECT_EQ(o[g], r * 1000 + x) << g << " x=" << x;  // a and b swapped once
  }
}

INSTANTIATE_TEST_SUITE_P(All, Asm, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
