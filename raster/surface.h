// A plain view of texel memory that the engine reads and writes: one plane of one
// subresource (mip level and array layer range) of an image, or a region of a
// buffer laid out like one. Filled in by the ICD from its image layout.
#pragma once
#include <cstdint>
#include "raster/format.h"

namespace mosaic::raster {

struct Surface {
  uint8_t* base = nullptr;   // texel block (0,0,0) of layer 0, sample 0
  FormatId format = 0;       // plane format (see depth_plane_format)
  uint32_t width = 0, height = 0, depth = 1;  // in texels
  uint32_t layers = 1;
  uint32_t samples = 1;      // samples of a pixel are stored next to each other
  uint64_t row_pitch = 0;    // bytes between rows of blocks
  uint64_t slice_pitch = 0;  // bytes between z slices
  uint64_t layer_pitch = 0;  // bytes between array layers
};

// Address of the texel block that holds texel (x, y, z) of layer `layer`, sample `s`.
inline uint8_t* texel_address(const Surface& s, uint32_t block_bytes, uint32_t bw, uint32_t bh,
                              uint32_t x, uint32_t y, uint32_t z, uint32_t layer, uint32_t sample = 0) {
  if (bw != 1 || bh != 1) x /= bw, y /= bh;  // compressed blocks; the division is rare
  return s.base + layer * s.layer_pitch + z * s.slice_pitch + y * s.row_pitch +
         (uint64_t(x) * s.samples + sample) * block_bytes;
}

struct Offset3 { int32_t x = 0, y = 0, z = 0; };
struct Extent3 { uint32_t width = 0, height = 0, depth = 0; };

}  // namespace mosaic::raster
