// What the back end of one tile works on: the tile rectangle, its buffers and
// the quads coming out of rasterization (tile.cpp, rasterize.cpp, fragment.cpp).
#pragma once
#include "raster/blend.h"
#include "raster/pass.h"

namespace mosaic::raster::detail {

// A 2x2 quad: pixel (x, y) is its top-left; coverage bit p * samples + s for
// pixel p = dy * 2 + dx and sample s.
struct Quad {
  int32_t x, y;
  uint32_t coverage;
};

struct TileCtx {
  PassState* pass;
  WorkerState* w;
  TileBuffers* tb;
  int32_t ox, oy;          // tile origin (pixel)
  int32_t x0, y0, x1, y1;  // pixels of the tile inside the render area (exclusive ends)
  uint32_t samples;
  const ColorTarget* color;  // per attachment
  FormatId depth_fmt;
  uint32_t depth_bytes;
  // shade_quads_fused: whether the edge values of `fit_prim` over its pixels
  // in this tile are below 2^53, and at the tile origin below 2^52 (checked
  // once per primitive and tile).
  const TrianglePrim* fit_prim = nullptr;
  bool fit_all = false, fit_origin = false;

  uint8_t* color_at(uint32_t att, int32_t x, int32_t y, uint32_t s) const {
    return tb->color[att].data() + size_t(y - oy) * tb->color_pitch[att] +
           (size_t(x - ox) * samples + s) * color[att].bytes;
  }
  uint8_t* depth_at(int32_t x, int32_t y, uint32_t s) const {
    return tb->depth.data() + size_t(y - oy) * tb->depth_pitch + (size_t(x - ox) * samples + s) * depth_bytes;
  }
  uint8_t* stencil_at(int32_t x, int32_t y, uint32_t s) const {
    return tb->stencil.data() + size_t(y - oy) * tb->stencil_pitch + size_t(x - ox) * samples + s;
  }
};

// Rasterizes a triangle over the tile: coverage, hierarchical depth, and the
// quads with coverage go to shade_quads in batches of up to kMaxShadeQuads.
void rasterize_triangle(TileCtx& tc, const TrianglePrim& t);
// Early tests, fragment shading, late tests and colour output of up to
// kMaxShadeQuads quads of one triangle (one 8x8 block's worth, so that the
// per-call set-up is shared by several SIMD groups).
inline constexpr uint32_t kMaxShadeQuads = 16;
void shade_quads(TileCtx& tc, const TrianglePrim& t, Quad* quads, uint32_t count);
// fragment_fused.cpp: whether a draw can take a fused fragment routine (its
// conditions; fills c.fused_state), the routine (asked for once per draw),
// and the call that shades a primitive's live quads with it (false: it
// cannot, for a triangle too big for its arithmetic; nothing was done).
bool fused_fragment_state(DrawContext& c, const ColorTarget* targets, FormatId depth_fmt, bool has_stencil);
const abi::FusedFragment* fused_fragment(const DrawContext& c);
// `live` null: all `nlive` quads, any number of them.
bool shade_quads_fused(TileCtx& tc, const TrianglePrim& t, const Quad* quads, const uint32_t* live, uint32_t nlive,
                       const abi::FusedFragment& routine);
// Whether the draw's fused routine, if it compiles, takes the rasterizer's
// quads as they are (no test runs before it, or it runs the depth test
// itself): then rasterize_triangle hands it up to kMaxFusedQuads quads per call.
bool fused_untested(const TileCtx& tc, const TrianglePrim& t);
inline constexpr uint32_t kMaxFusedQuads = 256;
// Recomputes a block's hierarchical depth bounds if stale.
void refresh_block_depth(TileCtx& tc, uint32_t block);

inline const SampleOffset* sample_offsets(uint32_t samples) { return samples == 1 ? &kCenter : kSamples4; }

}  // namespace mosaic::raster::detail
