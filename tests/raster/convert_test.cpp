// decode_texel / encode_texel / depth conversions against values computed here
// from the spec's formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "raster/format.h"
#include "raster/format_ids.h"

using namespace mosaic::raster;

namespace {

const FormatInfo& F(FormatId id) { return *format_info(id); }

TexelValue fv(float r, float g = 0, float b = 0, float a = 1) {
  TexelValue v;
  v.f[0] = r; v.f[1] = g; v.f[2] = b; v.f[3] = a;
  return v;
}
TexelValue iv(int32_t r, int32_t g = 0, int32_t b = 0, int32_t a = 1) {
  TexelValue v;
  v.i[0] = r; v.i[1] = g; v.i[2] = b; v.i[3] = a;
  return v;
}
TexelValue uv(uint32_t r, uint32_t g = 0, uint32_t b = 0, uint32_t a = 1) {
  TexelValue v;
  v.u[0] = r; v.u[1] = g; v.u[2] = b; v.u[3] = a;
  return v;
}

template <typename T>
T enc(FormatId id, const TexelValue& v) {
  T out{};
  encode_texel(F(id), v, &out);
  return out;
}
template <typename T>
TexelValue dec(FormatId id, T raw) {
  TexelValue v;
  decode_texel(F(id), &raw, &v);
  return v;
}

double srgb_to_linear(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double l) { return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

}  // namespace

TEST(Unorm, DecodeAndRoundingEdges) {
  for (uint32_t c = 0; c < 256; ++c) {
    EXPECT_EQ(dec<uint8_t>(fmt::R8_UNORM, uint8_t(c)).f[0], float(c) / 255.0f);
    // The floats on either side of the midpoint (c + 0.5) / 255 round to c and c + 1.
    if (c < 255) {
      const double mid = (c + 0.5) / 255.0;
      float lo = float(mid), hi = float(mid);
      while (double(lo) >= mid) lo = std::nextafter(lo, 0.0f);
      while (double(hi) <= mid) hi = std::nextafter(hi, 2.0f);
      EXPECT_EQ(enc<uint8_t>(fmt::R8_UNORM, fv(lo)), c) << c;
      EXPECT_EQ(enc<uint8_t>(fmt::R8_UNORM, fv(hi)), c + 1) << c;
    }
  }
  EXPECT_EQ(enc<uint8_t>(fmt::R8_UNORM, fv(-0.5f)), 0);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_UNORM, fv(7.0f)), 255);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_UNORM, fv(NAN)), 0);
  EXPECT_EQ(enc<uint16_t>(fmt::R16_UNORM, fv(0.5f)), 32768);  // 32767.5 rounds up
  EXPECT_EQ(dec<uint16_t>(fmt::R16_UNORM, 65535).f[0], 1.0f);
}

TEST(Snorm, ClampAndRounding) {
  EXPECT_EQ(dec<uint8_t>(fmt::R8_SNORM, 0x80).f[0], -1.0f);  // -128 clamps to -1
  EXPECT_EQ(dec<uint8_t>(fmt::R8_SNORM, 0x81).f[0], -1.0f);
  EXPECT_EQ(dec<uint8_t>(fmt::R8_SNORM, 0x7F).f[0], 1.0f);
  EXPECT_EQ(dec<uint8_t>(fmt::R8_SNORM, 0xC0).f[0], -64.0f / 127.0f);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SNORM, fv(-1.0f)), 0x81);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SNORM, fv(-5.0f)), 0x81);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SNORM, fv(2.0f)), 0x7F);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SNORM, fv(0.5f)), 64);     // 63.5 -> 64
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SNORM, fv(-0.5f)), 0xC0);  // -63.5 -> -64
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SNORM, fv(NAN)), 0);
  EXPECT_EQ(enc<uint16_t>(fmt::R16_SNORM, fv(-1.0f)), 0x8001);
  for (int c = -127; c <= 127; ++c)
    EXPECT_EQ(int8_t(enc<uint8_t>(fmt::R8_SNORM, fv(float(c) / 127.0f))), c);
}

TEST(Scaled, AsFloat) {
  EXPECT_EQ(dec<uint8_t>(fmt::R8_USCALED, 200).f[0], 200.0f);
  EXPECT_EQ(dec<uint8_t>(fmt::R8_SSCALED, 0x80).f[0], -128.0f);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_USCALED, fv(300.0f)), 255);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_USCALED, fv(2.5f)), 3);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_USCALED, fv(-1.0f)), 0);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SSCALED, fv(-200.0f)), 0x80);
  EXPECT_EQ(enc<uint16_t>(fmt::R16_SSCALED, fv(-3.0f)), 0xFFFD);
}

