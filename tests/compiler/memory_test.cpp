// Memory: explicit layouts, push constants, descriptor bounds, private and function storage.
#include "harness.h"

namespace mosaic::test {
namespace {

class Memory : public testing::TestWithParam<Config> {};

// Item in std430: pos @0, w @12, id @16, pad[3] @24 (stride 4), size 36 rounded up to 48.

TEST_P(Memory, LayoutsAndStorageClasses) {
  const uint32_t n = 32;
  // std430: struct alignment 16 (vec3) -> Item occupies 48 bytes; items[] starts at offset 16.
  std::vector<uint8_t> ssbo(16 + n * 48, 0);
  auto put_f = [&](size_t off, float v) { std::memcpy(&ssbo[off], &v, 4); };
  auto put_i = [&](size_t off, int32_t v) { std::memcpy(&ssbo[off], &v, 4); };
  put_i(0, 1234);
  for (uint32_t i = 0; i < n; ++i) {
    size_t o = 16 + i * 48;
    put_f(o + 0, float(i) * 0.5f); put_f(o + 4, 2.0f); put_f(o + 8, float(i) - 3.0f); put_f(o + 12, float(i) + 0.25f);
    put_i(o + 16, int32_t(i * 3)); put_i(o + 20, 7);
    put_f(o + 24, -1.0f); put_f(o + 28, -2.0f); put_f(o + 32, float(i) * 4.0f);
  }
  std::vector<float> ubo(16 + 4, 0.0f);  // scale[4] with stride 16, then ivec4
  for (int k = 0; k < 4; ++k) ubo[k * 4] = float(k + 1) * 1.5f;
  int32_t offs[4] = {10, -20, 30, -40};
  std::memcpy(&ubo[16], offs, 16);
  const uint32_t base = 8;
  std::vector<Buffer> bufs = {Buffer{ssbo}, Buffer::of(ubo), Buffer::zeros((base + n * 8) * 4)};
  RunSpec rs;
  rs.shader = "memory";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 16;
  float bias = 0.75f;
  rs.push.resize(8);
  std::memcpy(rs.push.data(), &base, 4);
  std::memcpy(rs.push.data() + 4, &bias, 4);
  ASSERT_OK(run(rs));
  std::vector<float> o = bufs[2].as<float>();
  for (uint32_t i = 0; i < n; ++i) {
    float local[5] = {1, 2, 3, 4, 5};
    local[i % 5] += 10.0f;
    const float* r = &o[base + i * 8];
    EXPECT_EQ(r[0], float(i) * 0.5f + 2.0f * (float(i) - 3.0f)) << i;
    EXPECT_EQ(r[1], (float(i) + 0.25f) * (float((i & 3) + 1) * 1.5f)) << i;
    EXPECT_EQ(r[2], float(int32_t(i * 3) - 7 + offs[i & 3])) << i;
    EXPECT_EQ(r[3], local[(i + 1) % 5] + local[i % 5]) << i;
    EXPECT_EQ(r[4], float((i & 7) * (i & 7)) + 0.75f) << i;
    EXPECT_EQ(r[5], float(n)) << i;
    EXPECT_EQ(r[6], float(i) * 4.0f) << i;
    EXPECT_EQ(r[7], 1234.0f) << i;
    float y;
    int32_t id[2];
    std::memcpy(&y, &bufs[0].bytes[16 + i * 48 + 4], 4);
    std::memcpy(id, &bufs[0].bytes[16 + i * 48 + 16], 8);
    EXPECT_EQ(y, float(i));
    EXPECT_EQ(id[0], int32_t(i));
    EXPECT_EQ(id[1], -int32_t(i));
  }
  EXPECT_EQ(o[0], 0.0f);  // below pc.base: untouched
}

TEST_P(Memory, OutOfBoundsAccessIsContained) {
  // Same shader with buffers too small for the dispatch: loads read 0, stores
  // are dropped, nothing outside the buffers is touched (ASan would see it).
  std::vector<Buffer> bufs = {Buffer::zeros(16 + 48 * 2), Buffer::zeros(80), Buffer::zeros(8 * 4)};
  RunSpec rs;
  rs.shader = "memory";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.push.assign(8, 0);
  ASSERT_OK(run(rs));
  std::vector<float> o = bufs[2].as<float>();
  EXPECT_EQ(o[5], 2.0f);  // items.length() from the bound size
}

INSTANTIATE_TEST_SUITE_P(All, Memory, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
