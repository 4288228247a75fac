// The generated table against hand-written facts from the Vulkan spec.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <vector>

#include "raster/format.h"
#include "raster/format_ids.h"

using namespace mosaic::raster;

namespace {

const FormatInfo& info(FormatId id) {
  const FormatInfo* f = format_info(id);
  EXPECT_NE(f, nullptr) << id;
  static FormatInfo none{};
  return f ? *f : none;
}

}  // namespace

TEST(FormatTable, IdsMatchVkFormatValues) {
  EXPECT_EQ(fmt::R8G8B8A8_UNORM, 37u);
  EXPECT_EQ(fmt::B8G8R8A8_SRGB, 50u);
  EXPECT_EQ(fmt::D32_SFLOAT_S8_UINT, 130u);
  EXPECT_EQ(fmt::ASTC_12x12_SRGB_BLOCK, 184u);
  EXPECT_EQ(fmt::G8B8G8R8_422_UNORM, 1000156000u);
  EXPECT_EQ(fmt::A4R4G4B4_UNORM_PACK16, 1000340000u);
  EXPECT_EQ(fmt::A4B4G4R4_UNORM_PACK16, 1000340001u);
  EXPECT_EQ(fmt::ASTC_4x4_SFLOAT_BLOCK, 1000066000u);
  EXPECT_STREQ(info(37).name, "VK_FORMAT_R8G8B8A8_UNORM");
}

TEST(FormatTable, CoversCoreAndIteratesSorted) {
  std::set<FormatId> ids;
  for (int i = 0; i < format_count(); ++i) {
    const FormatInfo& f = format_at(i);
    if (i > 0) {
      EXPECT_LT(format_at(i - 1).id, f.id);
    }
    ids.insert(f.id);
    EXPECT_EQ(format_info(f.id), &f);
    EXPECT_EQ(std::strncmp(f.name, "VK_FORMAT_", 10), 0);
  }
  for (FormatId id = 1; id <= 184; ++id) EXPECT_TRUE(ids.count(id)) << id;
  EXPECT_TRUE(ids.count(fmt::A4R4G4B4_UNORM_PACK16));
  EXPECT_EQ(format_info(0), nullptr);
  EXPECT_EQ(format_info(185), nullptr);
  EXPECT_EQ(format_info(1000054000), nullptr);  // PVRTC: extension only
}

TEST(FormatTable, BlockSizes) {
  struct Fact { FormatId id; int bytes, w, h; };
  const Fact facts[] = {
      {fmt::R8G8B8A8_UNORM, 4, 1, 1},      {fmt::R4G4_UNORM_PACK8, 1, 1, 1},
      {fmt::R8G8B8_SRGB, 3, 1, 1},         {fmt::R16G16B16A16_SFLOAT, 8, 1, 1},
      {fmt::R64G64B64A64_SFLOAT, 32, 1, 1}, {fmt::BC1_RGB_UNORM_BLOCK, 8, 4, 4},
      {fmt::BC7_SRGB_BLOCK, 16, 4, 4},     {fmt::ETC2_R8G8B8_UNORM_BLOCK, 8, 4, 4},
      {fmt::EAC_R11G11_SNORM_BLOCK, 16, 4, 4}, {fmt::ASTC_12x12_UNORM_BLOCK, 16, 12, 12},
      {fmt::ASTC_10x5_SRGB_BLOCK, 16, 10, 5}, {fmt::D32_SFLOAT_S8_UINT, 5, 1, 1},
      {fmt::D16_UNORM_S8_UINT, 3, 1, 1},   {fmt::D24_UNORM_S8_UINT, 4, 1, 1},
      {fmt::E5B9G9R9_UFLOAT_PACK32, 4, 1, 1},
  };
  for (const Fact& f : facts) {
    const FormatInfo& i = info(f.id);
    EXPECT_EQ(i.block_bytes, f.bytes) << i.name;
    EXPECT_EQ(i.block_width, f.w) << i.name;
    EXPECT_EQ(i.block_height, f.h) << i.name;
    EXPECT_EQ(i.block_depth, 1) << i.name;
  }
  EXPECT_EQ(info(fmt::BC1_RGB_UNORM_BLOCK).compression, Compression::BC);
  EXPECT_EQ(info(fmt::ETC2_R8G8B8A8_SRGB_BLOCK).compression, Compression::ETC2);
  EXPECT_EQ(info(fmt::EAC_R11_UNORM_BLOCK).compression, Compression::EAC);
  EXPECT_EQ(info(fmt::ASTC_4x4_SRGB_BLOCK).compression, Compression::ASTC);
  EXPECT_TRUE(info(fmt::BC3_SRGB_BLOCK).srgb);
}

