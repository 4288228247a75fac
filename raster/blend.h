// Colour output of one sample to one attachment (Vulkan "Blending", "Logical
// Operations", "Color Write Mask"): blend in float on the decoded destination
// (sRGB in linear space), logic ops on the encoded bits of integer and
// normalized formats, and the write mask as a per-channel bit merge, so masked
// channels keep their exact bits.
#pragma once
#include <cstdint>
#include <cstring>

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
// `src1`: the second source of dual-source blending (Src1 factors), or null (zeros).
void write_color(const ColorTarget& t, const DrawState& s, uint32_t att, const uint32_t src[4], const uint32_t* src1,
                 uint8_t* dst);
// write_color's blending for four samples at once of an RGBA8 (or, `bgra`,
// BGRA8) UNORM attachment with blending on and no Src1 factor: `src[c]` the
// four lanes' channel c, `dst` their texels, replaced by the blended ones.
void blend_unorm8_x4(const DrawState& s, uint32_t att, bool bgra, const float* const src[4], uint32_t dst[4]);
// Whether attachment `att` blends with a Src1 factor (dual-source blending).
bool uses_src1(const BlendAttachment& b);
// encode_texel's UNORM rounding (round half away from zero, exact in double:
// the product of a float and 255 fits in 53 bits), without a libm call.
// Branch-free so that the four channels of a texel vectorize (NaN gives 0).
inline uint8_t encode_unorm8(float x) {
  float c = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
  return uint8_t(int32_t(double(c) * 255.0 + 0.5));
}

// Four lanes (GCC/Clang vector extension), one SSE register: per-lane loops of
// the fragment back end written as vector statements (the auto-vectorizer
// leaves them mostly scalar, and wider generic vectors are split into scalars
// for selects without AVX). Every lane does the same IEEE operations in the
// same order as the scalar formulas (no FMA contraction).
typedef float F4 __attribute__((vector_size(16)));
typedef int32_t I4 __attribute__((vector_size(16)));
typedef double D4 __attribute__((vector_size(32)));

// encode_unorm8 of four lanes' R, G, B, A, packed into RGBA8 (or, `bgra`, BGRA8) texels.
inline I4 encode_unorm8_x4(const F4 ch[4], bool bgra) {
  const F4 zero = F4{} + 0.0f, one = F4{} + 1.0f;
  I4 b[4];
  for (int c = 0; c < 4; ++c) {
    const F4 v = ch[c] > zero ? ch[c] : zero;  // NaN: 0
    const D4 d = __builtin_convertvector(v < one ? v : one, D4) * 255.0 + 0.5;
    b[c] = __builtin_convertvector(d, I4);
  }
  return (bgra ? b[2] | b[0] << 16 : b[0] | b[2] << 16) | b[1] << 8 | b[3] << 24;  // byte order of the block
}

// The formats with an inline conversion; false for the others.
inline bool encode_color_fast(const ColorTarget& t, const uint32_t src[4], uint8_t* dst) {
  float f[4];
  switch (t.fast) {
    case ColorTarget::Fast::RGBA8Unorm:
      std::memcpy(f, src, 16);
      for (int c = 0; c < 4; ++c) dst[c] = encode_unorm8(f[c]);
      return true;
    case ColorTarget::Fast::BGRA8Unorm:
      std::memcpy(f, src, 16);
      dst[0] = encode_unorm8(f[2]);
      dst[1] = encode_unorm8(f[1]);
      dst[2] = encode_unorm8(f[0]);
      dst[3] = encode_unorm8(f[3]);
      return true;
    case ColorTarget::Fast::RGBA32: std::memcpy(dst, src, 16); return true;
    case ColorTarget::Fast::R32: std::memcpy(dst, src, 4); return true;
    case ColorTarget::Fast::None: return false;
  }
  return false;
}
void encode_color_slow(const ColorTarget& t, const uint32_t src[4], uint8_t* block);

// The block `src` encodes to (no blending, logic op or mask).
inline void encode_color(const ColorTarget& t, const uint32_t src[4], uint8_t* block) {
  if (!encode_color_fast(t, src, block)) encode_color_slow(t, src, block);
}

}  // namespace mosaic::raster::detail
