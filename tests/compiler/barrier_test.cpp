// Workgroup barriers on the JIT (a coroutine per SIMD group,
// compiler/jit/jit_codegen_coro.cpp) and the interpreter: results against
// values computed here, for workgroup sizes that are not multiples of the SIMD
// width, barriers in loops and in a uniform if, and a tiled matmul. With the
// JIT as the backend, the shader must have JIT code (it used to run on the
// interpreter).
#include "compiler/jit/jit.h"
#include "harness.h"

namespace mosaic::test {
namespace {

class Barrier : public testing::TestWithParam<Config> {
 protected:
  // The dispatch ran on the JIT whenever it is the backend.
  void expect_backend(const Shader& sh) {
    if (jit::enabled()) EXPECT_NE(sh.jit_code(), nullptr) << "a barrier program runs on the interpreter";
    else EXPECT_EQ(sh.jit_code(), nullptr);
  }
};

std::vector<uint8_t> push_word(uint32_t v) {
  std::vector<uint8_t> b(4);
  std::memcpy(b.data(), &v, 4);
  return b;
}

TEST_P(Barrier, TreeSumAndUniformIf) {
  for (uint32_t size : {1u, 7u, 100u, 257u, 1024u}) {
    for (uint32_t reverse : {0u, 1u}) {
      const uint32_t groups = 3;
      std::vector<uint32_t> a(size * groups);
      for (uint32_t i = 0; i < a.size(); ++i) a[i] = i * 2654435761u + 12345u;
      std::vector<Buffer> bufs = {Buffer::of(a), Buffer::zeros(groups * 4), Buffer::zeros(size * groups * 4)};
      RunSpec rs;
      rs.shader = "barrier_tree";
      rs.config = GetParam();
      rs.buffers = &bufs;
      rs.groups[0] = groups;
      rs.spec[0] = {size};
      rs.push = push_word(reverse);
      std::unique_ptr<Shader> sh;
      ASSERT_OK(run(rs, &sh));
      expect_backend(*sh);
      const std::vector<uint32_t> sums = bufs[1].as<uint32_t>(), out = bufs[2].as<uint32_t>();
      for (uint32_t g = 0; g < groups; ++g) {
        uint32_t s = 0;  // wrapping uint sums: any order gives the same value
        for (uint32_t k = 0; k < size; ++k) s += a[g * size + k];
        EXPECT_EQ(sums[g], s) << "size " << size << " group " << g;
        for (uint32_t k = 0; k < size; ++k) {
          const uint32_t want = reverse ? a[g * size + size - 1 - k] * 3u + 1u : a[g * size + k];
          ASSERT_EQ(out[g * size + k], want) << "size " << size << " reverse " << reverse << " invocation " << k;
        }
      }
    }
  }
}

TEST_P(Barrier, TiledMatmul) {
  const uint32_t n = 48;  // 3 x 3 workgroups of 16 x 16, 3 tiles each
  std::vector<float> a(n * n), b(n * n);
  for (uint32_t i = 0; i < n * n; ++i) {
    a[i] = float(int(i * 7 % 13) - 6);
    b[i] = float(int(i * 5 % 11) - 5) * 0.5f;
  }
  std::vector<Buffer> bufs = {Buffer::of(a), Buffer::of(b), Buffer::zeros(n * n * 4)};
  RunSpec rs;
  rs.shader = "barrier_matmul";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 16;
  rs.groups[1] = n / 16;
  rs.push = push_word(n);
  std::unique_ptr<Shader> sh;
  ASSERT_OK(run(rs, &sh));
  expect_backend(*sh);
  const std::vector<float> c = bufs[2].as<float>();
  for (uint32_t r = 0; r < n; ++r)
    for (uint32_t col = 0; col < n; ++col) {
      double want = 0;  // small integers and halves: every partial sum is exact in float
      for (uint32_t k = 0; k < n; ++k) want += double(a[r * n + k]) * double(b[k * n + col]);
      ASSERT_EQ(c[r * n + col], float(want)) << "row " << r << " column " << col;
    }
}

TEST_P(Barrier, NonUniformBarrierFinishes) {
  std::vector<Buffer> bufs = {Buffer::zeros(41 * 4)};
  RunSpec rs;
  rs.shader = "barrier_misuse";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.push = push_word(1);
  ASSERT_OK(run(rs));
  const std::vector<uint32_t> o = bufs[0].as<uint32_t>();
  for (uint32_t i = 0; i < 40; ++i) EXPECT_EQ(o[i], i + 1) << i;
}

TEST_P(Barrier, EndlessLoopAroundBarrierStops) {
  std::vector<Buffer> bufs = {Buffer::zeros(41 * 4)};
  RunSpec rs;
  rs.shader = "barrier_misuse";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.push = push_word(2);
  rs.max_steps = 1u << 16;
  Status st = run(rs);
  EXPECT_EQ(st.code, StatusCode::kRuntimeLimit) << st.message;
}

INSTANTIATE_TEST_SUITE_P(All, Barrier, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
