// Storage images and texel buffers through the interpreter and raster's
// storage callbacks: values are computed here from the inputs, atomics are
// checked for every serialisation the spec allows, not for one lane order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "compiler/interp.h"
#include "harness.h"
#include "raster/format_ids.h"
#include "raster/sampler.h"

namespace mosaic::test {
namespace {

class Storage : public testing::TestWithParam<Config> {};

// A one-level view over `mem` (tightly packed).
raster::SampledImage view_of(void* mem, raster::FormatId f, raster::ViewType vt, uint32_t w, uint32_t h, uint32_t d,
                             uint32_t layers) {
  raster::SampledImage img;
  img.format = raster::format_info(f);
  img.view_type = vt;
  img.layers = layers;
  raster::Surface& s = img.level[0];
  const uint32_t bb = img.format->block_bytes;
  s.base = static_cast<uint8_t*>(mem);
  s.format = f;
  s.width = w;
  s.height = h;
  s.depth = d;
  s.layers = layers;
  s.row_pitch = uint64_t(w) * bb;
  s.slice_pitch = s.row_pitch * h;
  s.layer_pitch = s.slice_pitch * d;
  return img;
}

// Exact half bits of a small positive float that half represents exactly.
uint16_t half_of(float f) {
  int e;
  float m = std::frexp(f, &e);  // f = m * 2^e, m in [0.5, 1)
  return uint16_t(((e - 1 + 15) << 10) | uint32_t((m * 2.0f - 1.0f) * 1024.0f));
}

TEST_P(Storage, LoadStoreAtomicsTexelBuffersSizes) {
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("storage", GetParam(), sh));
  EXPECT_TRUE(sh->reflection().has_side_effects);
  // img: 4x4 RGBA32F plus a sentinel row that the out-of-range store must not touch.
  std::vector<float> img_mem(5 * 4 * 4, -7.0f);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) {
      float* t = &img_mem[(y * 4 + x) * 4];
      t[0] = float(x), t[1] = float(y), t[2] = float(x * y), t[3] = 0.25f;
    }
  const std::vector<float> img_in = img_mem;
  std::vector<uint32_t> counters = {5, 100, 0, 0xffffffffu, 0x0fu, 0x12345678u, 7, 42, 0xabcu};  // [8]: outside
  std::vector<uint8_t> nofmt(4 * 4 * 2 * 4, 0xee);
  std::vector<uint8_t> tb(10 * 4);
  for (uint32_t k = 0; k < tb.size(); ++k) tb[k] = uint8_t(k * 7 + 3);
  std::vector<int32_t> sb(16);
  for (uint32_t e = 0; e < 16; ++e) sb[e] = int32_t(e * 1000);
  std::vector<uint16_t> vol(8);
  for (uint32_t k = 0; k < 8; ++k) vol[k] = half_of(float(k) + 0.5f);

  using raster::ViewType;
  namespace fmt = raster::fmt;
  raster::SampledImage v_img = view_of(img_mem.data(), fmt::R32G32B32A32_SFLOAT, ViewType::k2D, 4, 4, 1, 1);
  raster::SampledImage v_cnt = view_of(counters.data(), fmt::R32_UINT, ViewType::k2D, 8, 1, 1, 1);
  raster::SampledImage v_nofmt = view_of(nofmt.data(), fmt::R8G8B8A8_UNORM, ViewType::k2DArray, 4, 4, 1, 2);
  raster::SampledImage v_tb = view_of(tb.data(), fmt::R8G8B8A8_UNORM, ViewType::k1D, 10, 1, 1, 1);
  raster::SampledImage v_sb = view_of(sb.data(), fmt::R32_SINT, ViewType::k1D, 12, 1, 1, 1);  // 4 spare elements
  raster::SampledImage v_vol = view_of(vol.data(), fmt::R16_SFLOAT, ViewType::k3D, 2, 2, 2, 1);
  std::vector<uint32_t> out(272, 0xdeadbeefu);
  abi::Descriptor d[7];
  d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
  const raster::SampledImage* views[6] = {&v_img, &v_cnt, &v_nofmt, &v_tb, &v_sb, &v_vol};
  for (int k = 0; k < 6; ++k) d[k + 1].image = {views[k], nullptr};
  abi::DescriptorBinding b[7];
  for (int k = 0; k < 7; ++k) b[k] = {&d[k], 1};
  abi::DescriptorSet set{b, 7};
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.images = &raster::image_callbacks();
  const uint32_t groups[3] = {1, 1, 1};
  ASSERT_OK(dispatch(*sh, res, groups));

