// Image instructions through the interpreter with raster's real sampler:
// a compute shader reads a 4x4 RGBA32F texture with 3 mips.
#include <gtest/gtest.h>

#include "harness.h"
#include "raster/format_ids.h"
#include "raster/sampler.h"

namespace mosaic::test {
namespace {

class Texture : public testing::TestWithParam<Config> {};

TEST_P(Texture, FetchLodSizeLevels) {
  // Texel (x, y) of level l holds (x, y, l, 1) + 0.5 * l in x.
  const uint32_t sizes[3] = {4, 2, 1};
  std::vector<std::vector<float>> mem(3);
  raster::SampledImage img;
  img.format = raster::format_info(raster::fmt::R32G32B32A32_SFLOAT);
  img.view_type = raster::ViewType::k2D;
  img.levels = 3;
  for (uint32_t l = 0; l < 3; ++l) {
    const uint32_t n = sizes[l];
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x)
        for (float c : {float(x) + 0.5f * float(l), float(y), float(l), 1.0f}) mem[l].push_back(c);
    raster::Surface& s = img.level[l];
    s.base = reinterpret_cast<uint8_t*>(mem[l].data());
    s.format = raster::fmt::R32G32B32A32_SFLOAT;
    s.width = s.height = n;
    s.row_pitch = n * 16;
    s.slice_pitch = s.layer_pitch = n * n * 16;
  }
  raster::SamplerState smp;  // nearest, repeat
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("texture", GetParam(), sh));
  std::vector<float> out(112 * 4, -1.0f);
  abi::Descriptor d[4], arr[3];
  raster::SampledImage one_level = img;  // the middle array element: level 0 only
  one_level.levels = 1;
  arr[0].image = {&img, &smp};
  arr[1].image = {&one_level, &smp};
  arr[2].image = {&img, &smp};
  d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
  d[1].image = {&img, &smp};
  d[2].image = {&img, nullptr};
  d[3].image = {nullptr, &smp};
  abi::DescriptorBinding b[5] = {{&d[0], 1}, {&d[1], 1}, {&d[2], 1}, {&d[3], 1}, {arr, 3}};
  abi::DescriptorSet set{b, 5};
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.images = &raster::image_callbacks();
  const uint32_t groups[3] = {1, 1, 1};
  ASSERT_OK(dispatch(*sh, res, groups));
  auto v = [&](uint32_t i, uint32_t k) { return out[i * 4 + k]; };
  for (uint32_t i = 0; i < 16; ++i) {
    const float x = float(i % 4), y = float(i / 4);
    for (uint32_t k : {0u, 16u}) {  // fetch and textureLod at texel centres agree
      EXPECT_EQ(v(k + i, 0), x) << i;
      EXPECT_EQ(v(k + i, 1), y) << i;
      EXPECT_EQ(v(k + i, 2), 0.0f);
      EXPECT_EQ(v(k + i, 3), 1.0f);
    }
    EXPECT_EQ(v(32 + i, 0), 0.5f);  // level 1, texel (0, 1)
    EXPECT_EQ(v(32 + i, 1), 1.0f);
    EXPECT_EQ(v(32 + i, 2), 1.0f);
    EXPECT_EQ(v(48 + i, 0), 4.0f);
    EXPECT_EQ(v(48 + i, 1), 4.0f);
    EXPECT_EQ(v(48 + i, 2), 2.0f);
    EXPECT_EQ(v(48 + i, 3), 2.0f);
    EXPECT_EQ(v(64 + i, 0), 3.0f);
    EXPECT_EQ(v(80 + i, 0), 1.0f);  // texel (0, 0) + offset (1, 2)
    EXPECT_EQ(v(80 + i, 1), 2.0f);
    // The level the lane's LOD picked in the lane's own descriptor.
    EXPECT_EQ(v(96 + i, 2), i % 3 == 2 ? 2.0f : 0.0f) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(All, Texture, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
