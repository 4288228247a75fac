// Vectors, matrices and explicit layouts (std140 column/row major, std430).
#include <cmath>

#include "harness.h"

namespace mosaic::test {
namespace {

class Vector : public testing::TestWithParam<Config> {};

struct Mat { float c[4][4]; };  // [column][row]

TEST_P(Vector, MatrixVectorAndLayouts) {
  // std140 UBO image: m (64 B) | r row-major mat3 (3 rows x 16 B) | v3[4] (64 B) | m2 (2 columns x 16 B)
  std::vector<float> ubo(16 + 12 + 16 + 8, 0.0f);
  float m[4][4], r[3][3], v3[4][3], m2[2][2];
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) m[c][rr] = float(c * 4 + rr) * 0.5f - 3.0f, ubo[c * 4 + rr] = m[c][rr];
  for (int row = 0; row < 3; ++row)
    for (int c = 0; c < 3; ++c) r[c][row] = float(row * 3 + c + 1) * (c == row ? 2.0f : 0.25f), ubo[16 + row * 4 + c] = r[c][row];
  for (int e = 0; e < 4; ++e)
    for (int c = 0; c < 3; ++c) v3[e][c] = float(e + 1) * (c + 1) - 2.0f, ubo[28 + e * 4 + c] = v3[e][c];
  m2[0][0] = 4; m2[0][1] = 2; m2[1][0] = 7; m2[1][1] = 6;
  ubo[44] = 4; ubo[45] = 2; ubo[48] = 7; ubo[49] = 6;
  const uint32_t n = 8;
  std::vector<Buffer> bufs = {Buffer::of(ubo), Buffer::zeros(n * 64 * 4)};
  RunSpec rs;
  rs.shader = "vector_matrix";
  rs.config = GetParam();
  rs.buffers = &bufs;
  ASSERT_OK(run(rs));
  std::vector<float> o = bufs[1].as<float>();
  for (uint32_t i = 0; i < n; ++i) {
    float v[4] = {float(i), 1.0f, -2.0f, 0.5f};
    std::vector<float> e;
    for (int row = 0; row < 4; ++row) {
      float s = m[0][row] * v[0];
      for (int c = 1; c < 4; ++c) s = s + m[c][row] * v[c];
      e.push_back(s);
    }
    for (int c = 0; c < 4; ++c) {
      float s = v[0] * m[c][0];
      for (int row = 1; row < 4; ++row) s = s + v[row] * m[c][row];
      e.push_back(s);
    }
    for (int row = 0; row < 3; ++row) {
      float s = r[0][row] * v[0];
      for (int c = 1; c < 3; ++c) s = s + r[c][row] * v[c];
      e.push_back(s);
    }
    auto mmt = [&](int c, int row) {  // (m * transpose(m))[c][row] = sum_k m[k][row] * m[k][c]
      float s = m[0][row] * m[0][c];
      for (int k = 1; k < 4; ++k) s = s + m[k][row] * m[k][c];
      return s;
    };
    e.push_back(mmt(1, 2));
    e.push_back(mmt(3, 0));
    const float* w = v3[i & 3];
    e.push_back(((v[0] * w[0] + v[1] * w[1]) + v[2] * w[2]) + v[3] * 1.0f);
    const float *a = v3[1], *b = v3[2];
    e.push_back(a[1] * b[2] - b[1] * a[2]);
    e.push_back(a[2] * b[0] - b[2] * a[0]);
    e.push_back(a[0] * b[1] - b[0] * a[1]);
    e.push_back(std::sqrt((v3[3][0] * v3[3][0] + v3[3][1] * v3[3][1]) + v3[3][2] * v3[3][2]));
    float nvin[3] = {v3[0][0] + 1, v3[0][1] + 1, v3[0][2] + 1};
    float inv_len = 1.0f / std::sqrt((nvin[0] * nvin[0] + nvin[1] * nvin[1]) + nvin[2] * nvin[2]);
    for (int c = 0; c < 3; ++c) e.push_back(nvin[c] * inv_len);
    float det2 = m2[0][0] * m2[1][1] - m2[1][0] * m2[0][1];
    e.push_back(det2);
    float inv = 1.0f / det2;  // the IR multiplies cofactors by 1/det
    e.push_back(m2[1][1] * inv);
    e.push_back(-m2[0][1] * inv);
    e.push_back(-m2[1][0] * inv);
    e.push_back(m2[0][0] * inv);
    // Laplace expansion along column 0, in the IR's order.
    float det3 = 0;
    for (int row = 0; row < 3; ++row) {
      int r1 = row == 0 ? 1 : 0, r2 = row == 2 ? 1 : 2;
      float minor = r[1][r1] * r[2][r2] - r[2][r1] * r[1][r2];
      float term = r[0][row] * minor;
      det3 = row == 0 ? term : (row & 1 ? det3 - term : det3 + term);
    }
    e.push_back(det3);
    e.push_back(a[1] * b[2]);
    e.push_back(v[i & 3]);
    e.push_back(m[i & 3][(i + 1) & 3]);
    for (int c = 0; c < 4; ++c) e.push_back(v[3 - c] * 2.0f);
    e.push_back(r[0][1] * 2.0f);
    e.push_back(float(e.size()));
    for (size_t k = 0; k < e.size(); ++k) {
      float got = o[i * 64 + k];
      // The IR's expansion order is fixed and the reference follows it: exact.
      EXPECT_EQ(bits(got), bits(e[k])) << "invocation " << i << " result " << k << ": " << got << " vs " << e[k];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, Vector, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