  for (uint32_t i = 0; i < 16; ++i) {
    for (uint32_t k = 0; k < 4; ++k) {
      const float in = img_in[i * 4 + k];
      EXPECT_EQ(f32(out[i * 4 + k]), in) << i;
      EXPECT_EQ(img_mem[i * 4 + k], in * 2.0f + float(i)) << i;
    }
  }
  for (uint32_t k = 64; k < 80; ++k) EXPECT_EQ(img_mem[k], -7.0f) << "row outside the image written";
  // Add: the olds, ordered, must chain from 5 to the final sum.
  {
    std::vector<std::pair<uint32_t, uint32_t>> chain;
    for (uint32_t i = 0; i < 16; ++i) chain.push_back({out[64 + i], i + 1});
    std::sort(chain.begin(), chain.end());
    uint32_t at = 5;
    for (auto [old, add] : chain) {
      EXPECT_EQ(old, at);
      at += add;
    }
    EXPECT_EQ(counters[0], 141u);
  }
  uint32_t mn = 100, mx = 0, x = 0x12345678u;
  for (uint32_t i = 0; i < 16; ++i) {
    mn = std::min(mn, (i * 7) % 16 + 3);
    mx = std::max(mx, (i * 5) % 16);
    x ^= i * 0x01010101u;
  }
  EXPECT_EQ(counters[1], mn);
  EXPECT_EQ(counters[2], mx);
  EXPECT_EQ(counters[3], 0xffff0000u);
  EXPECT_EQ(counters[4], 0x00ffff0fu);
  EXPECT_EQ(counters[5], x);
  std::vector<uint32_t> seen = {counters[6]}, expect = {7};
  uint32_t swapped = 0;
  for (uint32_t i = 0; i < 16; ++i) {
    const uint32_t v = (i * 7) % 16 + 3;
    EXPECT_GE(out[80 + i], mn);  // a min some serialisation gives: never below the final
    EXPECT_TRUE(out[80 + i] == 100 || (out[80 + i] != v && out[80 + i] <= 18)) << i;
    EXPECT_LE(out[96 + i], mx);
    EXPECT_TRUE(out[112 + i] & (1u << i)) << "and: lane " << i << " saw its own bit cleared";
    EXPECT_EQ(out[112 + i] & 0xffff0000u, 0xffff0000u);
    EXPECT_FALSE(out[128 + i] & (1u << (i + 8))) << "or: lane " << i << " saw its own bit set";
    EXPECT_EQ(out[128 + i] & 0xfu, 0xfu);
    seen.push_back(out[160 + i]);
    expect.push_back(i + 100);
    if (out[176 + i] == 42) {
      ++swapped;
      EXPECT_EQ(counters[7], i + 200);
    } else {
      EXPECT_EQ(out[176 + i], counters[7]);
    }
  }
  std::sort(seen.begin(), seen.end());
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(seen, expect) << "exchange: every value but the last must be seen once";
  EXPECT_EQ(swapped, 1u);
  EXPECT_EQ(counters[8], 0xabcu) << "atomic outside the image";
  EXPECT_EQ(out[264], 1u) << "atomic outside the image returns 0";
  // Without a format: the view's RGBA8 UNORM, layer 1 only.
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t px = 0; px < 4; ++px) {
      const uint8_t* t0 = &nofmt[(y * 4 + px) * 4];
      const uint8_t* t1 = t0 + 64;
      const long r = std::lround(double(float(px) / 3.0f) * 255.0), g = std::lround(double(float(y) / 3.0f) * 255.0);
      EXPECT_EQ(t1[0], r);
      EXPECT_EQ(t1[1], g);
      EXPECT_EQ(t1[2], 128);
      EXPECT_EQ(t1[3], 255);
      EXPECT_EQ(t0[0], 0xee) << "layer 0 written";
    }
  for (uint32_t i = 0; i < 16; ++i) {
    const int e = int(i) - 2;
    const float g = e >= 0 && e < 10 ? float(tb[uint32_t(e) * 4 + 1]) / 255.0f : 0.0f;
    EXPECT_FLOAT_EQ(f32(out[192 + i]), g) << i;
    EXPECT_EQ(out[224 + i], i + 4 < 12 ? (i + 4) * 1000 : 0u) << i;
    EXPECT_EQ(f32(out[240 + i]), i < 8 ? float(i) + 0.5f : 0.0f) << i;
  }
  for (uint32_t e = 0; e < 4; ++e) {
    std::vector<uint32_t> olds;
    for (uint32_t i = e; i < 16; i += 4) olds.push_back(out[208 + i]);
    std::sort(olds.begin(), olds.end());
    EXPECT_EQ(olds, (std::vector<uint32_t>{e * 1000, e * 1000 + 10, e * 1000 + 20, e * 1000 + 30}));
    EXPECT_EQ(sb[e], int32_t(e * 1000 + 40));
  }
  for (uint32_t e = 4; e < 16; ++e) EXPECT_EQ(sb[e], e < 12 ? -int32_t(e - 4) : int32_t(e * 1000)) << e;
  EXPECT_EQ(out[256], 4u);
  EXPECT_EQ(out[257], 4u);
  EXPECT_EQ(out[258], 4u);
  EXPECT_EQ(out[259], 4u);
  EXPECT_EQ(out[260], 2u);
  EXPECT_EQ(out[261], 10u);
  EXPECT_EQ(out[262], 12u);
  EXPECT_EQ(f32(out[263]), 0.0f);
}

