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
// All 16 texels of the block, out[y * 4 + x]: the values decode_bc_texel
// gives (the same code), with the block's palettes and BC7 header read once.
bool decode_bc_block(const FormatInfo& f, const uint8_t* block, TexelValue out[16]);

// Whether decode_bc_texel decodes format `id` (every BC format).
bool bc_decodable(FormatId id);

// BC6H and BC7 (raster/bc_decode_bptc.cpp), texel t = y * 4 + x of the block.
// BC6H: RGB as float (half-float values; UFLOAT never negative).
// BC7: RGBA 8-bit codes. Reserved modes decode to zeros.
void decode_bc6h_texel(const uint8_t* block, bool is_signed, uint32_t t, float rgb[3]);
void decode_bc7_texel(const uint8_t* block, uint32_t t, uint8_t rgba[4]);
// Texels first .. first + count - 1 of a BC7 block into rgba[0 .. count - 1].
void decode_bc7_texels(const uint8_t* block, uint32_t first, uint32_t count, uint8_t (*rgba)[4]);

}  // namespace mosaic::raster
