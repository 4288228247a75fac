// Divergent structured control flow, lanes taking different paths.
#include "harness.h"

namespace mosaic::test {
namespace {

class Control : public testing::TestWithParam<Config> {};

int collatz(int x) {
  int steps = 0;
  while (x != 1 && steps < 1000) {
    x = (x & 1) == 0 ? x / 2 : 3 * x + 1;
    ++steps;
  }
  return steps;
}

TEST_P(Control, Divergence) {
  const uint32_t n = 48;
  std::vector<int32_t> a(n);
  for (uint32_t i = 0; i < n; ++i) a[i] = static_cast<int32_t>((i * 37u) % 41u) - 12;
  std::vector<Buffer> bufs = {Buffer::of(a), Buffer::zeros(n * 6 * 4)};
  RunSpec rs;
  rs.shader = "control";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 16;
  ASSERT_OK(run(rs));
  std::vector<int32_t> o = bufs[1].as<int32_t>();
  for (uint32_t i = 0; i < n; ++i) {
    int x = a[i];
    int r = x < 0 ? -1 : x == 0 ? 0 : x < 10 ? 1 : 2;
    int acc = 0;
    for (int k = 0; k < 64; ++k) {
      if (k % 3 == 0) continue;
      if (k > std::abs(x)) break;
      acc += k;
    }
    int s = 0;
    switch (x & 7) {
      case 0: s += 1; [[fallthrough]];
      case 1: s += 10; break;
      case 2:
      case 3: s += 100; [[fallthrough]];
      case 4: s += 1000; break;
      default: s = -5;
    }
    int nn = 0;
    for (int p = 0; p < 8; ++p)
      for (int q = 0; q < 8; ++q) {
        if (q > p + (x & 3)) break;
        nn += p * q;
      }
    EXPECT_EQ(o[i * 6 + 0], r) << i;
    EXPECT_EQ(o[i * 6 + 1], acc) << i;
    EXPECT_EQ(o[i * 6 + 2], s) << i << " x=" << x;
    EXPECT_EQ(o[i * 6 + 3], collatz(std::abs(x) + 1)) << i;
    EXPECT_EQ(o[i * 6 + 4], nn) << i;
    EXPECT_EQ(o[i * 6 + 5], (x & 1) == 1 ? 7 : 8) << i;
  }
}

TEST_P(Control, EndlessLoopHitsTheBudget) {
  std::vector<Buffer> bufs = {Buffer::zeros(64)};
  RunSpec rs;
  rs.shader = "endless";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.max_steps = 100000;
  Status st = run(rs);
  EXPECT_EQ(st.code, StatusCode::kRuntimeLimit) << st.message;
}

INSTANTIATE_TEST_SUITE_P(All, Control, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