TEST(FormatTable, PackedComponentOffsets) {
  // Packed: the name lists components from the most significant bit.
  const FormatInfo& a2 = info(fmt::A2B10G10R10_UNORM_PACK32);
  ASSERT_EQ(a2.component_count, 4);
  EXPECT_EQ(a2.packed_bits, 32);
  EXPECT_EQ(a2.components[0].channel, Channel::A);
  EXPECT_EQ(a2.components[0].bit_offset, 30);
  EXPECT_EQ(a2.components[0].bits, 2);
  EXPECT_EQ(a2.components[3].channel, Channel::R);
  EXPECT_EQ(a2.components[3].bit_offset, 0);
  EXPECT_EQ(a2.components[3].bits, 10);

  const FormatInfo& b5 = info(fmt::B5G5R5A1_UNORM_PACK16);  // vk.xml lists B,R,G,A; the name wins
  EXPECT_EQ(b5.components[0].channel, Channel::B);
  EXPECT_EQ(b5.components[0].bit_offset, 11);
  EXPECT_EQ(b5.components[1].channel, Channel::G);
  EXPECT_EQ(b5.components[1].bit_offset, 6);
  EXPECT_EQ(b5.components[2].channel, Channel::R);
  EXPECT_EQ(b5.components[2].bit_offset, 1);
  EXPECT_EQ(b5.components[3].channel, Channel::A);
  EXPECT_EQ(b5.components[3].bit_offset, 0);

  const FormatInfo& r11 = info(fmt::B10G11R11_UFLOAT_PACK32);
  EXPECT_EQ(r11.components[0].bits, 10);
  EXPECT_EQ(r11.components[0].bit_offset, 22);
  EXPECT_EQ(r11.components[2].bits, 11);
  EXPECT_EQ(r11.components[2].bit_offset, 0);

  const FormatInfo& x8 = info(fmt::X8_D24_UNORM_PACK32);
  ASSERT_EQ(x8.component_count, 1);
  EXPECT_EQ(x8.components[0].channel, Channel::D);
  EXPECT_EQ(x8.components[0].bits, 24);
  EXPECT_EQ(x8.components[0].bit_offset, 0);

  const FormatInfo& r64 = info(fmt::R64G64_UINT);  // vk.xml misnames G as B
  ASSERT_EQ(r64.component_count, 2);
  EXPECT_EQ(r64.components[1].channel, Channel::G);
  EXPECT_EQ(r64.components[1].bit_offset, 64);
}

TEST(FormatTable, ByteOrderComponentsAndKinds) {
  const FormatInfo& bgr = info(fmt::B8G8R8A8_SRGB);
  EXPECT_EQ(bgr.components[0].channel, Channel::B);
  EXPECT_EQ(bgr.components[0].bit_offset, 0);
  EXPECT_EQ(bgr.components[2].channel, Channel::R);
  EXPECT_EQ(bgr.components[2].bit_offset, 16);
  EXPECT_EQ(bgr.components[0].type, NumericType::Srgb);
  EXPECT_EQ(bgr.components[3].type, NumericType::Unorm);  // sRGB alpha is linear
  EXPECT_TRUE(bgr.srgb);
  EXPECT_EQ(info(fmt::R16G16_SINT).kind, ValueKind::Sint);
  EXPECT_EQ(info(fmt::R32_UINT).kind, ValueKind::Uint);
  EXPECT_EQ(info(fmt::S8_UINT).kind, ValueKind::Uint);
  EXPECT_EQ(info(fmt::R8_USCALED).kind, ValueKind::Float);
  const FormatInfo& ds = info(fmt::D32_SFLOAT_S8_UINT);
  EXPECT_TRUE(ds.has_depth);
  EXPECT_TRUE(ds.has_stencil);
  EXPECT_FALSE(info(fmt::D16_UNORM).has_stencil);
  EXPECT_TRUE(info(fmt::G8_B8R8_2PLANE_420_UNORM).multi_planar);
  EXPECT_TRUE(info(fmt::R10X6_UNORM_PACK16).multi_planar);
  EXPECT_FALSE(info(fmt::R16_UNORM).multi_planar);
}

