// The sampler's 4-lane path (raster/README.md, "the sampler"): the common case
// of texturing — 2D and 2D-array views of RGBA8/BGRA8 UNORM/SRGB and RGBA32F,
// normalized coordinates, REPEAT / MIRRORED_REPEAT / CLAMP_TO_EDGE, any filter,
// mip mode, LOD source, offsets and anisotropy, no depth compare — four lanes
// per call in F4 vectors, through the same formula templates as sample_lane
// (sampler_lanes.h), so the results are bit-identical. Everything else, and
// any block of lanes it declines, goes through sample_lane.
#pragma once
#include <cstdint>

#include "raster/sampler.h"

namespace mosaic::raster {

class QuadSampler {
 public:
  // Per call: whether (img, s) with these abi::ImageOperands flags is a case
  // the 4-lane path takes.
  bool init(const SampledImage& img, const SamplerState& s, uint32_t flags);
  // Samples the lanes set in `active` (bit i: r[i], result lane `lane + i`).
  // False (nothing written) when the block is not one it takes: lanes with
  // different LODs or probe axes, coordinates too large for its integer
  // arithmetic, or a level whose layout it does not address (multisampled,
  // rows past 2^31 bytes); the caller then samples them one by one.
  bool sample(const SampleRequest* r, uint32_t active, uint32_t* const result[4], uint32_t lane) const;

  enum class Texels : uint8_t { kRgba8, kBgra8, kRgba8Srgb, kBgra8Srgb, kRgba32f };

 private:
  template <Texels kT>
  bool sample_as(const SampleRequest* r, uint32_t active, uint32_t* const result[4], uint32_t lane) const;

  const SampledImage* img_ = nullptr;
  const SamplerState* s_ = nullptr;
  Texels texels_ = Texels::kRgba8;
  bool identity_swizzle_ = false;
};

}  // namespace mosaic::raster
