// The 4x4-tiled texel layout that tools/layout_bench measures against the
// engine's linear one: texels of a 4x4 tile are contiguous (row-major inside
// the tile), tiles row-major; Surface::row_pitch is then the bytes of one row
// of tiles. Uncompressed formats only (block 1x1), as the benchmark uses.
#pragma once
#include <cstdint>

#include "raster/surface.h"

namespace mosaic::layout_bench {

constexpr uint32_t kTile = 4;

inline uint8_t* tiled_texel_address(const raster::Surface& s, uint32_t block_bytes, uint32_t, uint32_t, uint32_t x,
                                    uint32_t y, uint32_t z, uint32_t layer, uint32_t sample = 0) {
  const uint64_t in_tile = (y & (kTile - 1)) * kTile + (x & (kTile - 1));
  return s.base + layer * s.layer_pitch + z * s.slice_pitch + (y / kTile) * s.row_pitch +
         ((uint64_t(x / kTile) * kTile * kTile + in_tile) * s.samples + sample) * block_bytes;
}

}  // namespace mosaic::layout_bench
