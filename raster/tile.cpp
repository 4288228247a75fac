// The back end of one tile, owned by one worker for the whole flush: load the
// attachments' texels per load op, run every binned primitive in API order
// (merging the workers' bin chains by task index), then store per store op
// and resolve. Tiles that nothing touches and nothing must be written to are
// skipped.
#include <algorithm>
#include <cstring>

#include "raster/depth_stencil.h"
#include "raster/tile.h"
#include "raster/transfer.h"

namespace mosaic::raster::detail {
namespace {

Surface tile_surface(uint8_t* base, FormatId f, uint32_t samples, uint32_t pitch) {
  Surface s;
  s.base = base;
  s.format = f;
  s.width = kTileSize;
  s.height = kTileSize;
  s.samples = samples;
  s.row_pitch = pitch;
  s.slice_pitch = s.layer_pitch = uint64_t(pitch) * kTileSize;
  return s;
}

void apply_clear(TileCtx& tc, const ClearPrim& c) {
  int32_t x0 = std::max(c.x0, tc.x0), x1 = std::min(c.x1, tc.x1);
  int32_t y0 = std::max(c.y0, tc.y0), y1 = std::min(c.y1, tc.y1);
  if (x0 >= x1 || y0 >= y1) return;
  if (c.kind == PrimKind::ClearColor) {
    const ColorTarget& ct = tc.color[c.attachment];
    if (!ct.fmt) return;
    uint8_t block[kMaxBlockBytes];
    encode_texel(*ct.fmt, c.value, block);
    for (int32_t y = y0; y < y1; ++y)
      for (int32_t x = x0; x < x1; ++x)
        for (uint32_t s = 0; s < tc.samples; ++s) std::memcpy(tc.color_at(c.attachment, x, y, s), block, ct.bytes);
    return;
  }
  if (c.depth && tc.depth_fmt) {
    uint8_t block[4];
    encode_depth(tc.depth_fmt, c.depth_value, block);
    for (int32_t y = y0; y < y1; ++y)
      for (int32_t x = x0; x < x1; ++x)
        for (uint32_t s = 0; s < tc.samples; ++s) std::memcpy(tc.depth_at(x, y, s), block, tc.depth_bytes);
    for (auto& d : tc.tb->block_dirty) d = true;
  }
  if (c.stencil && !tc.tb->stencil.empty()) {
    for (int32_t y = y0; y < y1; ++y)
      for (int32_t x = x0; x < x1; ++x)
        for (uint32_t s = 0; s < tc.samples; ++s) *tc.stencil_at(x, y, s) = uint8_t(c.stencil_value);
  }
}

// Where drawing can start: after the last entry that leaves every attachment
// of the tile independent of what came before (an opaque primitive covering
// the tile, alone or with the previous entry of its chain), unless an entry
// before it must run for its other effects.
struct SkipPoint {
  bool valid = false;
  unsigned chain = 0;
  uint32_t task = 0;      // entries of other chains with a smaller task are skipped
  uint32_t ordinal = 0;   // ... and the first `ordinal` entries of `chain`
};

SkipPoint find_skip_point(const BinList* lists, unsigned nw) {
  SkipPoint sp;
  uint32_t cover_task = 0, cover_ord = 0;  // the covering (flagged) entry
  uint32_t first_must_task[64], first_must_ord[64];
  for (unsigned k = 0; k < nw; ++k) {
    first_must_task[k] = first_must_ord[k] = UINT32_MAX;
    uint32_t o = 0, prev_task = 0;  // the previous entry's task
    for (const BinBlock* b = lists[k].head; b; b = b->next)
      for (uint32_t i = 0; i < b->count; prev_task = b->entries[i].task, ++i, ++o) {
        const BinEntry& e = b->entries[i];
        if ((e.flags & kMustRun) && first_must_ord[k] == UINT32_MAX) {
          first_must_task[k] = e.task;
          first_must_ord[k] = o;
        }
        if (!(e.flags & (kCoversTile | kCoversTileWithPrevious))) continue;
        if (sp.valid && e.task < cover_task) continue;  // tasks grow along a chain; chains hold distinct tasks
        sp.valid = true;
        sp.chain = k;
        cover_task = e.task;
        cover_ord = o;
        // The first entry drawn: this one, or the previous one of its chain
        // (which may belong to an earlier task of the same draw).
        const bool with_previous = !(e.flags & kCoversTile) && o > 0;
        sp.ordinal = with_previous ? o - 1 : o;
        sp.task = with_previous ? prev_task : e.task;
      }
  }
  if (!sp.valid) return sp;
  for (unsigned k = 0; k < nw; ++k) {
    const bool before = k == sp.chain ? first_must_ord[k] < cover_ord : first_must_task[k] < cover_task;
    if (before) sp.valid = false;
  }
  return sp;
}

}  // namespace

void run_tile(PassState& pass, uint32_t tile, unsigned worker) {
  WorkerState& w = *pass.ws[worker];
  const RenderTarget& rt = *pass.target;
  const TileGrid& g = pass.grid;
  // Layered rendering: tiles are numbered layer-major.
  const uint32_t grid_tiles = g.cols * g.rows, layer_index = tile / grid_tiles;
  const uint32_t bin_tile = tile;
  tile %= grid_tiles;
  TileCtx tc;
  tc.pass = &pass;
  tc.w = &w;
  tc.tb = &w.tile;
  tc.ox = g.x0 + int32_t(tile % g.cols) * kTileSize;
  tc.oy = g.y0 + int32_t(tile / g.cols) * kTileSize;
  tc.x0 = std::max(tc.ox, g.area_x0);
  tc.y0 = std::max(tc.oy, g.area_y0);
  tc.x1 = std::min(tc.ox + kTileSize, g.area_x1);
  tc.y1 = std::min(tc.oy + kTileSize, g.area_y1);
  tc.samples = rt.samples;
  tc.color = pass.color_targets;
  tc.depth_fmt = pass.depth_fmt;
  tc.depth_bytes = pass.depth_fmt == fmt::D16_UNORM ? 2 : 4;
  if (tc.x0 >= tc.x1 || tc.y0 >= tc.y1) return;

  const BinList* lists = &pass.bins[size_t(bin_tile) * pass.workers];
  bool any = false;
  for (unsigned k = 0; k < pass.workers; ++k) any |= lists[k].head != nullptr;
  const unsigned nw = std::min(pass.workers, 64u);
  const SkipPoint skip = any ? find_skip_point(lists, nw) : SkipPoint{};
  bool first = pass.flushes == 0;
  bool must_write = false;  // work even without primitives: clears to store, resolves
  for (uint32_t a = 0; a < rt.color_count; ++a) {
    const Attachment& at = rt.color[a];
    if (!at.surface.base) continue;
    must_write |= first && at.load == LoadOp::Clear && (at.store == StoreOp::Store || !pass.final_flush);
    must_write |= pass.final_flush && at.resolve.base;
  }
  for (const Attachment* at : {&rt.depth, &rt.stencil})
    if (at->surface.base) {
      must_write |= first && at->load == LoadOp::Clear && (at->store == StoreOp::Store || !pass.final_flush);
      must_write |= pass.final_flush && at->resolve.base;
    }
  if (!any && !must_write) {
    w.stats.tiles_skipped++;
    return;
  }
  w.stats.tiles_touched++;

  const uint32_t layer = rt.layer + layer_index;
  const Offset3 tile_off{tc.x0 - tc.ox, tc.y0 - tc.oy, 0}, fb_off{tc.x0, tc.y0, 0};
  const Extent3 ext{uint32_t(tc.x1 - tc.x0), uint32_t(tc.y1 - tc.y0), 1};
  TileBuffers& tb = w.tile;

  // Load (a later flush of the same pass reloads what the earlier one stored).
  auto load = [&](const Attachment& at, uint8_t* buf, uint32_t pitch, auto clear) {
    if (skip.valid) return;  // every texel of the tile is drawn over
    LoadOp op = first ? at.load : LoadOp::Load;
    Surface ts = tile_surface(buf, at.surface.format, rt.samples, pitch);
    if (op == LoadOp::Load) {
      copy_texels(at.surface, fb_off, layer, ts, tile_off, 0, ext, 1);
      w.stats.tile_loads++;
    } else if (op == LoadOp::Clear) clear(ts);
    else {
      // DontCare: undefined for the application, but zeros rather than the worker's
      // previous tile, so the image does not depend on the thread count.
      uint8_t zero[32] = {};
      fill_texels(ts, tile_off, ext, 0, 1, zero);
    }
  };
  for (uint32_t a = 0; a < rt.color_count; ++a) {
    const Attachment& at = rt.color[a];
    if (!at.surface.base || !pass.color_targets[a].fmt) continue;
    load(at, tb.color[a].data(), tb.color_pitch[a], [&](const Surface& ts) {
      uint8_t block[kMaxBlockBytes];
      encode_texel(*pass.color_targets[a].fmt, at.clear, block);
      fill_texels(ts, tile_off, ext, 0, 1, block);
    });
  }
  if (rt.depth.surface.base) {
    load(rt.depth, tb.depth.data(), tb.depth_pitch, [&](const Surface& ts) {
      uint8_t block[4];
      encode_depth(pass.depth_fmt, rt.clear_depth, block);
      fill_texels(ts, tile_off, ext, 0, 1, block);
    });
    for (auto& d : tb.block_dirty) d = true;
  }
  if (rt.stencil.surface.base) {
    load(rt.stencil, tb.stencil.data(), tb.stencil_pitch, [&](const Surface& ts) {
      uint8_t block = uint8_t(rt.clear_stencil);
      fill_texels(ts, tile_off, ext, 0, 1, &block);
    });
  }

  // Every primitive in API order: merge the workers' chains (each sorted by task).
  struct Cursor { const BinBlock* b; uint32_t i; };
  Cursor cur[64];
  uint32_t taken[64] = {};  // entries taken from each chain
  for (unsigned k = 0; k < nw; ++k) cur[k] = Cursor{lists[k].head, 0};
  for (;;) {
    unsigned best = nw;
    uint32_t best_task = 0;
    for (unsigned k = 0; k < nw; ++k) {
      if (!cur[k].b) continue;
      uint32_t t = cur[k].b->entries[cur[k].i].task;
      if (best == nw || t < best_task) { best = k; best_task = t; }
    }
    if (best == nw) break;
    Cursor& c = cur[best];
    const void* prim = c.b->entries[c.i].prim;
    if (++c.i == c.b->count) c = Cursor{c.b->next, 0};
    if (skip.valid && (best == skip.chain ? taken[best] < skip.ordinal : best_task < skip.task)) {
      ++taken[best];
      w.stats.prims_overwritten++;
      continue;
    }
    ++taken[best];
    PrimKind kind = *static_cast<const PrimKind*>(prim);
    if (kind == PrimKind::Triangle) rasterize_triangle(tc, *static_cast<const TrianglePrim*>(prim));
    else apply_clear(tc, *static_cast<const ClearPrim*>(prim));
  }

  // Store (DontCare stores nothing, except between flushes of one pass, where
  // the next flush needs the contents back) and resolve.
  auto store = [&](const Attachment& at, uint8_t* buf, uint32_t pitch) {
    if (at.store == StoreOp::DontCare && pass.final_flush) return;
    Surface ts = tile_surface(buf, at.surface.format, rt.samples, pitch);
    copy_texels(ts, tile_off, 0, at.surface, fb_off, layer, ext, 1);
    w.stats.tile_stores++;
  };
  for (uint32_t a = 0; a < rt.color_count; ++a) {
    const Attachment& at = rt.color[a];
    if (!at.surface.base || !pass.color_targets[a].fmt) continue;
    store(at, tb.color[a].data(), tb.color_pitch[a]);
    if (pass.final_flush && at.resolve.base) {
      Surface ts = tile_surface(tb.color[a].data(), at.surface.format, rt.samples, tb.color_pitch[a]);
      if (rt.samples > 1) resolve(ts, tile_off, 0, at.resolve, fb_off, layer, ext, 1);
      else copy_texels(ts, tile_off, 0, at.resolve, fb_off, layer, ext, 1);
    }
  }
  auto store_ds = [&](const Attachment& at, uint8_t* buf, uint32_t pitch) {
    store(at, buf, pitch);
    if (pass.final_flush && at.resolve.base) {
      // Depth/stencil resolve: sample 0 (VK_RESOLVE_MODE_SAMPLE_ZERO_BIT).
      uint32_t bytes = pitch / (kTileSize * rt.samples);
      for (int32_t y = tc.y0; y < tc.y1; ++y)
        for (int32_t x = tc.x0; x < tc.x1; ++x) {
          const uint8_t* src = buf + size_t(y - tc.oy) * pitch + size_t(x - tc.ox) * rt.samples * bytes;
          uint8_t* dst = texel_address(at.resolve, bytes, 1, 1, uint32_t(x), uint32_t(y), 0, layer);
          std::memcpy(dst, src, bytes);
        }
    }
  };
  if (rt.depth.surface.base) store_ds(rt.depth, tb.depth.data(), tb.depth_pitch);
  if (rt.stencil.surface.base) store_ds(rt.stencil, tb.stencil.data(), tb.stencil_pitch);
}

}  // namespace mosaic::raster::detail
