// The state of one render pass inside the Renderer: the tile grid, the bins of
// every worker, per-worker memory, and the draw contexts primitives point at.
#pragma once
#include <atomic>
#include <deque>
#include <memory>
#include <vector>

#include "raster/blend.h"
#include "raster/draw_internal.h"

namespace mosaic::raster::detail {

// Per-worker tile buffers: the attachments' texels of one tile, in their own
// formats ([y][x][sample] blocks), so load/store are copies and every write
// rounds exactly as a write to memory would.
struct TileBuffers {
  std::vector<uint8_t> color[kMaxColorAttachments];
  std::vector<uint8_t> depth, stencil;
  uint32_t color_pitch[kMaxColorAttachments] = {};  // bytes per tile row
  uint32_t depth_pitch = 0, stencil_pitch = 0;
  // Hierarchical depth per 8x8 block: conservative min/max of the stored depth.
  float block_zmin[kBlocksPerTile * kBlocksPerTile];
  float block_zmax[kBlocksPerTile * kBlocksPerTile];
  bool block_dirty[kBlocksPerTile * kBlocksPerTile];   // bounds must be recomputed before use
  uint8_t block_writes[kBlocksPerTile * kBlocksPerTile];  // quads written since the bounds were exact
};

// The fragment stage's SIMD-group arrays, with the pointer tables the ABI
// wants set up once.
struct FragmentScratch {
  static constexpr uint32_t kW = abi::kMaxSimdWidth;
  static constexpr uint32_t kOut = kMaxColorAttachments * 4;
  alignas(64) uint32_t in[kMaxVaryingComponents][kW];
  alignas(64) uint32_t out[kOut + 1][kW];  // the last row takes writes to locations past the attachments
  alignas(64) float fc[4][kW];
  alignas(64) float fdepth[kW];
  alignas(64) uint32_t facing[kW];
  alignas(64) float point_coord[2][kW];  // gl_PointCoord (input slots abi::kSlotPointCoord)
  alignas(64) uint32_t out1[4][kW];      // location 0, Index 1: dual-source blending's second colour
  alignas(64) uint32_t layer[kW];        // gl_Layer, gl_PrimitiveID: the primitive's (abi::kSlotLayer, kSlotPrimitiveId)
  alignas(64) uint32_t primitive_id[kW];
  alignas(64) uint32_t viewport_index[kW];  // gl_ViewportIndex: the primitive's viewport (abi::kSlotViewportIndex)
  // Indexed by the ABI's interface slots: user locations, then built-ins
  // (gl_FragDepth writes fdepth; other built-in inputs read varying 0).
  const uint32_t* in_ptr[abi::kSlotCount];
  uint32_t* out_ptr[abi::kSlotCount];
  FragmentScratch() {
    for (uint32_t c = 0; c < abi::kSlotCount; ++c) {
      in_ptr[c] = in[c < kMaxVaryingComponents ? c : 0];
      out_ptr[c] = out[c < kOut ? c : kOut];
    }
    out_ptr[abi::kSlotFragDepth] = reinterpret_cast<uint32_t*>(fdepth);
    for (uint32_t k = 0; k < 2; ++k) in_ptr[abi::kSlotPointCoord + k] = reinterpret_cast<const uint32_t*>(point_coord[k]);
    for (uint32_t k = 0; k < 4; ++k) out_ptr[abi::kSlotSecondColor + k] = out1[k];
    in_ptr[abi::kSlotLayer] = layer;
    in_ptr[abi::kSlotPrimitiveId] = primitive_id;
    in_ptr[abi::kSlotViewportIndex] = viewport_index;
  }
};

struct WorkerState {
  FragmentScratch frag;
  Arena prims;    // primitives and bin blocks: live until the flush
  Arena scratch;  // per task / per tile scratch
  RenderStats stats;
  std::vector<QueryCounters> queries;  // per query slot of the pass
  TileBuffers tile;
  Arena patch_scratch;  // tessellation: one patch's evaluation outputs, reset per patch
  Tessellation tessellation;  // the tessellator's output, reused
};

struct PassState {
  const RenderTarget* target = nullptr;
  TileGrid grid;
  unsigned workers = 1;
  std::vector<BinList> bins;  // [tile * workers + worker]
  std::vector<std::unique_ptr<WorkerState>> ws;
  std::deque<DrawContext> contexts;
  uint32_t next_task = 0;
  uint32_t flushes = 0;   // flushes done in this pass (later ones load what the earlier stored)
  bool final_flush = false;
  std::atomic<int> status{0};  // first shader error
  // Attachment formats.
  ColorTarget color_targets[kMaxColorAttachments];
  FormatId depth_fmt = 0;
  bool has_stencil = false;
  size_t bin_bytes() const {
    size_t s = 0;
    for (auto& w : ws) s += w->prims.bytes_used();
    return s;
  }
};

// Front end of one task (instance x chunk of a draw), on `worker`.
struct DrawJob {
  const DrawContext* ctx;
  const DrawCall* call;
  uint32_t chunk_positions;
  uint32_t chunks;
  const uint32_t* segment_starts;  // per chunk (primitive restart), or null
  const uint32_t* primitive_bases; // per chunk: primitives of the instance before it (geometry stage), or null
  uint32_t first_task;
};
void run_front_end_task(PassState& pass, const DrawJob& job, uint32_t task, unsigned worker);

// The vertex stage's outputs of one task, SoA: [slot][cap] (geometry inputs).
struct VertexOutputs {
  const uint32_t* var;      // `count` user slots
  uint32_t count;
  const float* pos;         // 4 x cap
  const float* clip;        // kMaxClipDistances x cap, or null (not written)
  const float* point_size;  // cap, or null
  uint32_t cap;
};
// The previous stage's outputs as a later stage's per-vertex inputs (geometry
// and tessellation control stages): each written slot of each of `vertices`
// input vertices gets `width` lanes the caller fills, and `table` is the slot
// table the shader reads (vertex * abi::kSlotCount + slot; unwritten: zeros).
struct StageInputs {
  struct Slot {
    uint32_t slot;
    const uint32_t* soa;  // [vertex] of this slot
  };
  Slot* used;
  uint32_t count;
  uint32_t width;
  uint32_t* lanes;  // [vertex][used slot][lane]
  const uint32_t** table;
  uint32_t* at(uint32_t v, uint32_t j) const { return lanes + (size_t(v) * count + j) * width; }
};
// `table_slots` entries (at least vertices * abi::kSlotCount), width <= abi::kMaxPatchVertices (geometry_stage.cpp).
StageInputs stage_inputs(const VertexOutputs& vo, uint32_t vertices, uint32_t width, uint32_t table_slots, Arena& scratch);
struct AssembledPrim;
// Runs the geometry stage over a task's input primitives (prim_slots:
// kMaxPrimVertices vertex slots each) and clips, sets up and bins the points,
// lines and triangles of its output strips in API order (geometry_stage.cpp).
void run_geometry_stage(PassState& pass, const DrawContext& ctx, const AssembledPrim* prims, const uint32_t* prim_slots,
                        uint32_t prim_count, uint32_t first_primitive, const VertexOutputs& vo, Arena& scratch,
                        BinSink& sink);

// Runs the tessellation stages over a task's patches (patch_slots:
// patch_control_points vertex slots each; PrimitiveId first_patch + p): the
// control stage per patch, the tessellator, the evaluation stage over the
// domain points, then the geometry stage or clip, setup and bin of the
// generated primitives, patch by patch in order (tessellation_stage.cpp).
void run_tessellation_stage(PassState& pass, const DrawContext& ctx, const uint32_t* patch_slots, uint32_t patch_count,
                            uint32_t first_patch, const VertexOutputs& vo, unsigned worker, BinSink& sink);

// Back end of one tile.
void run_tile(PassState& pass, uint32_t tile, unsigned worker);

}  // namespace mosaic::raster::detail
