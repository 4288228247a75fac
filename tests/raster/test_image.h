// An owned image for transfer tests: a Surface over a vector, with padded row
// pitches (so pitch mistakes show) and a sentinel byte pattern outside writes.
#pragma once
#include <cstdint>
#include <random>
#include <vector>

#include "raster/format.h"
#include "raster/surface.h"

namespace mosaic::raster::test {

struct TestImage {
  std::vector<uint8_t> mem;
  Surface s;
  const FormatInfo* f;

  TestImage(FormatId format, uint32_t w, uint32_t h, uint32_t d = 1, uint32_t layers = 1, uint32_t samples = 1,
            uint8_t fill = 0xCD) {
    f = format_info(format);
    const uint32_t bw = (w + f->block_width - 1) / f->block_width, bh = (h + f->block_height - 1) / f->block_height;
    s.format = format;
    s.width = w; s.height = h; s.depth = d; s.layers = layers; s.samples = samples;
    s.row_pitch = uint64_t(bw) * samples * f->block_bytes + 24;  // padding
    s.slice_pitch = s.row_pitch * bh + 8;
    s.layer_pitch = s.slice_pitch * d + 16;
    mem.assign(s.layer_pitch * layers, fill);
    s.base = mem.data();
  }
  uint8_t* at(uint32_t x, uint32_t y, uint32_t z = 0, uint32_t layer = 0, uint32_t sample = 0) {
    return texel_address(s, f->block_bytes, f->block_width, f->block_height, x, y, z, layer, sample);
  }
  // Fills every texel block (all samples, layers) with random bytes.
  void randomize(std::mt19937& rng) {
    const uint32_t bw = (s.width + f->block_width - 1) / f->block_width, bh = (s.height + f->block_height - 1) / f->block_height;
    for (uint32_t l = 0; l < s.layers; ++l)
      for (uint32_t z = 0; z < s.depth; ++z)
        for (uint32_t y = 0; y < bh; ++y)
          for (uint64_t i = 0; i < uint64_t(bw) * s.samples * f->block_bytes; ++i)
            s.base[l * s.layer_pitch + z * s.slice_pitch + y * s.row_pitch + i] = uint8_t(rng());
  }
};

}  // namespace mosaic::raster::test
