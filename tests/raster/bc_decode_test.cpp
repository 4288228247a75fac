// raster/bc_decode.cpp against a reference decoder written here in another
// style: the block as a string of bits (bit 0 first), fields cut out of it,
// and the Khronos Data Format Specification's formulas in real arithmetic
// (RGB565 endpoints as c / 31 and c / 63, palettes as exact fractions, sRGB by
// the EOTF). Mosaic rounds S3TC palette colours to 8-bit codes, so they agree
// within half a code (sRGB: through its slope over one code); RGTC values are
// exact fractions, so they agree to float rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "raster/bc_decode.h"
#include "raster/format_ids.h"

using namespace mosaic::raster;

namespace {

struct Bits {
  std::string s;  // s[i] is bit i of the block
  explicit Bits(const uint8_t* b, int bytes) {
    for (int i = 0; i < bytes * 8; ++i) s += ((b[i / 8] >> (i % 8)) & 1) ? '1' : '0';
  }
  uint32_t field(int first, int count) const {  // bit `first` is the least significant
    uint32_t v = 0;
    for (int i = count - 1; i >= 0; --i) v = v * 2 + (s[size_t(first + i)] == '1' ? 1 : 0);
    return v;
  }
};

double srgb_eotf(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

struct Rgba {
  double v[4];
};

// S3TC colour block at bit `at` of the block (spec: "BC1", "BC2", "BC3").
Rgba ref_color(const Bits& b, int at, int texel, bool bc1, bool punch) {
  const uint32_t c0 = b.field(at, 16), c1 = b.field(at + 16, 16);
  auto unpack = [](uint32_t c, double e[3]) {
    e[0] = double(c >> 11) / 31.0;
    e[1] = double((c >> 5) & 63) / 63.0;
    e[2] = double(c & 31) / 31.0;
  };
  double e0[3], e1[3];
  unpack(c0, e0);
  unpack(c1, e1);
  const uint32_t code = b.field(at + 32 + 2 * texel, 2);
  Rgba r{{0, 0, 0, 1}};
  for (int k = 0; k < 3; ++k) {
    double p[4];
    p[0] = e0[k];
    p[1] = e1[k];
    if (!bc1 || c0 > c1) {
      p[2] = (2 * e0[k] + e1[k]) / 3;
      p[3] = (e0[k] + 2 * e1[k]) / 3;
    } else {
      p[2] = (e0[k] + e1[k]) / 2;
      p[3] = 0;
    }
    r.v[k] = p[code];
  }
  if (bc1 && c0 <= c1 && code == 3 && punch) r.v[3] = 0;
  return r;
}

// RGTC channel at bit `at` (spec: "BC4", "BC5"; BC3's alpha).
double ref_channel(const Bits& b, int at, int texel, bool snorm) {
  auto endpoint = [&](int bit) {
    int32_t v = int32_t(b.field(at + bit, 8));
    if (snorm && v >= 128) v -= 256;
    return v;
  };
  const int32_t r0 = endpoint(0), r1 = endpoint(8);
  const double scale = snorm ? 127.0 : 255.0;
  const double f0 = std::max(double(r0) / scale, -1.0), f1 = std::max(double(r1) / scale, -1.0);
  const uint32_t code = b.field(at + 16 + 3 * texel, 3);
  double p[8];
  p[0] = f0;
  p[1] = f1;
  if (r0 > r1) {
    for (int i = 1; i <= 6; ++i) p[i + 1] = ((7 - i) * f0 + i * f1) / 7;
  } else {
    for (int i = 1; i <= 4; ++i) p[i + 1] = ((5 - i) * f0 + i * f1) / 5;
    p[6] = snorm ? -1.0 : 0.0;
    p[7] = 1.0;
  }
  return p[code];
}

Rgba reference(FormatId id, const uint8_t* block, int texel) {
  const Bits b(block, int(format_info(id)->block_bytes));  // 8 bytes for BC1 and BC4
  Rgba r{{0, 0, 0, 1}};
  switch (id) {
    case fmt::BC1_RGB_UNORM_BLOCK: case fmt::BC1_RGB_SRGB_BLOCK: return ref_color(b, 0, texel, true, false);
    case fmt::BC1_RGBA_UNORM_BLOCK: case fmt::BC1_RGBA_SRGB_BLOCK: return ref_color(b, 0, texel, true, true);
    case fmt::BC2_UNORM_BLOCK: case fmt::BC2_SRGB_BLOCK:
      r = ref_color(b, 64, texel, false, false);
      r.v[3] = b.field(4 * texel, 4) / 15.0;
      return r;
    case fmt::BC3_UNORM_BLOCK: case fmt::BC3_SRGB_BLOCK:
      r = ref_color(b, 64, texel, false, false);
      r.v[3] = ref_channel(b, 0, texel, false);
      return r;
    case fmt::BC4_UNORM_BLOCK: case fmt::BC4_SNORM_BLOCK:
      r.v[0] = ref_channel(b, 0, texel, id == fmt::BC4_SNORM_BLOCK);
      return r;
    default:
      r.v[0] = ref_channel(b, 0, texel, id == fmt::BC5_SNORM_BLOCK);
      r.v[1] = ref_channel(b, 64, texel, id == fmt::BC5_SNORM_BLOCK);
      return r;
  }
}

void check_block(FormatId id, const uint8_t* block) {
  const FormatInfo& f = *format_info(id);
  const bool s3tc = id <= fmt::BC3_SRGB_BLOCK;
  for (int t = 0; t < 16; ++t) {
    TexelValue v;
    ASSERT_TRUE(decode_bc_texel(f, block, uint32_t(t % 4), uint32_t(t / 4), &v));
    Rgba r = reference(id, block, t);
    for (int k = 0; k < 4; ++k) {
      double want = r.v[k], tol = 1e-6;
      if (s3tc && k < 3) {
        tol = 0.5 / 255 + 1e-6;
        if (f.srgb) {  // within one code of the sRGB value, through the EOTF
          want = srgb_eotf(want);
          tol = std::max(std::fabs(srgb_eotf(std::min(1.0, r.v[k] + 1.0 / 255)) - want),
                         std::fabs(want - srgb_eotf(std::max(0.0, r.v[k] - 1.0 / 255)))) + 1e-6;
        }
      }
      EXPECT_NEAR(v.f[k], want, tol) << f.name << " texel " << t << " component " << k;
    }
  }
}

const FormatId kFormats[] = {fmt::BC1_RGB_UNORM_BLOCK, fmt::BC1_RGB_SRGB_BLOCK, fmt::BC1_RGBA_UNORM_BLOCK,
                             fmt::BC1_RGBA_SRGB_BLOCK, fmt::BC2_UNORM_BLOCK,     fmt::BC2_SRGB_BLOCK,
                             fmt::BC3_UNORM_BLOCK,     fmt::BC3_SRGB_BLOCK,      fmt::BC4_UNORM_BLOCK,
                             fmt::BC4_SNORM_BLOCK,     fmt::BC5_UNORM_BLOCK,     fmt::BC5_SNORM_BLOCK};

TEST(BcDecode, HandBuiltBlocksHitEveryPaletteMode) {
  // BC1, 4-colour (red > blue) and 3-colour (blue < green) palettes; texel t uses index t % 4.
  const uint8_t four[8] = {0x00, 0xF8, 0x1F, 0x00, 0xE4, 0xE4, 0xE4, 0xE4};
  const uint8_t three[8] = {0x1F, 0x00, 0xE0, 0x07, 0xE4, 0xE4, 0xE4, 0xE4};
  TexelValue v;
  // Exact values the spec gives for these endpoints (index 3 of the 3-colour
  // palette: black, transparent in BC1_RGBA).
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC1_RGBA_UNORM_BLOCK), three, 3, 0, &v));
  EXPECT_EQ(v.f[0], 0.0f);
  EXPECT_EQ(v.f[1], 0.0f);
  EXPECT_EQ(v.f[2], 0.0f);
  EXPECT_EQ(v.f[3], 0.0f);
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC1_RGB_UNORM_BLOCK), three, 3, 0, &v));
  EXPECT_EQ(v.f[3], 1.0f);  // BC1_RGB: opaque black
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC1_RGB_UNORM_BLOCK), four, 0, 0, &v));
  EXPECT_EQ(v.f[0], 1.0f);
  EXPECT_EQ(v.f[2], 0.0f);
  for (FormatId id : {fmt::BC1_RGB_UNORM_BLOCK, fmt::BC1_RGBA_SRGB_BLOCK}) {
    check_block(id, four);
    check_block(id, three);
  }
  // BC2/BC3: the colour half ignores color0 <= color1 (always 4 colours).
  uint8_t bc2[16], bc3a[16], bc3b[16];
  for (int i = 0; i < 8; ++i) bc2[i] = uint8_t((2 * i) | ((2 * i + 1) << 4));  // alpha nibble t at texel t
  const uint8_t alpha8[8] = {200, 10, 0x88, 0xC6, 0xFA, 0x88, 0xC6, 0xFA};  // 8-value mode, codes 0..7
  const uint8_t alpha6[8] = {10, 200, 0x88, 0xC6, 0xFA, 0x88, 0xC6, 0xFA};  // 6-value mode with 0 and 1
  for (int i = 0; i < 8; ++i) {
    bc2[8 + i] = bc3a[8 + i] = bc3b[8 + i] = three[i];
    bc3a[i] = alpha8[i];
    bc3b[i] = alpha6[i];
  }
  check_block(fmt::BC2_UNORM_BLOCK, bc2);
  check_block(fmt::BC2_SRGB_BLOCK, bc2);
  check_block(fmt::BC3_UNORM_BLOCK, bc3a);
  check_block(fmt::BC3_SRGB_BLOCK, bc3b);
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC3_UNORM_BLOCK), bc3b, 2, 1, &v));  // texel 6: code 6 -> 0
  EXPECT_EQ(v.f[3], 0.0f);
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC3_UNORM_BLOCK), bc3b, 3, 1, &v));  // texel 7: code 7 -> 1
  EXPECT_EQ(v.f[3], 1.0f);
  // BC4/BC5 SNORM: -128 reads as -1 (like -127), and the 6-value mode's -1 / +1.
  const uint8_t snorm8[16] = {0x7F, 0x80, 0x88, 0xC6, 0xFA, 0x88, 0xC6, 0xFA,
                              0x80, 0x40, 0x88, 0xC6, 0xFA, 0x88, 0xC6, 0xFA};
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC4_SNORM_BLOCK), snorm8, 1, 0, &v));  // code 1: -128
  EXPECT_EQ(v.f[0], -1.0f);
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC5_SNORM_BLOCK), snorm8, 2, 1, &v));  // green, 6-value mode
  EXPECT_EQ(v.f[1], -1.0f);
  ASSERT_TRUE(decode_bc_texel(*format_info(fmt::BC5_SNORM_BLOCK), snorm8, 3, 1, &v));
  EXPECT_EQ(v.f[1], 1.0f);
  for (FormatId id : {fmt::BC4_UNORM_BLOCK, fmt::BC4_SNORM_BLOCK, fmt::BC5_UNORM_BLOCK, fmt::BC5_SNORM_BLOCK})
    check_block(id, snorm8);
}

TEST(BcDecode, RandomBlocksMatchTheReference) {
  std::mt19937 rng(11);
  for (FormatId id : kFormats) {
    for (int n = 0; n < 200; ++n) {
      uint8_t block[16];
      for (uint8_t& b : block) b = uint8_t(rng());
      if (n % 4 == 0) std::swap(block[0], block[2]);  // both endpoint orders often
      check_block(id, block);
    }
  }
}

TEST(BcDecode, ReportsWhatItDecodes) {
  for (FormatId id : kFormats) EXPECT_TRUE(bc_decodable(id)) << id;
  EXPECT_FALSE(bc_decodable(fmt::R8G8B8A8_UNORM));
}

}  // namespace