TEST(FormatTable, PlaneFormats) {
  EXPECT_EQ(depth_plane_format(fmt::D16_UNORM), fmt::D16_UNORM);
  EXPECT_EQ(depth_plane_format(fmt::D16_UNORM_S8_UINT), fmt::D16_UNORM);
  EXPECT_EQ(depth_plane_format(fmt::X8_D24_UNORM_PACK32), fmt::X8_D24_UNORM_PACK32);
  EXPECT_EQ(depth_plane_format(fmt::D24_UNORM_S8_UINT), fmt::X8_D24_UNORM_PACK32);
  EXPECT_EQ(depth_plane_format(fmt::D32_SFLOAT_S8_UINT), fmt::D32_SFLOAT);
  EXPECT_EQ(depth_plane_format(fmt::S8_UINT), fmt::UNDEFINED);
  EXPECT_EQ(depth_plane_format(fmt::R8_UNORM), fmt::UNDEFINED);
  EXPECT_EQ(stencil_plane_format(fmt::D24_UNORM_S8_UINT), fmt::S8_UINT);
  EXPECT_EQ(stencil_plane_format(fmt::D32_SFLOAT_S8_UINT), fmt::S8_UINT);
  EXPECT_EQ(stencil_plane_format(fmt::S8_UINT), fmt::S8_UINT);
  EXPECT_EQ(stencil_plane_format(fmt::D32_SFLOAT), fmt::UNDEFINED);
}

TEST(FormatCaps, WhatIsImplemented) {
  FormatCaps c = format_caps(fmt::R8G8B8A8_UNORM, false);
  EXPECT_TRUE(c.transfer && c.blit_src && c.blit_dst && c.blit_linear);
  EXPECT_TRUE(c.color_attachment && c.color_blend && c.vertex_buffer);  // the renderer and vertex fetch
  EXPECT_TRUE(c.sampled && c.sampled_linear);                           // raster/sampler.cpp
  EXPECT_TRUE(c.storage && c.storage_texel_buffer && c.uniform_texel_buffer);  // raster/storage_image.cpp
  EXPECT_FALSE(c.storage_atomic || c.depth_stencil_attachment);
  EXPECT_TRUE(format_caps(fmt::R32_UINT, false).storage_atomic);
  EXPECT_TRUE(format_caps(fmt::R32_SINT, false).storage_atomic);
  EXPECT_FALSE(format_caps(fmt::R32_SFLOAT, false).storage_atomic);   // no float atomics
  EXPECT_FALSE(format_caps(fmt::R8G8B8A8_UNORM, true).storage);       // linear-tiled storage: untested
  EXPECT_TRUE(format_caps(fmt::R8G8B8A8_UNORM, true).storage_texel_buffer);  // buffers ask with linear
  EXPECT_FALSE(format_caps(fmt::R8G8B8A8_SRGB, false).storage);       // sRGB is no storage format
  EXPECT_FALSE(format_caps(fmt::D32_SFLOAT, false).storage || format_caps(fmt::D32_SFLOAT, false).uniform_texel_buffer);
  EXPECT_FALSE(format_caps(fmt::R8G8B8A8_UNORM, true).sampled);         // linear tiling: untested
  EXPECT_TRUE(format_caps(fmt::R32_SINT, false).sampled);
  EXPECT_FALSE(format_caps(fmt::R32_SINT, false).sampled_linear);       // integers filter nearest
  EXPECT_TRUE(format_caps(fmt::D32_SFLOAT, false).sampled);
  EXPECT_TRUE(format_caps(fmt::D24_UNORM_S8_UINT, false).sampled);
  EXPECT_FALSE(format_caps(fmt::D16_UNORM, false).sampled_linear);      // depth: nearest (and compare)
  EXPECT_FALSE(format_caps(fmt::S8_UINT, false).sampled);
  EXPECT_TRUE(format_caps(fmt::BC1_RGBA_SRGB_BLOCK, false).sampled);         // BC: decoded by the sampler
  EXPECT_TRUE(format_caps(fmt::BC6H_SFLOAT_BLOCK, false).sampled_linear);
  EXPECT_FALSE(format_caps(fmt::BC7_UNORM_BLOCK, true).sampled);            // linear tiling: none
  EXPECT_FALSE(format_caps(fmt::ETC2_R8G8B8A8_UNORM_BLOCK, false).sampled);  // no ETC2 decoder
  EXPECT_FALSE(format_caps(fmt::R64_SFLOAT, false).sampled);
  c = format_caps(fmt::R32_SINT, false);
  EXPECT_TRUE(c.color_attachment);
  EXPECT_FALSE(c.color_blend);  // integer formats do not blend
  EXPECT_FALSE(format_caps(fmt::E5B9G9R9_UFLOAT_PACK32, false).color_attachment);
  EXPECT_TRUE(format_caps(fmt::D32_SFLOAT_S8_UINT, false).depth_stencil_attachment);
  EXPECT_FALSE(format_caps(fmt::D32_SFLOAT_S8_UINT, false).color_attachment);
  c = format_caps(fmt::R8G8B8A8_UNORM, true);
  EXPECT_TRUE(c.transfer && c.blit_src && c.blit_dst && c.blit_linear);
  c = format_caps(fmt::R32_SINT, false);
  EXPECT_TRUE(c.blit_src && c.blit_dst);
  EXPECT_FALSE(c.blit_linear);
  c = format_caps(fmt::BC1_RGBA_SRGB_BLOCK, false);
  EXPECT_TRUE(c.transfer);
  EXPECT_TRUE(c.blit_src && c.blit_linear);  // BC sources decode (Blit.Bc1SourceNearestAndLinear); never a destination
  EXPECT_FALSE(c.blit_dst);
  EXPECT_FALSE(format_caps(fmt::BC1_RGBA_SRGB_BLOCK, true).transfer);
  c = format_caps(fmt::D24_UNORM_S8_UINT, false);
  EXPECT_TRUE(c.transfer && c.blit_src && c.blit_dst);
  EXPECT_FALSE(c.blit_linear);
  EXPECT_FALSE(format_caps(fmt::D32_SFLOAT, true).transfer);
  EXPECT_FALSE(format_caps(fmt::G8_B8R8_2PLANE_420_UNORM, false).transfer);
  EXPECT_FALSE(format_caps(fmt::UNDEFINED, false).transfer);
  EXPECT_TRUE(format_caps(fmt::R64_SFLOAT, false).transfer);
  EXPECT_FALSE(format_caps(fmt::R64_SFLOAT, false).blit_src);
  // Every non-multi-planar format transfers with optimal tiling.
  for (int i = 0; i < format_count(); ++i) {
    const FormatInfo& f = format_at(i);
    EXPECT_EQ(format_caps(f.id, false).transfer, !f.multi_planar) << f.name;
  }
}