TEST(Integer, ClampsToRange) {
  EXPECT_EQ(enc<uint8_t>(fmt::R8_UINT, uv(300)), 255);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_UINT, uv(17)), 17);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SINT, iv(-200)), 0x80);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SINT, iv(200)), 0x7F);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SINT, iv(-5)), 0xFB);
  EXPECT_EQ(enc<uint16_t>(fmt::R16_UINT, uv(70000)), 0xFFFF);
  EXPECT_EQ(enc<uint16_t>(fmt::R16_SINT, iv(-40000)), 0x8000);
  EXPECT_EQ(enc<uint32_t>(fmt::R32_SINT, iv(INT32_MIN)), 0x80000000u);
  EXPECT_EQ(enc<uint32_t>(fmt::R32_UINT, uv(0xFFFFFFFFu)), 0xFFFFFFFFu);
  // A2B10G10R10_UINT: R = 2000 -> 1023, A = 5 -> 3.
  EXPECT_EQ(enc<uint32_t>(fmt::A2B10G10R10_UINT_PACK32, uv(2000, 1, 2, 5)), (3u << 30) | (2u << 20) | (1u << 10) | 1023u);
  // A2B10G10R10_SINT: R = -600 -> -512, A = -1.
  EXPECT_EQ(enc<uint32_t>(fmt::A2B10G10R10_SINT_PACK32, iv(-600, 0, 0, -1)), (3u << 30) | 0x200u);
  EXPECT_EQ(dec<uint32_t>(fmt::A2B10G10R10_SINT_PACK32, (3u << 30) | 0x200u).i[0], -512);
  EXPECT_EQ(dec<uint32_t>(fmt::A2B10G10R10_SINT_PACK32, (3u << 30) | 0x200u).i[3], -1);
  EXPECT_EQ(dec<uint8_t>(fmt::R8_SINT, 0x80).i[0], -128);
  // 64-bit integers read as 32-bit lanes, clamped; write zero/sign-extended.
  EXPECT_EQ(dec<uint64_t>(fmt::R64_UINT, uint64_t(1) << 40).u[0], 0xFFFFFFFFu);
  EXPECT_EQ(dec<uint64_t>(fmt::R64_SINT, uint64_t(-5)).i[0], -5);
  EXPECT_EQ(enc<uint64_t>(fmt::R64_SINT, iv(-5)), uint64_t(-5));
  EXPECT_EQ(enc<uint64_t>(fmt::R64_UINT, uv(0xFFFFFFFFu)), 0xFFFFFFFFull);
}

TEST(MissingComponents, ReadAsZeroZeroZeroOne) {
  TexelValue v = dec<uint8_t>(fmt::R8_UNORM, 255);
  EXPECT_EQ(v.f[0], 1.0f); EXPECT_EQ(v.f[1], 0.0f); EXPECT_EQ(v.f[2], 0.0f); EXPECT_EQ(v.f[3], 1.0f);
  v = dec<uint16_t>(fmt::R8G8_UINT, 0x0102);
  EXPECT_EQ(v.u[0], 2u); EXPECT_EQ(v.u[1], 1u); EXPECT_EQ(v.u[2], 0u); EXPECT_EQ(v.u[3], 1u);
  v = dec<uint32_t>(fmt::R32_SINT, uint32_t(-7));
  EXPECT_EQ(v.i[0], -7); EXPECT_EQ(v.i[3], 1);
  v = dec<uint16_t>(fmt::R5G6B5_UNORM_PACK16, 0);
  EXPECT_EQ(v.f[3], 1.0f);
}

