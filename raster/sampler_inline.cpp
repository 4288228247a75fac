// The views and samplers the JIT's inline sampler takes (abi::InlineImage,
// abi::InlineSampler): cases whose formulas the generated code repeats per
// lane (sampler.cpp's LOD, sampler_lanes.h's pick_levels, texel_space,
// linear_texels, linear_sum, filter_levels; the texel decoding of sampler_quad.cpp).
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "raster/format_ids.h"
#include "raster/sampler.h"
#include "raster/sampler_lanes.h"
#include "raster/srgb.h"

namespace mosaic::raster {

// The descriptor's handle is the struct's address; the generated code reads the first member.
static_assert(std::is_standard_layout_v<SampledImage> && offsetof(SampledImage, inline_image) == 0);
static_assert(std::is_standard_layout_v<SamplerState> && offsetof(SamplerState, inline_sampler) == 0);

namespace {
// A level addressed with 32-bit offsets, texel coordinates below 2^24 (the
// generated code's floor is exact there), one sample.
bool level_fits(const Surface& sf) {
  return sf.base && sf.samples == 1 && sf.width != 0 && sf.height != 0 && sf.width <= (1u << 24) &&
         sf.height <= (1u << 24) && sf.row_pitch * sf.height <= 0x7fffffffu;
}
bool pow2(uint32_t v) { return (v & (v - 1)) == 0; }

// UNORM codes decoded as decode_texel and the 4-lane path do: float(c) / 255.
struct UnormTable {
  float v[256];
  UnormTable() {
    for (uint32_t c = 0; c < 256; ++c) v[c] = float(c) / 255.0f;
  }
};
const float* unorm8_table() {
  static const UnormTable t;
  return t.v;
}
}  // namespace

abi::InlineImage inline_image(const SampledImage& img) {
  abi::InlineImage out;
  if (!img.format || img.view_type != ViewType::k2D || img.levels == 0 ||
      img.levels > abi::kInlineLevels || img.levels > kMaxSampledLevels)
    return out;
  abi::InlineTexels t;
  switch (img.format->id) {
    case fmt::R8G8B8A8_UNORM: t = abi::InlineTexels::kRgba8; break;
    case fmt::B8G8R8A8_UNORM: t = abi::InlineTexels::kBgra8; break;
    case fmt::R8G8B8A8_SRGB: t = abi::InlineTexels::kRgba8Srgb; break;
    case fmt::B8G8R8A8_SRGB: t = abi::InlineTexels::kBgra8Srgb; break;
    case fmt::X8_D24_UNORM_PACK32: t = abi::InlineTexels::kD24; break;
    case fmt::D32_SFLOAT: t = abi::InlineTexels::kD32; break;
    default: return out;
  }
  // Depth formats only as depth views (d, 0, 0, 1), the others only as colour.
  const bool depth_format = t == abi::InlineTexels::kD24 || t == abi::InlineTexels::kD32;
  if (img.depth != depth_format) return out;
  for (uint32_t k = 0; k < 4; ++k) {
    const Swizzle sw = img.swizzle[k];
    if (sw != Swizzle::kIdentity && uint32_t(sw) != uint32_t(Swizzle::kR) + k) return out;
  }
  uint8_t p2 = 3;
  for (uint32_t l = 0; l < img.levels; ++l) {
    const Surface& sf = img.level[l];
    if (!level_fits(sf)) return out;
    out.level[l].base = sf.base;
    out.level[l].size[0] = int32_t(sf.width);
    out.level[l].size[1] = int32_t(sf.height);
    out.level[l].row_pitch = int32_t(sf.row_pitch);
    if (!pow2(sf.width)) p2 &= ~1u;
    if (!pow2(sf.height)) p2 &= ~2u;
  }
  out.texels = t;
  out.pow2 = p2;
  out.levels = uint8_t(img.levels);
  const bool srgb = t == abi::InlineTexels::kRgba8Srgb || t == abi::InlineTexels::kBgra8Srgb;
  out.rgb = srgb ? srgb8_decode_table() : unorm8_table();
  out.alpha = unorm8_table();
  return out;
}

abi::InlineSampler inline_sampler(const SamplerState& s) {
  abi::InlineSampler out;
  // One filter for both and no anisotropy: lambda only picks the levels.
  if (s.unnormalized || s.mag_filter != s.min_filter || s.max_anisotropy > 1.0f) return out;
  if (std::isnan(s.lod_bias) || std::isnan(s.min_lod) || std::isnan(s.max_lod)) return out;
  for (int k = 0; k < 2; ++k) {
    if (s.address[k] == AddressMode::kRepeat) out.address[k] = abi::InlineAddress::kRepeat;
    else if (s.address[k] == AddressMode::kClampToEdge) out.address[k] = abi::InlineAddress::kClampToEdge;
    else if (s.address[k] == AddressMode::kClampToBorder) out.address[k] = abi::InlineAddress::kClampToBorder;
    else return out;
  }
  // The views it takes are all of float kind, which is what the border colour depends on.
  static const SampledImage float_kind = [] {
    SampledImage v;
    v.format = format_info(fmt::R8G8B8A8_UNORM);
    return v;
  }();
  const TexelValue border = lanes::border_value(float_kind, s);
  for (int k = 0; k < 4; ++k) out.border[k] = border.u[k];
  out.compare_op = uint8_t(s.compare_op);
  out.filter = s.mag_filter == FilterMode::kLinear ? abi::InlineFilter::kLinear : abi::InlineFilter::kNearest;
  out.mipmap = s.mipmap_mode == MipmapMode::kLinear ? abi::InlineMipmap::kLinear : abi::InlineMipmap::kNearest;
  out.lod_bias = s.lod_bias;
  out.min_lod = s.min_lod;
  out.max_lod = s.max_lod;
  return out;
}

}  // namespace mosaic::raster
