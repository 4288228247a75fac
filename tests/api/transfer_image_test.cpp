// Image clears, blits, resolves and barriers between transfer commands, checked
// against texels the test computes itself from the Vulkan spec's conversion and
// blit rules. Every image is filled with a pattern first, so texels that must
// not change are checked too.
#include <cmath>

#include "api/transfer_util.h"

using namespace transfer_test;
using mosaic_test::TestBuffer;

namespace {

std::vector<uint8_t> bytes_of(const void* p, size_t n) {
  const auto* b = static_cast<const uint8_t*>(p);
  return std::vector<uint8_t>(b, b + n);
}

// Every block of (mip level model, layer) set to `block`.
void set_layer(Level& l, uint32_t layer, const std::vector<uint8_t>& block) {
  for (uint32_t y = 0; y < l.h; ++y)
    for (uint32_t x = 0; x < l.w; ++x) std::memcpy(l.at(x, y, 0, layer), block.data(), l.b.bytes);
}

// sRGB encoding of a linear value (Vulkan spec, "sRGB transfer functions").
double srgb_encode(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }
uint8_t unorm8(double c) { return uint8_t(std::floor(std::clamp(c, 0.0, 1.0) * 255.0 + 0.5)); }

}  // namespace

class TransferClear : public TransferTest {
 protected:
  // An 8x8 image with 3 mip levels and 4 layers, filled with a pattern; clears
  // mip 1 layers 1-2 and mip 2 layers 3.. and checks that exactly those texels
  // hold `texel`.
  void check_clear(VkFormat f, VkClearColorValue v, const std::vector<uint8_t>& texel, bool sync2) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(optimal_features(f) & VK_FORMAT_FEATURE_TRANSFER_DST_BIT);
    Img img = image2d(f, 8, 8, 3, 4);
    auto m = fill(img, 200 + uint32_t(f));
    ASSERT_EQ(texel.size(), m[0][0].b.bytes);
    VkImageSubresourceRange ranges[2] = {
        {VK_IMAGE_ASPECT_COLOR_BIT, 1, 1, 1, 2},
        {VK_IMAGE_ASPECT_COLOR_BIT, 2, VK_REMAINING_MIP_LEVELS, 3, VK_REMAINING_ARRAY_LAYERS}};
    VkCommandBuffer cb = begin_commands();
    transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, sync2);
    vkCmdClearColorImage(cb, img.t.image, img.layout, &v, 2, ranges);
    submit_and_wait(cb);
    for (uint32_t layer : {1u, 2u}) set_layer(m[0][1], layer, texel);
    set_layer(m[0][2], 3, texel);
    for (uint32_t mip = 0; mip < 3; ++mip)
      EXPECT_TRUE(same_level(m[0][mip], read(img, VK_IMAGE_ASPECT_COLOR_BIT, mip, sync2))) << "mip " << mip;
  }
};

TEST_F(TransferClear, ColorUnorm8) {
  VkClearColorValue v{};
  v.float32[0] = 0.5f;   // 127.5 rounds to 128
  v.float32[1] = -1.0f;  // clamps to 0
  v.float32[2] = 2.0f;   // clamps to 255
  v.float32[3] = 0.25f;  // 63.75 -> 64
  check_clear(VK_FORMAT_R8G8B8A8_UNORM, v, {128, 0, 255, 64}, false);
}

TEST_F(TransferClear, ColorSrgb8) {
  VkClearColorValue v{};
  const float c[4] = {0.2f, 0.002f, 0.8f, 0.6f};
  std::memcpy(v.float32, c, sizeof c);
  // R, G, B are sRGB-encoded; alpha is stored linearly.
  std::vector<uint8_t> want = {unorm8(srgb_encode(c[0])), unorm8(srgb_encode(c[1])), unorm8(srgb_encode(c[2])),
                               unorm8(c[3])};
  EXPECT_EQ(want[0], 124);  // the formula as worked by hand
  check_clear(VK_FORMAT_R8G8B8A8_SRGB, v, want, true);
}

TEST_F(TransferClear, ColorHalfFloat) {
  VkClearColorValue v{};
  const float c[4] = {1.0f / 3.0f, -2.0f, 0.5f, 65504.0f};
  std::memcpy(v.float32, c, sizeof c);
  const uint16_t half[4] = {0x3555, 0xC000, 0x3800, 0x7BFF};
  check_clear(VK_FORMAT_R16G16B16A16_SFLOAT, v, bytes_of(half, 8), false);
}