TEST(Packed, DistinctComponents) {
  EXPECT_EQ(enc<uint16_t>(fmt::R5G6B5_UNORM_PACK16, fv(1, 0, 0)), 0xF800);
  EXPECT_EQ(enc<uint16_t>(fmt::R5G6B5_UNORM_PACK16, fv(0, 1, 0)), 0x07E0);
  EXPECT_EQ(enc<uint16_t>(fmt::R5G6B5_UNORM_PACK16, fv(0, 0, 1)), 0x001F);
  EXPECT_EQ(enc<uint16_t>(fmt::B5G6R5_UNORM_PACK16, fv(1, 0, 0)), 0x001F);
  EXPECT_EQ(enc<uint16_t>(fmt::R4G4B4A4_UNORM_PACK16, fv(1, 0, 0, 0)), 0xF000);
  EXPECT_EQ(enc<uint16_t>(fmt::R4G4B4A4_UNORM_PACK16, fv(0, 0, 0, 1)), 0x000F);
  EXPECT_EQ(enc<uint16_t>(fmt::B4G4R4A4_UNORM_PACK16, fv(0, 0, 1, 0)), 0xF000);
  EXPECT_EQ(enc<uint16_t>(fmt::A4R4G4B4_UNORM_PACK16, fv(0, 0, 0, 1)), 0xF000);
  EXPECT_EQ(enc<uint16_t>(fmt::A4R4G4B4_UNORM_PACK16, fv(0, 0, 1, 0)), 0x000F);
  EXPECT_EQ(enc<uint16_t>(fmt::A4B4G4R4_UNORM_PACK16, fv(1, 0, 0, 0)), 0x000F);
  EXPECT_EQ(enc<uint16_t>(fmt::A1R5G5B5_UNORM_PACK16, fv(0, 0, 0, 1)), 0x8000);
  EXPECT_EQ(enc<uint16_t>(fmt::R5G5B5A1_UNORM_PACK16, fv(0, 0, 0, 1)), 0x0001);
  EXPECT_EQ(enc<uint16_t>(fmt::B5G5R5A1_UNORM_PACK16, fv(0, 0, 1, 0)), 0xF800);
  EXPECT_EQ(enc<uint16_t>(fmt::B5G5R5A1_UNORM_PACK16, fv(1, 0, 0, 0)), 0x003E);
  EXPECT_EQ(enc<uint8_t>(fmt::R4G4_UNORM_PACK8, fv(1, 0)), 0xF0);
  // Distinct values in every field: R = 3/15, G = 5/15, B = 9/15, A = 12/15.
  TexelValue v = dec<uint16_t>(fmt::R4G4B4A4_UNORM_PACK16, 0x359C);
  EXPECT_EQ(v.f[0], 3.0f / 15); EXPECT_EQ(v.f[1], 5.0f / 15); EXPECT_EQ(v.f[2], 9.0f / 15); EXPECT_EQ(v.f[3], 12.0f / 15);
  v = dec<uint16_t>(fmt::A1R5G5B5_UNORM_PACK16, uint16_t((1u << 15) | (3u << 10) | (7u << 5) | 11u));
  EXPECT_EQ(v.f[0], 3.0f / 31); EXPECT_EQ(v.f[1], 7.0f / 31); EXPECT_EQ(v.f[2], 11.0f / 31); EXPECT_EQ(v.f[3], 1.0f);
  const uint32_t w = (2u << 30) | (3u << 20) | (5u << 10) | 7u;
  v = dec<uint32_t>(fmt::A2B10G10R10_UNORM_PACK32, w);
  EXPECT_EQ(v.f[0], 7.0f / 1023); EXPECT_EQ(v.f[1], 5.0f / 1023); EXPECT_EQ(v.f[2], 3.0f / 1023); EXPECT_EQ(v.f[3], 2.0f / 3);
  v = dec<uint32_t>(fmt::A2R10G10B10_UINT_PACK32, w);
  EXPECT_EQ(v.u[0], 3u); EXPECT_EQ(v.u[1], 5u); EXPECT_EQ(v.u[2], 7u); EXPECT_EQ(v.u[3], 2u);
  v = dec<uint32_t>(fmt::A8B8G8R8_UINT_PACK32, 0x04030201u);
  EXPECT_EQ(v.u[0], 1u); EXPECT_EQ(v.u[1], 2u); EXPECT_EQ(v.u[2], 3u); EXPECT_EQ(v.u[3], 4u);
}

TEST(ByteOrder, BgraAndRgb) {
  const uint8_t bgra[4] = {10, 20, 30, 40};
  TexelValue v;
  decode_texel(F(fmt::B8G8R8A8_UINT), bgra, &v);
  EXPECT_EQ(v.u[0], 30u); EXPECT_EQ(v.u[1], 20u); EXPECT_EQ(v.u[2], 10u); EXPECT_EQ(v.u[3], 40u);
  uint8_t out[3] = {};
  encode_texel(F(fmt::B8G8R8_UINT), uv(1, 2, 3), out);
  EXPECT_EQ(out[0], 3); EXPECT_EQ(out[1], 2); EXPECT_EQ(out[2], 1);
  uint16_t rgba16[4] = {};
  encode_texel(F(fmt::R16G16B16A16_SFLOAT), fv(1.0f, -2.0f, 0.5f, 65504.0f), rgba16);
  EXPECT_EQ(rgba16[0], 0x3C00); EXPECT_EQ(rgba16[1], 0xC000); EXPECT_EQ(rgba16[2], 0x3800); EXPECT_EQ(rgba16[3], 0x7BFF);
  double d[2] = {0.1, -3.0};
  decode_texel(F(fmt::R64G64_SFLOAT), d, &v);
  EXPECT_EQ(v.f[0], float(0.1)); EXPECT_EQ(v.f[1], -3.0f); EXPECT_EQ(v.f[3], 1.0f);
}

