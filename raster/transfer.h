// Transfer operations of the engine: copies, clears, blits and resolves over
// Surfaces. The ICD validates nothing twice: it passes regions as the application
// gave them (already clipped to the spec's valid usage) and these functions do
// the texel work.
#pragma once
#include "raster/surface.h"

namespace mosaic::raster {

// Copies texel blocks between surfaces whose formats have the same block size
// (the Vulkan "size-compatible" rule). Offsets and extent are in texels and are
// multiples of the block size, except that the extent may end at the image edge.
// Copies every sample.
void copy_texels(const Surface& src, Offset3 src_offset, uint32_t src_layer,
                 const Surface& dst, Offset3 dst_offset, uint32_t dst_layer,
                 Extent3 extent, uint32_t layer_count);

// Fills a box of every sample with one encoded texel block value.
void fill_texels(const Surface& dst, Offset3 offset, Extent3 extent,
                 uint32_t base_layer, uint32_t layer_count, const void* block);

enum class Filter : uint8_t { Nearest, Linear };

// vkCmdBlitImage for one region and one layer pair: src box [s0, s1) to dst box
// [d0, d1), either box may be flipped (s1 < s0). Converts formats through
// TexelValue (float for float-kind formats; integer formats copy integers,
// clamped to the destination's range). Nearest between identical formats moves
// the bits unchanged. Linear on an integer source falls back to Nearest.
// Depth/stencil planes blit with Nearest only. Single-sample, uncompressed surfaces.
// For 3D images use the z of the boxes; for arrays call once per layer pair.
void blit(const Surface& src, const Offset3 src_box[2], uint32_t src_layer,
          const Surface& dst, const Offset3 dst_box[2], uint32_t dst_layer, Filter filter);

// Resolves a multisampled colour surface into a single-sampled one (average for
// float formats, sample 0 for integer formats).
void resolve(const Surface& src, Offset3 src_offset, uint32_t src_layer,
             const Surface& dst, Offset3 dst_offset, uint32_t dst_layer,
             Extent3 extent, uint32_t layer_count);

}  // namespace mosaic::raster