TEST_F(TransferClear, ColorFloat32) {
  VkClearColorValue v{};
  const float c[4] = {1.5f, -0.25f, 3.0e38f, 0.0f};
  std::memcpy(v.float32, c, sizeof c);
  check_clear(VK_FORMAT_R32G32B32A32_SFLOAT, v, bytes_of(c, 16), true);
}

TEST_F(TransferClear, ColorIntegers) {
  VkClearColorValue v{};
  v.int32[0] = -1234;
  const int16_t s16 = -1234;
  check_clear(VK_FORMAT_R16_SINT, v, bytes_of(&s16, 2), false);
  VkClearColorValue u{};
  u.uint32[0] = 200;
  check_clear(VK_FORMAT_R8_UINT, u, {200}, true);
}

TEST_F(TransferClear, ColorA2B10G10R10) {
  VkClearColorValue v{};
  const float c[4] = {1.0f, 0.25f, 0.0f, 0.34f};  // 1023, 255.75 -> 256, 0, 1.02 -> 1
  std::memcpy(v.float32, c, sizeof c);
  const uint32_t word = (1u << 30) | (0u << 20) | (256u << 10) | 1023u;
  check_clear(VK_FORMAT_A2B10G10R10_UNORM_PACK32, v, bytes_of(&word, 4), false);
}

TEST_F(TransferClear, ColorBgra8ChannelOrder) {
  VkClearColorValue v{};
  const float c[4] = {1.0f, 0.0f, 0.2f, 0.6f};  // R, G, B, A
  std::memcpy(v.float32, c, sizeof c);
  check_clear(VK_FORMAT_B8G8R8A8_UNORM, v, {51, 0, 255, 153}, true);  // stored B, G, R, A
}

// Depth clears read back with copies: D16 and D24 are unorm, rounded to nearest
// (0.25 -> 16383.75 -> 16384, 4194303.75 -> 4194304), D32 keeps the float; the
// aspect mask of a range limits the clear to depth or stencil.
TEST_F(TransferClear, DepthStencil) {
  for (VkFormat f : {VK_FORMAT_D16_UNORM, VK_FORMAT_D32_SFLOAT, VK_FORMAT_D24_UNORM_S8_UINT}) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(optimal_features(f) & VK_FORMAT_FEATURE_TRANSFER_DST_BIT);
    Img img = image2d(f, 4, 4, 2, 3);
    auto m = fill(img, 300 + uint32_t(f));
    const bool has_stencil = f == VK_FORMAT_D24_UNORM_S8_UINT;
    auto depth_bytes = [&](float d) -> std::vector<uint8_t> {
      if (f == VK_FORMAT_D16_UNORM) {
        uint16_t u = uint16_t(std::floor(double(d) * 65535.0 + 0.5));
        return bytes_of(&u, 2);
      }
      if (f == VK_FORMAT_D32_SFLOAT) return bytes_of(&d, 4);
      uint32_t u = uint32_t(std::floor(double(d) * 16777215.0 + 0.5));
      return bytes_of(&u, 4);
    };
    struct Clear {
      VkImageAspectFlags aspects;
      uint32_t mip, layer, layers;
      VkClearDepthStencilValue v;
    };
    std::vector<Clear> clears = {{VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 1, {0.25f, 0x77}},
                                 {VK_IMAGE_ASPECT_DEPTH_BIT, 1, 0, VK_REMAINING_ARRAY_LAYERS, {0.375f, 0x11}}};
    if (has_stencil) {
      clears.push_back({VK_IMAGE_ASPECT_STENCIL_BIT, 1, 0, 2, {0.9f, 0x5A}});
      clears.push_back({VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, 0, 2, 1, {1.0f, 0xC3}});
    }
    VkCommandBuffer cb = begin_commands();
    transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);
    for (const Clear& c : clears) {
      VkImageSubresourceRange r{c.aspects, c.mip, 1, c.layer, c.layers};
      vkCmdClearDepthStencilImage(cb, img.t.image, img.layout, &c.v, 1, &r);
      uint32_t n = c.layers == VK_REMAINING_ARRAY_LAYERS ? 3 - c.layer : c.layers;
      for (uint32_t l = c.layer; l < c.layer + n; ++l) {
        if (c.aspects & VK_IMAGE_ASPECT_DEPTH_BIT) set_layer(m[0][c.mip], l, depth_bytes(c.v.depth));
        if (c.aspects & VK_IMAGE_ASPECT_STENCIL_BIT) set_layer(m[1][c.mip], l, {uint8_t(c.v.stencil)});
      }
    }
    submit_and_wait(cb);
    for (uint32_t mip = 0; mip < 2; ++mip) {
      Level got = read(img, VK_IMAGE_ASPECT_DEPTH_BIT, mip);
      if (has_stencil)  // the top 8 bits of a D24 word in a buffer are undefined
        for (size_t i = 3; i < got.size(); i += 4) got.bytes[i] = m[0][mip].bytes[i] = 0;
      EXPECT_TRUE(same_level(m[0][mip], got)) << "depth, mip " << mip;
      if (has_stencil) {
        EXPECT_TRUE(same_level(m[1][mip], read(img, VK_IMAGE_ASPECT_STENCIL_BIT, mip))) << "stencil, mip " << mip;
      }
    }
  }
}

