// Colour output of one sample to one attachment (Vulkan "Blending", "Logical
// Operations", "Color Write Mask"): blend in float on the decoded destination
// (sRGB in linear space), logic ops on the encoded bits of integer and
// normalized formats, and the write mask as a per-channel bit merge, so masked
// channels keep their exact bits.
#pragma once
#include <cstdint>

#include "raster/draw.h"

namespace mosaic::raster::detail {

inline constexpr uint32_t kMaxBlockBytes = 16;

struct ColorTarget {
  const FormatInfo* fmt = nullptr;
  uint32_t bytes = 0;
  uint8_t channel_bits[4][kMaxBlockBytes] = {};  // R, G, B, A: which bits of the block hold the channel
  bool normalized = false;                        // UNORM/SNORM (logic ops apply, blend clamps)
  bool snorm = false;
  bool logic_op_ok = false;                       // integer or normalized, not sRGB
  // Formats with an inline conversion (bit-identical to decode_texel/encode_texel).
  enum class Fast : uint8_t { None, RGBA8Unorm, BGRA8Unorm, RGBA32, R32 } fast = Fast::None;
};
void init_color_target(ColorTarget& t, const FormatInfo* f);

// Writes `src` (the shader's four output words for this attachment) into the
// sample's block `dst` with blending/logic op and the write mask of `att`.
void write_color(const ColorTarget& t, const DrawState& s, uint32_t att, const uint32_t src[4], uint8_t* dst);
// The block `src` encodes to (no blending, logic op or mask).
void encode_color(const ColorTarget& t, const uint32_t src[4], uint8_t* block);

}  // namespace mosaic::raster::detail
