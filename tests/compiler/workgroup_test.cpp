// Workgroups larger than a SIMD group: shared memory, barrier(), atomics,
// specialization constants for the local size, built-in ids.
#include <numeric>

#include "harness.h"

namespace mosaic::test {
namespace {

class Workgroup : public testing::TestWithParam<Config> {};

TEST_P(Workgroup, ReductionWithBarriers) {
  for (uint32_t size : {16u, 64u, 256u, 1024u}) {
    const uint32_t groups = 2;
    std::vector<uint32_t> a(size * groups);
    for (uint32_t i = 0; i < a.size(); ++i) a[i] = i * 7u + 3u;
    std::vector<Buffer> bufs = {Buffer::of(a), Buffer::zeros(groups * 4), Buffer::zeros(size * groups * 4)};
    RunSpec rs;
    rs.shader = "reduce";
    rs.config = GetParam();
    rs.buffers = &bufs;
    rs.groups[0] = groups;
    rs.spec[0] = {size};
    rs.spec[1] = {3u};
    std::unique_ptr<Shader> sh;
    ASSERT_OK(run(rs, &sh));
    EXPECT_EQ(sh->reflection().local_size[0], size);
    EXPECT_EQ(sh->reflection().shared_memory_size, 4096u);
    EXPECT_TRUE(sh->reflection().uses_barrier);
    std::vector<uint32_t> sums = bufs[1].as<uint32_t>();
    std::vector<uint32_t> rev = bufs[2].as<uint32_t>();
    for (uint32_t g = 0; g < groups; ++g) {
      uint32_t s = 0;
      for (uint32_t k = 0; k < size; ++k) s += a[g * size + k] * 3u;
      EXPECT_EQ(sums[g], s) << "size " << size << " group " << g;
      for (uint32_t k = 0; k < size; ++k)
        ASSERT_EQ(rev[g * size + k], a[g * size + size - 1 - k] * 3u) << "size " << size << " lane " << k;
    }
  }
}

TEST_P(Workgroup, Atomics) {
  const uint32_t n = 128;  // two workgroups of 64
  std::vector<uint32_t> init(8 + n, 0);
  init[1] = 1000;       // smin
  init[2] = 0;          // smax
  init[5] = 0xffffffffu;  // bits_and
  init[7] = 0;          // cas starts at 0: lane 0 succeeds, then lane 1, ... in order
  std::vector<Buffer> bufs = {Buffer::of(init)};
  RunSpec rs;
  rs.shader = "atomics";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = 2;
  ASSERT_OK(run(rs));
  std::vector<uint32_t> o = bufs[0].as<uint32_t>();
  EXPECT_EQ(o[0], n * (n + 1) / 2);
  EXPECT_EQ(int32_t(o[1]), -40);
  EXPECT_EQ(int32_t(o[2]), int32_t(n - 1) * 3);
  uint32_t umax = 0;
  for (uint32_t i = 0; i < n; ++i) umax = std::max(umax, i ^ 0x55u);
  EXPECT_EQ(o[3], umax);
  EXPECT_EQ(o[4], 0xffffffffu);
  EXPECT_EQ(o[5], 0xffff0000u);
  EXPECT_LT(o[6], n);
  // Lanes run in invocation order inside the interpreter, so the CAS chain
  // advances once per invocation; any order would advance it at least once.
  EXPECT_GE(o[7], 1u);
  EXPECT_LE(o[7], n);
  uint32_t first = 0;
  for (uint32_t i = 0; i < n; ++i) {
    EXPECT_EQ(o[8 + i] & 1u, 1u) << i;  // every shared-counter ticket is below the final count
    if ((o[8 + i] & 2u) == 0) ++first;
  }
  EXPECT_EQ(first, 1u);  // exactly one invocation saw counter == 0
}

TEST_P(Workgroup, BuiltinIds) {
  std::vector<Buffer> bufs = {Buffer::zeros(4 * 4 * 3 * 2 * 2 * 8 * 4)};
  RunSpec rs;
  rs.shader = "builtins";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = 2; rs.groups[1] = 2; rs.groups[2] = 1;
  ASSERT_OK(run(rs));
  std::vector<uint32_t> o = bufs[0].as<uint32_t>();
  // local size 4x3x2 = 24; grid 2x2x1 -> 8x6x2 invocations
  for (uint32_t z = 0; z < 2; ++z)
    for (uint32_t y = 0; y < 6; ++y)
      for (uint32_t x = 0; x < 8; ++x) {
        uint32_t flat = (z * 6 + y) * 8 + x;
        const uint32_t* r = &o[flat * 8];
        uint32_t lx = x % 4, ly = y % 3, lz = z;
        EXPECT_EQ(r[0], x);
        EXPECT_EQ(r[1], y);
        EXPECT_EQ(r[2], z);
        EXPECT_EQ(r[3], lx + ly * 4 + lz * 12);
        EXPECT_EQ(r[4], (x / 4) + (y / 3) * 10);
        EXPECT_EQ(r[5], 2u * 100 + 2u * 10 + 1u);
        EXPECT_EQ(r[6], 4u * 100 + 3u * 10 + 2u);
        EXPECT_EQ(r[7], lx * 100 + ly * 10 + lz);
      }
}

INSTANTIATE_TEST_SUITE_P(All, Workgroup, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