// ---- Blits (NEAREST only: no format reports SAMPLED_IMAGE_FILTER_LINEAR)

class TransferBlit : public TransferTest {
 protected:
  bool blit_supported(VkFormat src, VkFormat dst) {
    return (optimal_features(src) & VK_FORMAT_FEATURE_BLIT_SRC_BIT) &&
           (optimal_features(dst) & VK_FORMAT_FEATURE_BLIT_DST_BIT);
  }
  // The spec's nearest blit of one 2D region: each dst texel centre maps to
  // u = (x + 0.5 - d0) * (s1 - s0) / (d1 - d0) + s0, sampled at floor(u) and
  // clamped to the source; `convert` turns a source texel into destination bytes.
  template <class F>
  static void expect_blit(Level& dst, uint32_t dl, Level& src, uint32_t sl, const VkOffset3D s[2],
                          const VkOffset3D d[2], F convert) {
    auto axis = [](int32_t i, int32_t s0, int32_t s1, int32_t d0, int32_t d1, uint32_t size) {
      double u = (double(i) + 0.5 - d0) * (double(s1 - s0) / double(d1 - d0)) + s0;
      return uint32_t(std::clamp(int64_t(std::floor(u)), int64_t(0), int64_t(size) - 1));
    };
    for (int32_t y = std::min(d[0].y, d[1].y); y < std::max(d[0].y, d[1].y); ++y)
      for (int32_t x = std::min(d[0].x, d[1].x); x < std::max(d[0].x, d[1].x); ++x) {
        uint32_t sx = axis(x, s[0].x, s[1].x, d[0].x, d[1].x, src.w), sy = axis(y, s[0].y, s[1].y, d[0].y, d[1].y, src.h);
        convert(src.at(sx, sy, 0, sl), dst.at(uint32_t(x), uint32_t(y), 0, dl));
      }
  }
  static void same(const uint8_t* s, uint8_t* d) { std::memcpy(d, s, 4); }
};

