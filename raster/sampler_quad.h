// The sampler's 4-lane path (raster/README.md, "the sampler"): the common cases
// of texturing — 2D and 2D-array views of RGBA8/BGRA8 UNORM/SRGB, RGBA32F,
// BC1-BC5 and BC7, and depth (D16, X8_D24, D32F, with or without depth
// compare), normalized coordinates, every address mode with the standard or
// custom border colours, any filter, mip mode, LOD source, offsets and
// anisotropy — four lanes per call in F4 vectors, through the same formula
// templates as sample_lane (sampler_lanes.h), so the results are
// bit-identical. Everything else, and any block of lanes it declines, goes
// through sample_lane.
#pragma once
#include <cstdint>

#include "raster/blend.h"  // F4, I4
#include "raster/sampler.h"

namespace mosaic::raster {

// Four lanes' requests (SampleRequest's fields, one lane per element) with
// the one LOD and probe axis they share.
struct QuadRequest {
  detail::F4 coord[3];  // s, t, array layer
  detail::I4 offset[2];
  detail::F4 dref;
  float lod = 0.0f;
  uint32_t probes = 1;
  float axis[3] = {0, 0, 0};
};

class QuadSampler {
 public:
  // Per call: whether (img, s) with these abi::ImageOperands flags is a case
  // the 4-lane path takes.
  bool init(const SampledImage& img, const SamplerState& s, uint32_t flags);
  // Samples the lanes set in `active` (bit i: element i of q, result lane
  // `lane + i`). False (nothing written) when the block is not one it takes:
  // coordinates too large for its integer arithmetic, or a level whose
  // layout it does not address (multisampled, rows past 2^31 bytes); the
  // caller then samples them one by one.
  bool sample(const QuadRequest& q, uint32_t active, uint32_t* const result[4], uint32_t lane);

  enum class Texels : uint8_t { kRgba8, kBgra8, kRgba8Srgb, kBgra8Srgb, kRgba32f, kBc, kD16, kD24, kD32 };

  // Decoded BC blocks (a block's palettes and header are read once, and
  // neighbouring lanes, quads and calls mostly share blocks): the last
  // kEntries blocks, replaced in turn, one cache per thread kept across
  // calls. The key is the block's address and format, and an entry counts
  // only while the block's bytes are still those it was decoded from
  // (decoding is a function of format and bytes), so an image rewritten or
  // freed since then is never answered from the cache.
  struct BlockCache {
    static constexpr uint32_t kEntries = 8;
    const uint8_t* tag[kEntries] = {};
    const FormatInfo* format[kEntries] = {};
    uint64_t bytes[kEntries][2] = {};
    uint32_t last = 0, next = 0;
    TexelValue texel[kEntries][16];
    const TexelValue* block(const FormatInfo& f, const uint8_t* p);
  };

 private:
  template <Texels kT>
  bool sample_as(const QuadRequest& q, uint32_t active, uint32_t* const result[4], uint32_t lane);

  const SampledImage* img_ = nullptr;
  const SamplerState* s_ = nullptr;
  Texels texels_ = Texels::kRgba8;
  bool identity_swizzle_ = false;
  bool border_ = false;   // an address mode is CLAMP_TO_BORDER
  bool compare_ = false;  // depth compare (Dref) per texel
  TexelValue border_value_;
  BlockCache* cache_ = nullptr;  // this thread's, for BC formats
};

}  // namespace mosaic::raster
