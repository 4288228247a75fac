// The views and samplers the JIT's inline sampler takes (abi::InlineImage,
// abi::InlineSampler): exactly the cases where sample_group's result depends
// on nothing but the coordinates, level 0's texels and the filter and
// address modes, so the generated code can repeat its formulas
// (sampler_lanes.h: texel_space, linear_texels, linear_sum) per lane.
#include <cstddef>
#include <type_traits>

#include "raster/format_ids.h"
#include "raster/sampler.h"
#include "raster/srgb.h"

namespace mosaic::raster {

// The descriptor's handle is the struct's address; the generated code reads the first member.
static_assert(std::is_standard_layout_v<SampledImage> && offsetof(SampledImage, inline_image) == 0);
static_assert(std::is_standard_layout_v<SamplerState> && offsetof(SamplerState, inline_sampler) == 0);

abi::InlineImage inline_image(const SampledImage& img) {
  abi::InlineImage out;
  if (!img.format || img.view_type != ViewType::k2D || img.levels != 1 || img.depth) return out;
  abi::InlineTexels t;
  switch (img.format->id) {
    case fmt::R8G8B8A8_UNORM: t = abi::InlineTexels::kRgba8; break;
    case fmt::B8G8R8A8_UNORM: t = abi::InlineTexels::kBgra8; break;
    case fmt::R8G8B8A8_SRGB: t = abi::InlineTexels::kRgba8Srgb; break;
    case fmt::B8G8R8A8_SRGB: t = abi::InlineTexels::kBgra8Srgb; break;
    default: return out;
  }
  for (uint32_t k = 0; k < 4; ++k) {
    const Swizzle sw = img.swizzle[k];
    if (sw != Swizzle::kIdentity && uint32_t(sw) != uint32_t(Swizzle::kR) + k) return out;
  }
  // Level 0 addressed with 32-bit offsets, and texel coordinates below 2^24
  // (the generated code's floor is exact there).
  const Surface& sf = img.level[0];
  if (!sf.base || sf.samples != 1 || sf.width == 0 || sf.height == 0 || sf.width > (1u << 24) ||
      sf.height > (1u << 24) || sf.row_pitch * sf.height > 0x7fffffffu)
    return out;
  out.texels = t;
  out.size[0] = int32_t(sf.width);
  out.size[1] = int32_t(sf.height);
  out.pow2 = uint8_t(((sf.width & (sf.width - 1)) == 0 ? 1u : 0u) | ((sf.height & (sf.height - 1)) == 0 ? 2u : 0u));
  out.row_pitch = int32_t(sf.row_pitch);
  out.base = sf.base;
  out.srgb = srgb8_decode_table();
  return out;
}

abi::InlineSampler inline_sampler(const SamplerState& s) {
  abi::InlineSampler out;
  // With one filter for both and no anisotropy, lambda changes nothing on a one-level view.
  if (s.unnormalized || s.mag_filter != s.min_filter || s.max_anisotropy > 1.0f) return out;
  for (int k = 0; k < 2; ++k) {
    if (s.address[k] == AddressMode::kRepeat) out.address[k] = abi::InlineAddress::kRepeat;
    else if (s.address[k] == AddressMode::kClampToEdge) out.address[k] = abi::InlineAddress::kClampToEdge;
    else return out;
  }
  out.filter = s.mag_filter == FilterMode::kLinear ? abi::InlineFilter::kLinear : abi::InlineFilter::kNearest;
  return out;
}

}  // namespace mosaic::raster