TEST(FormatTable, CompatibilityClasses) {
  EXPECT_STREQ(info(fmt::R8G8B8A8_UNORM).compat_class, "32-bit");
  EXPECT_STREQ(info(fmt::B8G8R8A8_SRGB).compat_class, "32-bit");
  EXPECT_STREQ(info(fmt::R16G16_SFLOAT).compat_class, "32-bit");
  EXPECT_STREQ(info(fmt::BC1_RGB_UNORM_BLOCK).compat_class, "BC1_RGB");
  EXPECT_STREQ(info(fmt::BC1_RGB_SRGB_BLOCK).compat_class, "BC1_RGB");
  EXPECT_STREQ(info(fmt::BC1_RGBA_UNORM_BLOCK).compat_class, "BC1_RGBA");
  EXPECT_STREQ(info(fmt::D24_UNORM_S8_UINT).compat_class, "D24S8");
}

// Components of every uncompressed single-plane format lie inside the block and do
// not overlap, and padding (X8_D24, E5B9G9R9) is the only uncovered space.
TEST(FormatTable, ComponentsTileTheBlock) {
  for (int i = 0; i < format_count(); ++i) {
    const FormatInfo& f = format_at(i);
    if (f.compression != Compression::None || f.multi_planar) continue;
    const int total = f.packed_bits ? f.packed_bits : f.block_bytes * 8;
    EXPECT_EQ(total, f.block_bytes * 8) << f.name;
    std::vector<int> owner(total, -1);
    int covered = 0;
    for (int c = 0; c < f.component_count; ++c) {
      const FormatComponent& k = f.components[c];
      ASSERT_LE(k.bit_offset + k.bits, total) << f.name;
      for (int b = k.bit_offset; b < k.bit_offset + k.bits; ++b) {
        EXPECT_EQ(owner[b], -1) << f.name << " bit " << b;
        owner[b] = c;
      }
      covered += k.bits;
    }
    const bool padded = f.id == fmt::X8_D24_UNORM_PACK32 || f.id == fmt::E5B9G9R9_UFLOAT_PACK32;
    EXPECT_EQ(covered == total, !padded) << f.name;
  }
}
