// BC1-BC7 textures on Mosaic and on lavapipe (an independent decoder): a
// 16x16 texture of random blocks (BC6H and BC7: every mode in turn) drawn with
// nearest filtering over a 64x64 quad, 4x4 pixels per texel. UNORM formats
// render as they decode; SNORM and BC6H through textured_mapped.frag, which
// keeps signs and HDR magnitudes apart in the 8-bit image. Every pixel must be
// within 2 codes: S3TC palettes may round differently by one code between
// decoders that follow the spec (Mosaic rounds the exact fraction, lavapipe
// interpolates bit-replicated endpoints); for the sRGB S3TC formats one sRGB
// code is up to 2.2 linear codes near white, so there 3.
#include <gtest/gtest.h>

#include <random>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;

namespace {

constexpr uint32_t kSize = 16, kBlocks = (kSize / 4) * (kSize / 4);

bool eight_byte(VkFormat f) {
  return f <= VK_FORMAT_BC1_RGBA_SRGB_BLOCK || f == VK_FORMAT_BC4_UNORM_BLOCK || f == VK_FORMAT_BC4_SNORM_BLOCK;
}

// Random blocks; block i of BC7 is in mode i % 8 and of BC6H in mode i % 14
// (its 2- or 5-bit mode values, none reserved).
std::vector<uint8_t> random_blocks(VkFormat f, uint32_t seed) {
  std::mt19937 rng(seed);
  const uint32_t bytes = eight_byte(f) ? 8 : 16;
  std::vector<uint8_t> data(kBlocks * bytes);
  for (uint8_t& b : data) b = uint8_t(rng());
  static const uint8_t kBc6Modes[14] = {0x00, 0x01, 0x02, 0x06, 0x0a, 0x0e, 0x12, 0x16, 0x1a, 0x1e, 0x03, 0x07, 0x0b, 0x0f};
  for (uint32_t i = 0; i < kBlocks; ++i) {
    uint8_t& first = data[i * bytes];
    if (f == VK_FORMAT_BC7_UNORM_BLOCK || f == VK_FORMAT_BC7_SRGB_BLOCK) {
      const uint32_t mode = i % 8;
      first = uint8_t((first & ~((2u << mode) - 1u)) | (1u << mode));
    } else if (f == VK_FORMAT_BC6H_UFLOAT_BLOCK || f == VK_FORMAT_BC6H_SFLOAT_BLOCK) {
      const uint8_t m = kBc6Modes[i % 14];
      first = m < 2 ? uint8_t((first & ~3u) | m) : uint8_t((first & ~31u) | m);
    }
  }
  return data;
}

Scene bc_scene(VkFormat f, uint32_t seed) {
  Scene s = color_scene({{{-1, -1, 0.5f, 1}, {0, 0, 0, 1}},
                         {{1, -1, 0.5f, 1}, {1, 0, 0, 1}},
                         {{-1, 1, 0.5f, 1}, {0, 1, 0, 1}},
                         {{1, -1, 0.5f, 1}, {1, 0, 0, 1}},
                         {{1, 1, 0.5f, 1}, {1, 1, 0, 1}},
                         {{-1, 1, 0.5f, 1}, {0, 1, 0, 1}}});
  const bool mapped = f == VK_FORMAT_BC4_SNORM_BLOCK || f == VK_FORMAT_BC5_SNORM_BLOCK ||
                      f == VK_FORMAT_BC6H_UFLOAT_BLOCK || f == VK_FORMAT_BC6H_SFLOAT_BLOCK;
  s.fragment_spirv = spirv(mapped ? "textured_mapped.frag" : "textured.frag");
  s.texture.width = s.texture.height = kSize;
  s.texture.format = f;
  s.texture.rgba = random_blocks(f, seed);
  return s;
}

}  // namespace

TEST_F(Render, BlockCompressedTextures) {
  const VkFormat formats[] = {
      VK_FORMAT_BC1_RGB_UNORM_BLOCK, VK_FORMAT_BC1_RGB_SRGB_BLOCK, VK_FORMAT_BC1_RGBA_UNORM_BLOCK,
      VK_FORMAT_BC1_RGBA_SRGB_BLOCK, VK_FORMAT_BC2_UNORM_BLOCK,     VK_FORMAT_BC2_SRGB_BLOCK,
      VK_FORMAT_BC3_UNORM_BLOCK,     VK_FORMAT_BC3_SRGB_BLOCK,      VK_FORMAT_BC4_UNORM_BLOCK,
      VK_FORMAT_BC4_SNORM_BLOCK,     VK_FORMAT_BC5_UNORM_BLOCK,     VK_FORMAT_BC5_SNORM_BLOCK,
      VK_FORMAT_BC6H_UFLOAT_BLOCK,   VK_FORMAT_BC6H_SFLOAT_BLOCK,   VK_FORMAT_BC7_UNORM_BLOCK,
      VK_FORMAT_BC7_SRGB_BLOCK};
  for (VkFormat f : formats) {
    SCOPED_TRACE(testing::Message() << "format " << f);
    for (uint32_t seed : {1u, 2u}) {
      const std::string name = "bc_format_" + std::to_string(f) + "_seed" + std::to_string(seed);
      const bool srgb_s3tc = f == VK_FORMAT_BC1_RGB_SRGB_BLOCK || f == VK_FORMAT_BC1_RGBA_SRGB_BLOCK ||
                             f == VK_FORMAT_BC2_SRGB_BLOCK || f == VK_FORMAT_BC3_SRGB_BLOCK;
      const int limit = srgb_s3tc ? 3 : 2;
      mosaic::imagediff::CompareResult r = compare(name.c_str(), bc_scene(f, seed), {std::nullopt, 0.0}, limit);
      for (int c = 0; c < 4; ++c) EXPECT_LE(r.max_abs_diff[c], limit) << name << " channel " << c;
    }
  }
}
