// Composite values: inverses, bvecs, ivec/uvec arithmetic, struct/array copies,
// dynamic inserts, 2D shared arrays, out-parameters.
#include <cmath>

#include "harness.h"

namespace mosaic::test {
namespace {

class Composite : public testing::TestWithParam<Config> {};

// Laplace expansion in double, m[col][row] flattened column-major.
double det(const std::vector<double>& m, int n) {
  if (n == 1) return m[0];
  double s = 0;
  for (int row = 0; row < n; ++row) {
    std::vector<double> minor;
    for (int c = 1; c < n; ++c)
      for (int r = 0; r < n; ++r)
        if (r != row) minor.push_back(m[size_t(c * n + r)]);
    s += (row & 1 ? -1 : 1) * m[size_t(row)] * det(minor, n - 1);
  }
  return s;
}

TEST_P(Composite, Values) {
  // std430: mat4 @0 (64 B), mat3 @64 (3 columns of 16 B), pairs @112: {ivec2 @0, float b[3] @8}, stride 24 -> align 8
  std::vector<uint8_t> in(112 + 4 * 24, 0);
  auto put = [&](size_t off, float v) { std::memcpy(&in[off], &v, 4); };
  const float m4[16] = {2, 1, 0, 0, 1, 3, 1, 0, 0, 1, 4, 1, 1, 0, 1, 5};
  const float m3[9] = {3, 1, 0, 1, 2, 1, 0, 1, 4};
  for (int k = 0; k < 16; ++k) put(size_t(k) * 4, m4[k]);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) put(64 + size_t(c) * 16 + size_t(r) * 4, m3[c * 3 + r]);
  for (int e = 0; e < 4; ++e) {
    int32_t a[2] = {e * 10, -e};
    std::memcpy(&in[112 + size_t(e) * 24], a, 8);
    for (int k = 0; k < 3; ++k) put(112 + size_t(e) * 24 + 8 + size_t(k) * 4, float(e) + float(k) * 0.25f);
  }
  const uint32_t n = 16;
  std::vector<Buffer> bufs = {Buffer{in}, Buffer::zeros(n * 48 * 4), Buffer::zeros(n * 16 * 4)};
  RunSpec rs;
  rs.shader = "composite";
  rs.config = GetParam();
  rs.buffers = &bufs;
  ASSERT_OK(run(rs));
  std::vector<float> f = bufs[1].as<float>();
  std::vector<int32_t> iv = bufs[2].as<int32_t>();
  for (uint32_t l = 0; l < n; ++l) {
    const float* r = &f[l * 48];
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(r[k], (k % 5 == 0) ? 1.0 : 0.0, 1e-5) << "m4*inv " << k;
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(r[16 + k], (k % 4 == 0) ? 1.0 : 0.0, 1e-5) << "inv*m3 " << k;
    EXPECT_NEAR(r[25], det(std::vector<double>(m4, m4 + 16), 4), 1e-4);
    uint32_t e = l & 3;
    float qb0[3], qb1[3];
    for (int k = 0; k < 3; ++k) { qb0[k] = float(e) + float(k) * 0.25f; qb1[k] = float(k) * 0.25f; }
    (l & 1 ? qb1 : qb0)[1] += 100.0f;
    EXPECT_EQ(r[26], qb0[1] + qb1[2]) << l;
    float v[4] = {1, 2, 3, 4};
    v[l & 3] = -1.0f;
    v[1] += 0.5f;
    EXPECT_EQ(r[27], v[0] + v[1] * 10.0f + v[2] * 100.0f + v[3] * 1000.0f) << l;
    bool gt[3] = {v[0] > 1.5f, v[1] > 1.5f, v[2] > 1.5f};
    EXPECT_EQ(r[28], (gt[0] ? 9.0f : 7.0f) + (gt[1] ? 9.0f : 7.0f) + (gt[2] ? 9.0f : 7.0f)) << l;
    EXPECT_EQ(r[29], (gt[0] || gt[1] || gt[2]) ? 1.0f : 0.0f);
    EXPECT_EQ(r[30], (gt[0] && gt[1] && gt[2]) ? 1.0f : 0.0f);
    float x = float(l) * 1.25f, w = std::floor(x);
    EXPECT_EQ(r[31], w + (x - w) * 10.0f);
    const int32_t* q = &iv[l * 16];
    int32_t pa[2] = {int32_t(e) * 10, -int32_t(e)};
    EXPECT_EQ(q[0], int32_t(l) * 3 + pa[0]);
    EXPECT_EQ(q[1], -2 * int32_t(l) + pa[1]);
    EXPECT_EQ(q[2], -5 + pa[0]);
    EXPECT_EQ(uint32_t(q[3]), l ^ (l << 1) ^ (l << 2) ^ (l << 31));
    uint32_t lx = l % 4, ly = l / 4;
    EXPECT_EQ(q[4], int32_t(((ly + 1) & 3) * 4 + ((lx + 2) & 3)) * 3) << l;
    EXPECT_EQ(q[5], int32_t(std::clamp(20u - l, 2u, 9u)));
  }
}

INSTANTIATE_TEST_SUITE_P(All, Composite, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
