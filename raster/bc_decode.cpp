// BC1-BC5 per the Khronos Data Format Specification: S3TC (BC1-BC3) colour
// and alpha blocks, RGTC (BC4, BC5) single-channel blocks; BC6H and BC7 are
// raster/bc_decode_bptc.cpp's.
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

// S3TC colour block: 8-bit codes of texel t. The palette is the spec's exact
// fraction of the RGB565 endpoints (c / 31, c / 63, thirds or halves of them)
// rounded once to the nearest code. `three_colour`: BC1, where color0 <= color1
// selects the 3-colour palette (index 3: black, transparent when
// `punch_alpha`); BC2/BC3 always use the 4-colour one.
void s3tc_color(const uint8_t* b, uint32_t t, bool three_colour, bool punch_alpha, uint8_t rgba[4]) {
  const uint32_t c0 = b[0] | uint32_t(b[1]) << 8, c1 = b[2] | uint32_t(b[3]) << 8;
  const uint32_t index = uint32_t(load_le64(b) >> (32 + 2 * t)) & 3u;
  const bool four = !three_colour || c0 > c1;
  const uint32_t shift[3] = {11, 5, 0}, max[3] = {31, 63, 31};
  rgba[3] = 255;
  for (int k = 0; k < 3; ++k) {
    const uint32_t e0 = (c0 >> shift[k]) & max[k], e1 = (c1 >> shift[k]) & max[k];
    uint32_t num, den = max[k];  // the palette entry is num / den of full scale
    switch (index) {
      case 0: num = e0; break;
      case 1: num = e1; break;
      case 2: num = four ? 2 * e0 + e1 : e0 + e1; den *= four ? 3 : 2; break;
      default: num = four ? e0 + 2 * e1 : 0; den *= 3; break;
    }
    rgba[k] = uint8_t((510 * num + den) / (2 * den));  // round(255 * num / den)
  }
  if (!four && index == 3 && punch_alpha) rgba[3] = 0;
}

// RGTC channel block (also BC3's alpha): the value of texel t. UNORM codes
// 0..255 map to [0, 1]; SNORM codes -127..127 to [-1, 1] (-128 reads as -127).
float rgtc_channel(const uint8_t* b, uint32_t t, bool snorm) {
  const uint32_t index = uint32_t(load_le64(b) >> (16 + 3 * t)) & 7u;
  const int32_t raw0 = snorm ? int32_t(int8_t(b[0])) : int32_t(b[0]);
  const int32_t raw1 = snorm ? int32_t(int8_t(b[1])) : int32_t(b[1]);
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

void to_float(const uint8_t rgba[4], bool srgb, TexelValue* out) {
  for (int k = 0; k < 3; ++k) out->f[k] = srgb ? srgb8_to_linear(rgba[k]) : float(rgba[k]) / 255.0f;
  out->f[3] = float(rgba[3]) / 255.0f;
}

}  // namespace

bool bc_decodable(FormatId id) { return id >= fmt::BC1_RGB_UNORM_BLOCK && id <= fmt::BC7_SRGB_BLOCK; }

bool decode_bc_texel(const FormatInfo& f, const uint8_t* b, uint32_t x, uint32_t y, TexelValue* out) {
  const uint32_t t = (y & 3u) * 4 + (x & 3u);
  uint8_t rgba[4];
  out->f[0] = out->f[1] = out->f[2] = 0.0f;
  out->f[3] = 1.0f;
  switch (f.id) {
    case fmt::BC1_RGB_UNORM_BLOCK: case fmt::BC1_RGB_SRGB_BLOCK:
    case fmt::BC1_RGBA_UNORM_BLOCK: case fmt::BC1_RGBA_SRGB_BLOCK: {
      const bool alpha = f.id == fmt::BC1_RGBA_UNORM_BLOCK || f.id == fmt::BC1_RGBA_SRGB_BLOCK;
      s3tc_color(b, t, true, alpha, rgba);
      to_float(rgba, f.srgb, out);
      return true;
    }
    case fmt::BC2_UNORM_BLOCK: case fmt::BC2_SRGB_BLOCK: {
      s3tc_color(b + 8, t, false, false, rgba);
      to_float(rgba, f.srgb, out);
      out->f[3] = float(uint32_t(load_le64(b) >> (4 * t)) & 15u) / 15.0f;  // explicit 4-bit alpha
      return true;
    }
    case fmt::BC3_UNORM_BLOCK: case fmt::BC3_SRGB_BLOCK: {
      s3tc_color(b + 8, t, false, false, rgba);
      to_float(rgba, f.srgb, out);
      out->f[3] = rgtc_channel(b, t, false);
      return true;
    }
    case fmt::BC4_UNORM_BLOCK: case fmt::BC4_SNORM_BLOCK:
      out->f[0] = rgtc_channel(b, t, f.id == fmt::BC4_SNORM_BLOCK);
      return true;
    case fmt::BC5_UNORM_BLOCK: case fmt::BC5_SNORM_BLOCK:
      out->f[0] = rgtc_channel(b, t, f.id == fmt::BC5_SNORM_BLOCK);
      out->f[1] = rgtc_channel(b + 8, t, f.id == fmt::BC5_SNORM_BLOCK);
      return true;
    case fmt::BC6H_UFLOAT_BLOCK: case fmt::BC6H_SFLOAT_BLOCK:
      decode_bc6h_texel(b, f.id == fmt::BC6H_SFLOAT_BLOCK, t, out->f);
      return true;
    case fmt::BC7_UNORM_BLOCK: case fmt::BC7_SRGB_BLOCK:
      decode_bc7_texel(b, t, rgba);
      to_float(rgba, f.srgb, out);
      return true;
    default:
      out->f[3] = 0.0f;
      return false;
  }
}

}  // namespace mosaic::raster