// Scaling up in x and down in y, from mip 1 and from a second layer.
TEST_F(TransferBlit, NearestScaleUpAndDown) {
  if (!blit_supported(VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM)) GTEST_SKIP() << "no blit features";
  Img src = image2d(VK_FORMAT_R8G8B8A8_UNORM, 8, 6, 2, 2), dst = image2d(VK_FORMAT_R8G8B8A8_UNORM, 13, 4, 1, 3);
  auto ms = fill(src, 400), md = fill(dst, 401);
  // x: 6 -> 10 (u steps of 0.6), y: 4 -> 2; then mip 1 (4x3), both layers, to 12x4.
  VkImageBlit r[2] = {{{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 1}, {{1, 1, 0}, {7, 5, 1}},
                       {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {{2, 0, 0}, {12, 2, 1}}},
                      {{VK_IMAGE_ASPECT_COLOR_BIT, 1, 0, 2}, {{0, 0, 0}, {4, 3, 1}},
                       {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 2}, {{1, 0, 0}, {13, 4, 1}}}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  transition(cb, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  vkCmdBlitImage(cb, src.t.image, src.layout, dst.t.image, dst.layout, 2, r, VK_FILTER_NEAREST);
  submit_and_wait(cb);
  expect_blit(md[0][0], 0, ms[0][0], 1, r[0].srcOffsets, r[0].dstOffsets, same);
  for (uint32_t l = 0; l < 2; ++l) expect_blit(md[0][0], 1 + l, ms[0][1], l, r[1].srcOffsets, r[1].dstOffsets, same);
  EXPECT_TRUE(same_level(md[0][0], read(dst, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
}

// Reversed destination offsets flip the image (vkCmdBlitImage2).
TEST_F(TransferBlit, NearestFlips) {
  if (!blit_supported(VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM)) GTEST_SKIP() << "no blit features";
  Img src = image2d(VK_FORMAT_R8G8B8A8_UNORM, 8, 6), dst = image2d(VK_FORMAT_R8G8B8A8_UNORM, 10, 9);
  auto ms = fill(src, 410), md = fill(dst, 411);
  const VkImageSubresourceLayers color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  VkImageBlit2 r[2] = {
      // Both axes reversed: a 180 degree turn, 1:1.
      {VK_STRUCTURE_TYPE_IMAGE_BLIT_2, nullptr, color, {{0, 0, 0}, {8, 6, 1}}, color, {{8, 6, 0}, {0, 0, 1}}},
      // x reversed and scaled 6 -> 10, y halved.
      {VK_STRUCTURE_TYPE_IMAGE_BLIT_2, nullptr, color, {{1, 0, 0}, {7, 6, 1}}, color, {{10, 6, 0}, {0, 9, 1}}}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  transition(cb, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);
  VkBlitImageInfo2 info{VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2, nullptr, src.t.image, src.layout, dst.t.image,
                        dst.layout, 2, r, VK_FILTER_NEAREST};
  vkCmdBlitImage2(cb, &info);
  submit_and_wait(cb);
  for (const VkImageBlit2& b : r) expect_blit(md[0][0], 0, ms[0][0], 0, b.srcOffsets, b.dstOffsets, same);
  // Spot checks of the rule itself: the 180 degree turn puts src (0,0) at dst (7,5).
  EXPECT_EQ(0, std::memcmp(md[0][0].at(7, 5), ms[0][0].at(0, 0), 4));
  EXPECT_TRUE(same_level(md[0][0], read(dst, VK_IMAGE_ASPECT_COLOR_BIT, 0, true)));
}

// A 3D blit scales and flips in z too: 4 slices to 2, reversed, x 4 -> 6.
TEST_F(TransferBlit, Nearest3D) {
  if (!blit_supported(VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM)) GTEST_SKIP() << "no blit features";
  Img src = image(VK_IMAGE_TYPE_3D, VK_FORMAT_R8G8B8A8_UNORM, {4, 4, 4});
  Img dst = image(VK_IMAGE_TYPE_3D, VK_FORMAT_R8G8B8A8_UNORM, {6, 4, 3});
  auto ms = fill(src, 430), md = fill(dst, 431);
  const VkImageSubresourceLayers color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  VkImageBlit r{color, {{0, 0, 0}, {4, 4, 4}}, color, {{0, 0, 3}, {6, 4, 1}}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  transition(cb, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  vkCmdBlitImage(cb, src.t.image, src.layout, dst.t.image, dst.layout, 1, &r, VK_FILTER_NEAREST);
  submit_and_wait(cb);
  for (uint32_t z = 1; z < 3; ++z) {
    // w = (z + 0.5 - 3) * 4 / -2 = 5 - 2z: slice 2 <- 1, slice 1 <- 3.
    uint32_t sz = 5 - 2 * z;
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 6; ++x) std::memcpy(md[0][0].at(x, y, z), ms[0][0].at((2 * x + 1) * 4 / 12, y, sz), 4);
  }
  EXPECT_TRUE(same_level(md[0][0], read(dst, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
}

// Depth/stencil blits (same format, NEAREST) move both aspects' values unchanged.
TEST_F(TransferBlit, NearestDepthStencil) {
  const VkFormat f = VK_FORMAT_D24_UNORM_S8_UINT;
  if (!blit_supported(f, f)) GTEST_SKIP() << "no blit features";
  Img src = image2d(f, 6, 4), dst = image2d(f, 6, 4);
  auto ms = fill(src, 440), md = fill(dst, 441);
  const VkImageSubresourceLayers ds{VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, 0, 0, 1};
  VkImageBlit r{ds, {{0, 0, 0}, {6, 4, 1}}, ds, {{6, 0, 0}, {0, 4, 1}}};  // mirrored in x
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  transition(cb, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  vkCmdBlitImage(cb, src.t.image, src.layout, dst.t.image, dst.layout, 1, &r, VK_FILTER_NEAREST);
  submit_and_wait(cb);
  for (size_t a = 0; a < 2; ++a)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 6; ++x) std::memcpy(md[a][0].at(x, y), ms[a][0].at(5 - x, y), md[a][0].b.bytes);
  Level depth = read(dst, VK_IMAGE_ASPECT_DEPTH_BIT, 0);
  for (size_t i = 3; i < depth.size(); i += 4) depth.bytes[i] = md[0][0].bytes[i] = 0;  // undefined top 8 bits
  EXPECT_TRUE(same_level(md[0][0], depth));
  EXPECT_TRUE(same_level(md[1][0], read(dst, VK_IMAGE_ASPECT_STENCIL_BIT, 0)));
}

// Format conversion: R8G8B8A8_UNORM to R32G32B32A32_SFLOAT (c / 255) and, scaled
// 2x, to B8G8R8A8_UNORM (same values, channels stored B, G, R, A).
TEST_F(TransferBlit, NearestFormatConversion) {
  if (!blit_supported(VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R32G32B32A32_SFLOAT) ||
      !blit_supported(VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM))
    GTEST_SKIP() << "no blit features";
  Img src = image2d(VK_FORMAT_R8G8B8A8_UNORM, 5, 4), f32 = image2d(VK_FORMAT_R32G32B32A32_SFLOAT, 5, 4);
  Img bgra = image2d(VK_FORMAT_B8G8R8A8_UNORM, 12, 8);
  auto ms = fill(src, 420), mf = fill(f32, 421), mb = fill(bgra, 422);
  for (size_t i = 0; i < mf[0][0].size(); i += 4) {  // finite floats in the pattern, not NaNs
    float x = float(i);
    std::memcpy(&mf[0][0].bytes[i], &x, 4);
  }
  write(f32, VK_IMAGE_ASPECT_COLOR_BIT, 0, mf[0][0]);
  const VkImageSubresourceLayers color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  VkImageBlit to_f{color, {{0, 0, 0}, {5, 4, 1}}, color, {{0, 0, 0}, {5, 4, 1}}};
  VkImageBlit to_b{color, {{0, 0, 0}, {5, 4, 1}}, color, {{1, 0, 0}, {11, 8, 1}}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  transition(cb, f32, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  transition(cb, bgra, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  vkCmdBlitImage(cb, src.t.image, src.layout, f32.t.image, f32.layout, 1, &to_f, VK_FILTER_NEAREST);
  vkCmdBlitImage(cb, src.t.image, src.layout, bgra.t.image, bgra.layout, 1, &to_b, VK_FILTER_NEAREST);
  submit_and_wait(cb);
  expect_blit(mf[0][0], 0, ms[0][0], 0, to_f.srcOffsets, to_f.dstOffsets, [](const uint8_t* s, uint8_t* d) {
    for (int c = 0; c < 4; ++c) {
      float v = float(s[c]) / 255.0f;
      std::memcpy(d + 4 * c, &v, 4);
    }
  });
  expect_blit(mb[0][0], 0, ms[0][0], 0, to_b.srcOffsets, to_b.dstOffsets, [](const uint8_t* s, uint8_t* d) {
    const uint8_t bgra_order[4] = {s[2], s[1], s[0], s[3]};
    std::memcpy(d, bgra_order, 4);
  });
  Level got = read(f32, VK_IMAGE_ASPECT_COLOR_BIT, 0);
  for (size_t i = 0; i < got.size(); i += 4) {
    float w, g;
    std::memcpy(&w, &mf[0][0].bytes[i], 4);
    std::memcpy(&g, &got.bytes[i], 4);
    ASSERT_NEAR(w, g, 1e-6f) << "float " << i / 4;
  }
  EXPECT_TRUE(same_level(mb[0][0], read(bgra, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
}

// ---- Resolves and barriers

// vkCmdResolveImage needs a multisampled source, and Mosaic offers none for a
// transfer-only colour image: the query must say so.
// Multisampled images exist where rendering to them does: 4 samples for a colour
// attachment format, 1 for a format without attachment support (a BC block format).
TEST_F(TransferTest, SampleCountsFollowAttachmentSupport) {
  VkImageFormatProperties p{};
  VK_CHECK(vkGetPhysicalDeviceImageFormatProperties(physical_, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_TYPE_2D,
                                                    VK_IMAGE_TILING_OPTIMAL,
                                                    kSrcDst | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, 0, &p));
  EXPECT_EQ(p.sampleCounts, VkSampleCountFlags(VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT));
  VK_CHECK(vkGetPhysicalDeviceImageFormatProperties(physical_, VK_FORMAT_BC1_RGBA_UNORM_BLOCK, VK_IMAGE_TYPE_2D,
                                                    VK_IMAGE_TILING_OPTIMAL, kSrcDst, 0, &p));
  EXPECT_EQ(p.sampleCounts, VkSampleCountFlags(VK_SAMPLE_COUNT_1_BIT));
}

// One command buffer, every step separated by a barrier (both kinds) with layout
// transitions: upload A, copy A -> B, clear A, copy part of B back into A.
TEST_F(TransferTest, CommandsChainedThroughBarriers) {
  Img a = image2d(VK_FORMAT_R8G8B8A8_UINT, 8, 8), b = image2d(VK_FORMAT_R8G8B8A8_UINT, 8, 8);
  auto mb = fill(b, 500);
  Level ma = pattern_level(a, VK_IMAGE_ASPECT_COLOR_BIT, 0, 501);
  TestBuffer up = make_buffer(ma.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::memcpy(up.data, ma.bytes.data(), ma.size());
  const VkImageSubresourceLayers color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  VkCommandBuffer cb = begin_commands();
  transition(cb, a, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);
  VkBufferImageCopy2 ur{VK_STRUCTURE_TYPE_BUFFER_IMAGE_COPY_2, nullptr, 0, 0, 0, color, {0, 0, 0}, {8, 8, 1}};
  VkCopyBufferToImageInfo2 ui{VK_STRUCTURE_TYPE_COPY_BUFFER_TO_IMAGE_INFO_2, nullptr, up.buffer, a.t.image, a.layout,
                              1, &ur};
  vkCmdCopyBufferToImage2(cb, &ui);
  transition(cb, a, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  transition(cb, b, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, false);
  VkImageCopy c1{color, {0, 0, 0}, color, {2, 2, 0}, {6, 6, 1}};
  vkCmdCopyImage(cb, a.t.image, a.layout, b.t.image, b.layout, 1, &c1);
  transition(cb, a, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, false);
  transition(cb, b, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  VkClearColorValue v{};
  v.uint32[0] = 7;
  v.uint32[1] = 77;
  v.uint32[2] = 177;
  v.uint32[3] = 255;
  VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(cb, a.t.image, a.layout, &v, 1, &all);
  transition(cb, a, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);  // clear -> copy write
  VkImageCopy c2{color, {1, 1, 0}, color, {4, 0, 0}, {4, 3, 1}};
  vkCmdCopyImage(cb, b.t.image, b.layout, a.t.image, a.layout, 1, &c2);
  submit_and_wait(cb);
  for (uint32_t y = 0; y < 6; ++y)
    for (uint32_t x = 0; x < 6; ++x) std::memcpy(mb[0][0].at(2 + x, 2 + y), ma.at(x, y), 4);
  Level want = level(a, VK_IMAGE_ASPECT_COLOR_BIT, 0);
  set_layer(want, 0, {7, 77, 177, 255});
  for (uint32_t y = 0; y < 3; ++y)
    for (uint32_t x = 0; x < 4; ++x) std::memcpy(want.at(4 + x, y), mb[0][0].at(1 + x, 1 + y), 4);
  EXPECT_TRUE(same_level(want, read(a, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
  EXPECT_TRUE(same_level(mb[0][0], read(b, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
}