TEST(UFloatFormats, B10G11R11AndE5B9G9R9) {
  // R = 1.0 (11-bit exp 15), G = 2.0 (exp 16), B = 0.5 (10-bit exp 14).
  const uint32_t w = (15u << 6) | ((16u << 6) << 11) | ((14u << 5) << 22);
  TexelValue v = dec<uint32_t>(fmt::B10G11R11_UFLOAT_PACK32, w);
  EXPECT_EQ(v.f[0], 1.0f); EXPECT_EQ(v.f[1], 2.0f); EXPECT_EQ(v.f[2], 0.5f); EXPECT_EQ(v.f[3], 1.0f);
  EXPECT_EQ(enc<uint32_t>(fmt::B10G11R11_UFLOAT_PACK32, fv(1.0f, 2.0f, 0.5f)), w);
  EXPECT_EQ(enc<uint32_t>(fmt::B10G11R11_UFLOAT_PACK32, fv(-1.0f, INFINITY, 1e9f)), (0x7C0u << 11) | (0x3DFu << 22));
  const uint32_t e = (17u << 27) | (256u << 18) | (32u << 9) | 64u;
  v = dec<uint32_t>(fmt::E5B9G9R9_UFLOAT_PACK32, e);
  EXPECT_EQ(v.f[0], 0.5f); EXPECT_EQ(v.f[1], 0.25f); EXPECT_EQ(v.f[2], 2.0f); EXPECT_EQ(v.f[3], 1.0f);
  EXPECT_EQ(enc<uint32_t>(fmt::E5B9G9R9_UFLOAT_PACK32, fv(0.5f, 0.25f, 2.0f)), e);
}

TEST(Srgb, DecodeMatchesSpecFormula) {
  for (uint32_t c = 0; c < 256; ++c) {
    const TexelValue v = dec<uint32_t>(fmt::R8G8B8A8_SRGB, c | (c << 8) | (c << 16) | (c << 24));
    EXPECT_EQ(v.f[0], float(srgb_to_linear(c / 255.0))) << c;
    EXPECT_EQ(v.f[3], float(c) / 255.0f) << c;  // alpha is linear
  }
}

TEST(Srgb, EncodeIsCorrectlyRounded) {
  // A sweep over [0, 1] plus exact decoded values.
  for (int i = 0; i <= 200000; ++i) {
    const float l = float(i) / 200000.0f;
    const double s = linear_to_srgb(double(l)) * 255.0;
    const double r = std::floor(s + 0.5);
    if (std::fabs(s - std::floor(s) - 0.5) < 1e-9) continue;  // too close to a tie to judge
    ASSERT_EQ(enc<uint8_t>(fmt::R8_SRGB, fv(l)), uint8_t(r)) << l;
  }
  for (uint32_t c = 0; c < 256; ++c) {
    const float l = dec<uint8_t>(fmt::R8_SRGB, uint8_t(c)).f[0];
    EXPECT_EQ(enc<uint8_t>(fmt::R8_SRGB, fv(l)), c);
  }
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SRGB, fv(-1.0f)), 0);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SRGB, fv(2.0f)), 255);
  EXPECT_EQ(enc<uint8_t>(fmt::R8_SRGB, fv(NAN)), 0);
  uint8_t bgra[4];
  encode_texel(F(fmt::B8G8R8A8_SRGB), fv(1.0f, 0.0f, 0.5f, 0.5f), bgra);
  EXPECT_EQ(bgra[0], 188);  // 255 * srgb(0.5) = 187.5 + 0.0x -> 188
  EXPECT_EQ(bgra[2], 255);
  EXPECT_EQ(bgra[3], 128);  // alpha 127.5 -> 128, linear
}

