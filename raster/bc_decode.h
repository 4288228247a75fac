// Decoding of the BC (S3TC / RGTC / BPTC) block-compressed formats, per the
// Khronos Data Format Specification ("S3TC", "RGTC", "BPTC" chapters).
// Mosaic decodes at sampling time, one texel of one 4x4 block per call: images
// stay in their compressed layout, so copies, host writes through aliased
// memory and views of other formats need no cache to keep coherent, and a
// texel costs a few dozen integer operations (what a cached decoded copy would
// save is small next to filtering).
#pragma once
#include <cstdint>

#include "raster/format.h"

namespace mosaic::raster {

// Texel (x, y), 0..3 each, of the 4x4 block at `block` (8 or 16 bytes) of a
// BC format: RGBA floats, sRGB formats decoded to linear (alpha linear),
// SNORM in [-1, 1], missing components 0 (alpha 1). false for formats it does
// not decode (out: transparent black).
bool decode_bc_texel(const FormatInfo& f, const uint8_t* block, uint32_t x, uint32_t y, TexelValue* out);

// Whether decode_bc_texel decodes format `id` (BC1 to BC5 now; not BC6H, BC7).
bool bc_decodable(FormatId id);

}  // namespace mosaic::raster