TEST_P(Storage, UnboundDescriptorsReadZeroAndDropWrites) {
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("storage", GetParam(), sh));
  std::vector<uint32_t> out(272, 0xdeadbeefu);
  abi::Descriptor d[7];
  d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
  abi::DescriptorBinding b[7];
  for (int k = 0; k < 7; ++k) b[k] = {&d[k], 1};
  abi::DescriptorSet set{b, 7};
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.images = &raster::image_callbacks();
  const uint32_t groups[3] = {1, 1, 1};
  ASSERT_OK(dispatch(*sh, res, groups));
  for (uint32_t k = 0; k < 263; ++k) EXPECT_EQ(out[k], 0u) << k;
}

TEST_P(Storage, FragmentHelperLanesDoNotWrite) {
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(load_spv("storage_store_frag"), mod));
  CompileOptions opt;
  opt.stage = abi::Stage::kFragment;
  opt.optimize = GetParam().optimize;
  opt.simd_width = GetParam().width;
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile(*mod, opt, sh));
  EXPECT_TRUE(sh->reflection().has_side_effects);
  const uint32_t W = GetParam().width;
  std::vector<uint32_t> marks(16, 0), count(1, 0);
  raster::SampledImage v_marks = view_of(marks.data(), raster::fmt::R32_UINT, raster::ViewType::k2D, 16, 1, 1, 1);
  raster::SampledImage v_count = view_of(count.data(), raster::fmt::R32_UINT, raster::ViewType::k2D, 1, 1, 1, 1);
  abi::Descriptor d[2];
  d[0].image = {&v_marks, nullptr};
  d[1].image = {&v_count, nullptr};
  abi::DescriptorBinding b[2] = {{&d[0], 1}, {&d[1], 1}};
  abi::DescriptorSet set{b, 2};
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.images = &raster::image_callbacks();
  std::vector<float> fx(W), fy(W, 0.5f);
  for (uint32_t l = 0; l < W; ++l) fx[l] = float(l) + 0.5f;
  std::vector<uint32_t> slots(abi::kSlotCount * W, 0);
  std::vector<const uint32_t*> in(abi::kSlotCount);
  std::vector<uint32_t*> outs(abi::kSlotCount);
  for (uint32_t s = 0; s < abi::kSlotCount; ++s) in[s] = outs[s] = &slots[s * W];
  abi::SimdGroup g;
  g.lane_count = W;
  g.exec_mask = 0x1 | 0x20;  // lanes 0 and 5 covered
  g.helper_mask = 0xee;      // the rest of their quads are helpers
  g.frag_coord[0] = fx.data();
  g.frag_coord[1] = fy.data();
  g.inputs = in.data();
  g.outputs = outs.data();
  ASSERT_OK(interp::run_simd_group(sh->program(), res, g));
  for (uint32_t x = 0; x < 16; ++x) EXPECT_EQ(marks[x], x == 0 || x == 5 ? x + 1 : 0u) << x;
  EXPECT_EQ(count[0], 2u);
}

INSTANTIATE_TEST_SUITE_P(All, Storage, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
