// BC1-BC5 per the Khronos Data Format Specification: S3TC (BC1-BC3) colour
// and alpha blocks, RGTC (BC4, BC5) single-channel blocks; BC6H and BC7 are
// raster/bc_decode_bptc.cpp's. One texel or a whole block go through the same
// code: palettes decode an entry the first time a texel uses it.
#include "raster/bc_decode.h"

#include "raster/format_ids.h"
#include "raster/srgb.h"

namespace mosaic::raster {
namespace {

// Blocks are little-endian bit strings.
uint64_t load_le64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

float unorm8(uint8_t c, bool srgb) { return srgb ? srgb8_to_linear(c) : float(c) / 255.0f; }

// S3TC colour block. The palette is the spec's exact fraction of the RGB565
// endpoints (c / 31, c / 63, thirds or halves of them) rounded once to the
// nearest code. `three_colour`: BC1, where color0 <= color1 selects the
// 3-colour palette (index 3: black, transparent when `punch_alpha`); BC2/BC3
// always use the 4-colour one. Entries as floats (sRGB decoded, alpha linear).
struct S3tcColor {
  uint32_t c0, c1, indices;
  bool four, punch_alpha, srgb;
  uint32_t have = 0;  // bit i: entry i decoded
  float entry[4][4];
  S3tcColor(const uint8_t* b, bool three_colour, bool punch, bool is_srgb)
      : c0(b[0] | uint32_t(b[1]) << 8), c1(b[2] | uint32_t(b[3]) << 8),
        indices(b[4] | uint32_t(b[5]) << 8 | uint32_t(b[6]) << 16 | uint32_t(b[7]) << 24),
        four(!three_colour || c0 > c1), punch_alpha(punch), srgb(is_srgb) {}
  const float* texel(uint32_t t) {
    const uint32_t index = (indices >> (2 * t)) & 3u;
    if (!((have >> index) & 1u)) decode(index);
    return entry[index];
  }
  void decode(uint32_t index) {
    static constexpr uint32_t kShift[3] = {11, 5, 0}, kMax[3] = {31, 63, 31};
    float* out = entry[index];
    for (int k = 0; k < 3; ++k) {
      const uint32_t e0 = (c0 >> kShift[k]) & kMax[k], e1 = (c1 >> kShift[k]) & kMax[k];
      uint32_t num, den = kMax[k];  // the palette entry is num / den of full scale
      switch (index) {
        case 0: num = e0; break;
        case 1: num = e1; break;
        case 2: num = four ? 2 * e0 + e1 : e0 + e1; den *= four ? 3 : 2; break;
        default: num = four ? e0 + 2 * e1 : 0; den *= 3; break;
      }
      out[k] = unorm8(uint8_t((510 * num + den) / (2 * den)), srgb);  // round(255 * num / den)
    }
    out[3] = !four && index == 3 && punch_alpha ? 0.0f : 1.0f;
    have |= 1u << index;
  }
};

// RGTC channel block (also BC3's alpha). UNORM codes 0..255 map to [0, 1];
// SNORM codes -127..127 to [-1, 1] (-128 reads as -127).
struct RgtcChannel {
  uint64_t bits;
  int32_t raw0, raw1;
  bool snorm;
  uint32_t have = 0;
  float entry[8];
  RgtcChannel(const uint8_t* b, bool is_snorm)
      : bits(load_le64(b)), raw0(is_snorm ? int32_t(int8_t(b[0])) : int32_t(b[0])),
        raw1(is_snorm ? int32_t(int8_t(b[1])) : int32_t(b[1])), snorm(is_snorm) {}
  float texel(uint32_t t) {
    const uint32_t index = uint32_t(bits >> (16 + 3 * t)) & 7u;
    if (!((have >> index) & 1u)) {
      entry[index] = value(index);
      have |= 1u << index;
    }
    return entry[index];
  }
  float value(uint32_t index) const {
    const float scale = snorm ? 127.0f : 255.0f;
    const int32_t lo = snorm ? -127 : 0, r0 = raw0 < lo ? lo : raw0, r1 = raw1 < lo ? lo : raw1;
    if (index == 0) return float(r0) / scale;
    if (index == 1) return float(r1) / scale;
    const int32_t i = int32_t(index);
    if (raw0 > raw1) return float((8 - i) * r0 + (i - 1) * r1) / (7.0f * scale);
    if (index == 6) return snorm ? -1.0f : 0.0f;
    if (index == 7) return 1.0f;
    return float((6 - i) * r0 + (i - 1) * r1) / (5.0f * scale);
  }
};

// Texels first .. first + count - 1 of the block into out[0 .. count - 1].
bool decode_texels(const FormatInfo& f, const uint8_t* b, uint32_t first, uint32_t count, TexelValue* out) {
  const uint32_t end = first + count;
  for (uint32_t i = 0; i < count; ++i) {
    out[i].f[0] = out[i].f[1] = out[i].f[2] = 0.0f;
    out[i].f[3] = 1.0f;
  }
  auto color = [&](S3tcColor& c) {
    for (uint32_t t = first; t < end; ++t) {
      const float* e = c.texel(t);
      for (int k = 0; k < 4; ++k) out[t - first].f[k] = e[k];
    }
  };
  auto channel = [&](RgtcChannel& c, int k) {
    for (uint32_t t = first; t < end; ++t) out[t - first].f[k] = c.texel(t);
  };
  switch (f.id) {
    case fmt::BC1_RGB_UNORM_BLOCK: case fmt::BC1_RGB_SRGB_BLOCK:
    case fmt::BC1_RGBA_UNORM_BLOCK: case fmt::BC1_RGBA_SRGB_BLOCK: {
      const bool alpha = f.id == fmt::BC1_RGBA_UNORM_BLOCK || f.id == fmt::BC1_RGBA_SRGB_BLOCK;
      S3tcColor c(b, true, alpha, f.srgb);
      color(c);
      return true;
    }
    case fmt::BC2_UNORM_BLOCK: case fmt::BC2_SRGB_BLOCK: {
      S3tcColor c(b + 8, false, false, f.srgb);
      color(c);
      const uint64_t a = load_le64(b);
      for (uint32_t t = first; t < end; ++t)
        out[t - first].f[3] = float(uint32_t(a >> (4 * t)) & 15u) / 15.0f;  // explicit 4-bit alpha
      return true;
    }
    case fmt::BC3_UNORM_BLOCK: case fmt::BC3_SRGB_BLOCK: {
      S3tcColor c(b + 8, false, false, f.srgb);
      color(c);
      RgtcChannel a(b, false);
      channel(a, 3);
      return true;
    }
    case fmt::BC4_UNORM_BLOCK: case fmt::BC4_SNORM_BLOCK: {
      RgtcChannel r(b, f.id == fmt::BC4_SNORM_BLOCK);
      channel(r, 0);
      return true;
    }
    case fmt::BC5_UNORM_BLOCK: case fmt::BC5_SNORM_BLOCK: {
      RgtcChannel r(b, f.id == fmt::BC5_SNORM_BLOCK), g(b + 8, f.id == fmt::BC5_SNORM_BLOCK);
      channel(r, 0);
      channel(g, 1);
      return true;
    }
    case fmt::BC6H_UFLOAT_BLOCK: case fmt::BC6H_SFLOAT_BLOCK:
      for (uint32_t t = first; t < end; ++t) decode_bc6h_texel(b, f.id == fmt::BC6H_SFLOAT_BLOCK, t, out[t - first].f);
      return true;
    case fmt::BC7_UNORM_BLOCK: case fmt::BC7_SRGB_BLOCK: {
      uint8_t rgba[16][4];
      decode_bc7_texels(b, first, count, rgba);
      for (uint32_t i = 0; i < count; ++i) {
        for (int k = 0; k < 3; ++k) out[i].f[k] = unorm8(rgba[i][k], f.srgb);
        out[i].f[3] = float(rgba[i][3]) / 255.0f;
      }
      return true;
    }
    default:
      for (uint32_t i = 0; i < count; ++i) out[i].f[3] = 0.0f;
      return false;
  }
}

}  // namespace

bool bc_decodable(FormatId id) { return id >= fmt::BC1_RGB_UNORM_BLOCK && id <= fmt::BC7_SRGB_BLOCK; }

bool decode_bc_texel(const FormatInfo& f, const uint8_t* b, uint32_t x, uint32_t y, TexelValue* out) {
  return decode_texels(f, b, (y & 3u) * 4 + (x & 3u), 1, out);
}

bool decode_bc_block(const FormatInfo& f, const uint8_t* b, TexelValue out[16]) { return decode_texels(f, b, 0, 16, out); }

}  // namespace mosaic::raster