TEST(Depth, EncodeDecode) {
  uint16_t d16;
  encode_depth(fmt::D16_UNORM, 0.5f, &d16);
  EXPECT_EQ(d16, 32768);
  encode_depth(fmt::D16_UNORM, 1.5f, &d16);
  EXPECT_EQ(d16, 65535);
  encode_depth(fmt::D16_UNORM, -1.0f, &d16);
  EXPECT_EQ(d16, 0);
  encode_depth(fmt::D16_UNORM, 1.0f / 65535.0f, &d16);
  EXPECT_EQ(d16, 1);
  uint32_t d24 = 0xFFFFFFFFu;
  encode_depth(fmt::X8_D24_UNORM_PACK32, 1.0f, &d24);
  EXPECT_EQ(d24, 0x00FFFFFFu);
  encode_depth(fmt::X8_D24_UNORM_PACK32, 0.25f, &d24);
  EXPECT_EQ(d24, 4194304u);  // 0.25 * 16777215 = 4194303.75
  EXPECT_EQ(decode_depth(fmt::X8_D24_UNORM_PACK32, &d24), 4194304.0f / 16777215.0f);
  const uint32_t junk_top = 0xAB000000u | 0xFFFFFFu;
  EXPECT_EQ(decode_depth(fmt::X8_D24_UNORM_PACK32, &junk_top), 1.0f);
  d16 = 65535;
  EXPECT_EQ(decode_depth(fmt::D16_UNORM, &d16), 1.0f);
  float d32;
  encode_depth(fmt::D32_SFLOAT, -0.25f, &d32);
  EXPECT_EQ(d32, -0.25f);
  encode_depth(fmt::D32_SFLOAT, 3.0f, &d32);
  EXPECT_EQ(decode_depth(fmt::D32_SFLOAT, &d32), 3.0f);
}

// Every uncompressed colour format: texels built from representable values per
// component (excluding the non-canonical SNORM minimum and NaNs) survive decode +
// encode bit for bit, so no format loses information in blits between equals.
TEST(RoundTrip, EveryUncompressedColourFormat) {
  std::mt19937_64 rng(1234);
  int formats = 0;
  for (int fi = 0; fi < format_count(); ++fi) {
    const FormatInfo& f = format_at(fi);
    if (f.compression != Compression::None || f.multi_planar || f.has_depth || f.has_stencil) continue;
    ++formats;
    for (int iter = 0; iter < 200; ++iter) {
      uint8_t raw[32] = {};
      uint64_t word = 0;
      if (f.id == fmt::E5B9G9R9_UFLOAT_PACK32) {
        // Canonical shared-exponent texels: the largest mantissa has its top bit set.
        const uint32_t e = uint32_t(rng() % 31) + 1, m0 = 256 + uint32_t(rng() % 256);
        const uint32_t w = (e << 27) | (uint32_t(rng() % 512) << 18) | (uint32_t(rng() % 256) << 9) | m0;
        std::memcpy(raw, &w, 4);
      } else {
        for (int c = 0; c < f.component_count; ++c) {
          const FormatComponent& k = f.components[c];
          uint64_t v = rng();
          if (k.bits < 64) v &= (uint64_t(1) << k.bits) - 1;
          if ((k.type == NumericType::Snorm) && v == (uint64_t(1) << (k.bits - 1))) v = 0;
          if (k.type == NumericType::Uint && k.bits == 64) v &= 0x7FFFFFFF;
          if (k.type == NumericType::Sint && k.bits == 64) v = uint64_t(int64_t(int32_t(uint32_t(v))));
          if (k.type == NumericType::Sfloat && k.bits == 64) {
            const double d = double(float(int32_t(uint32_t(v))) * 0.001f);
            std::memcpy(&v, &d, 8);
          }
          if (k.type == NumericType::Sfloat && k.bits == 32 && ((v >> 23) & 0xFF) == 0xFF) v &= ~(uint64_t(1) << 30);
          if (k.type == NumericType::Sfloat && k.bits == 16 && ((v >> 10) & 0x1F) == 0x1F) v &= ~(uint64_t(1) << 14);
          if (k.type == NumericType::Ufloat && ((v >> (k.bits - 5)) & 0x1F) == 0x1F) v &= ~(uint64_t(1) << (k.bits - 2));
          if (f.packed_bits) word |= v << k.bit_offset;
          else std::memcpy(raw + k.bit_offset / 8, &v, k.bits / 8);
        }
        if (f.packed_bits) std::memcpy(raw, &word, f.packed_bits / 8);
      }
      TexelValue t;
      decode_texel(f, raw, &t);
      uint8_t back[32] = {};
      encode_texel(f, t, back);
      ASSERT_EQ(std::memcmp(raw, back, f.block_bytes), 0) << f.name << " iteration " << iter;
    }
  }
  EXPECT_GT(formats, 100);
}
