// The Renderer: one pass at a time. draw() runs the front end at once (tasks
// of one instance x one chunk on the pool, binning into per-worker bins);
// end() runs the back end over all tiles. When the bins outgrow their budget
// the pass is flushed early and continues, later flushes loading what the
// earlier ones stored.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "raster/assembly.h"
#include "raster/format_ids.h"
#include "raster/pass.h"
#include "raster/tile.h"

namespace mosaic::raster {

using namespace detail;

namespace {
// Patches per front-end task: each may make thousands of primitives.
constexpr uint32_t kPatchesPerChunk = 8;
constexpr uint32_t kBigChunkPrimitives = 4096;  // per chunk of big draws (Renderer::draw)
}  // namespace

void RenderStats::add(const RenderStats& o) {
  primitives_in += o.primitives_in;
  primitives_culled += o.primitives_culled;
  primitives_clipped += o.primitives_clipped;
  tiles_touched += o.tiles_touched;
  tiles_skipped += o.tiles_skipped;
  quads_rasterized += o.quads_rasterized;
  quads_early_killed += o.quads_early_killed;
  quads_shaded += o.quads_shaded;
  quads_fused += o.quads_fused;
  blocks_depth_rejected += o.blocks_depth_rejected;
  vertices_shaded += o.vertices_shaded;
  vertices_fused += o.vertices_fused;
  tile_loads += o.tile_loads;
  tile_stores += o.tile_stores;
  prims_overwritten += o.prims_overwritten;
  front_end_ms += o.front_end_ms;
  back_end_ms += o.back_end_ms;
}

void QueryCounters::add(const QueryCounters& o) {
  samples_passed += o.samples_passed;
  ia_vertices += o.ia_vertices;
  ia_primitives += o.ia_primitives;
  vs_invocations += o.vs_invocations;
  clip_invocations += o.clip_invocations;
  clip_primitives += o.clip_primitives;
  fs_invocations += o.fs_invocations;
  gs_invocations += o.gs_invocations;
  gs_primitives += o.gs_primitives;
  tcs_patches += o.tcs_patches;
  tes_invocations += o.tes_invocations;
}

struct Renderer::Impl {
  ThreadPool& pool;
  PassState pass;
  RenderStats stats;
  std::vector<QueryCounters> queries;  // per slot, summed over the workers at end()
  bool active = false;
  size_t bin_budget = size_t(64) << 20;
  uint32_t prims_per_chunk = 1024;
  explicit Impl(ThreadPool& p) : pool(p) {}
  void read_settings() {  // per pass, so a long-lived Renderer follows the environment
    const char* e = std::getenv("MOSAIC_BIN_BUDGET_MB");
    bin_budget = e ? size_t(std::max(1, std::atoi(e))) << 20 : size_t(64) << 20;
  }
  void flush(bool final_flush);
  void setup_context(DrawContext& ctx, const DrawState& s);
};

namespace {
double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Renderer::Renderer(ThreadPool& pool) : impl_(new Impl(pool)) {}
Renderer::~Renderer() { delete impl_; }
const RenderStats& Renderer::stats() const { return impl_->stats; }
int Renderer::status() const { return impl_->pass.status.load(); }
QueryCounters Renderer::query_counters(uint32_t slot) const {
  return slot < impl_->queries.size() ? impl_->queries[slot] : QueryCounters{};
}

void Renderer::begin(const RenderTarget& target) {
  Impl& m = *impl_;
  PassState& p = m.pass;
  m.stats = RenderStats{};
  m.read_settings();
  m.active = true;
  p.target = &target;
  p.workers = m.pool.size();
  while (p.ws.size() < p.workers) p.ws.push_back(std::make_unique<WorkerState>());
  for (auto& w : p.ws) {
    w->prims.reset();
    w->stats = RenderStats{};
    w->queries.clear();
  }
  m.queries.clear();
  p.contexts.clear();
  p.next_task = 0;
  p.flushes = 0;
  p.final_flush = false;
  p.status.store(0);
  TileGrid& g = p.grid;
  g.area_x0 = std::max(0, target.area_x);
  g.area_y0 = std::max(0, target.area_y);
  g.area_x1 = int32_t(std::min<int64_t>(int64_t(target.area_x) + target.area_width, 1 << 16));
  g.area_y1 = int32_t(std::min<int64_t>(int64_t(target.area_y) + target.area_height, 1 << 16));
  // Attachments bound the area too.
  auto bound = [&](const Attachment& a) {
    if (!a.surface.base) return;
    g.area_x1 = std::min<int32_t>(g.area_x1, int32_t(a.surface.width));
    g.area_y1 = std::min<int32_t>(g.area_y1, int32_t(a.surface.height));
  };
  for (uint32_t i = 0; i < target.color_count && i < kMaxColorAttachments; ++i) bound(target.color[i]);
  bound(target.depth);
  bound(target.stencil);
  if (g.area_x1 < g.area_x0) g.area_x1 = g.area_x0;
  if (g.area_y1 < g.area_y0) g.area_y1 = g.area_y0;
  g.x0 = g.area_x0 & ~(kTileSize - 1);
  g.y0 = g.area_y0 & ~(kTileSize - 1);
  g.cols = uint32_t((g.area_x1 - g.x0 + kTileSize - 1) / kTileSize);
  g.rows = uint32_t((g.area_y1 - g.y0 + kTileSize - 1) / kTileSize);
  g.layers = std::max(1u, target.layer_count);
  p.bins.assign(size_t(g.cols) * g.rows * g.layers * p.workers, BinList{});

  const uint32_t S = std::max(1u, target.samples);
  for (uint32_t a = 0; a < kMaxColorAttachments; ++a) {
    const FormatInfo* f = a < target.color_count && target.color[a].surface.base ? format_info(target.color[a].surface.format) : nullptr;
    init_color_target(p.color_targets[a], f);
  }
  p.depth_fmt = target.depth.surface.base ? target.depth.surface.format : 0;
  for (auto& w : p.ws) {
    TileBuffers& tb = w->tile;
    for (uint32_t a = 0; a < kMaxColorAttachments; ++a) {
      tb.color_pitch[a] = kTileSize * S * p.color_targets[a].bytes;
      tb.color[a].resize(size_t(tb.color_pitch[a]) * kTileSize);
    }
    tb.depth_pitch = p.depth_fmt ? kTileSize * S * (p.depth_fmt == fmt::D16_UNORM ? 2 : 4) : 0;
    tb.depth.resize(size_t(tb.depth_pitch) * kTileSize);
    tb.stencil_pitch = target.stencil.surface.base ? kTileSize * S : 0;
    tb.stencil.resize(size_t(tb.stencil_pitch) * kTileSize);
  }
}

void Renderer::Impl::setup_context(DrawContext& c, const DrawState& s) {
  const RenderTarget& rt = *pass.target;
  c.state = s;
  if (s.depth_clip_follows_clamp) c.state.depth_clip = !s.depth_clamp;
  c.samples = std::max(1u, rt.samples);
  const TileGrid& g = pass.grid;
  // Per viewport: fragments only inside its scissor, itself, the render area
  // and the attachments; depth clamped to its range with depth clamping.
  c.viewport_count = std::clamp(std::min(s.viewport_count, s.scissor_count), 1u, kMaxViewports);
  auto clampi = [](double v) { return int32_t(std::clamp(v, -1e9, 1e9)); };
  for (uint32_t i = 0; i < c.viewport_count; ++i) {
    ViewportContext& v = c.viewports[i];
    const Viewport& vp = s.viewports[i];
    const Rect& sc = s.scissors[i];
    v.vp = vp;
    double vx0 = std::min(double(vp.x), double(vp.x) + vp.width), vx1 = std::max(double(vp.x), double(vp.x) + vp.width);
    double vy0 = std::min(double(vp.y), double(vp.y) + vp.height), vy1 = std::max(double(vp.y), double(vp.y) + vp.height);
    v.clip_x0 = std::max({g.area_x0, sc.x, clampi(std::floor(vx0))});
    v.clip_y0 = std::max({g.area_y0, sc.y, clampi(std::floor(vy0))});
    v.clip_x1 = int32_t(std::min<int64_t>({g.area_x1, int64_t(sc.x) + sc.width, clampi(std::ceil(vx1))}));
    v.clip_y1 = int32_t(std::min<int64_t>({g.area_y1, int64_t(sc.y) + sc.height, clampi(std::ceil(vy1))}));
    v.depth_min = s.depth_clamp ? std::min(vp.min_depth, vp.max_depth) : 0.0f;
    v.depth_max = s.depth_clamp ? std::max(vp.min_depth, vp.max_depth) : 1.0f;
  }
  const ShaderInterface& in = s.interface;
  c.varying_count = std::min<uint32_t>(in.varying_count, kMaxVaryingComponents);
  c.has_fragment_shader = s.fragment.run_simd_group != nullptr;
  bool any_color = false;
  for (uint32_t a = 0; a < kMaxColorAttachments; ++a) {
    c.color_write[a] = c.has_fragment_shader && pass.color_targets[a].fmt && (in.color_outputs >> a & 1) ? s.blend[a].write_mask & 0xf : 0;
    any_color |= c.color_write[a] != 0;
  }
  bool has_depth = pass.depth_fmt != 0, has_stencil = rt.stencil.surface.base != nullptr;
  c.depth_test = s.depth_test && has_depth;
  c.depth_write = c.depth_test && s.depth_write;
  c.stencil_test = s.stencil_test && has_stencil;
  bool kills = in.fragment_discards || in.fragment_writes_depth || s.alpha_to_coverage;
  c.run_fragment_shader = c.has_fragment_shader &&
                          (any_color || in.fragment_has_side_effects || (kills && (c.depth_write || c.stencil_test)));
  c.early_tests = in.early_fragment_tests || !c.run_fragment_shader ||
                  (!in.fragment_discards && !in.fragment_writes_depth && !in.fragment_has_side_effects && !s.alpha_to_coverage);
  auto keeps = [](const StencilFace& f) { return f.fail == StencilOp::Keep && f.depth_fail == StencilOp::Keep; };
  c.opaque = c.run_fragment_shader && !in.fragment_discards && !s.alpha_to_coverage && !s.logic_op_enable &&
             !s.depth_bounds_test && !has_stencil && (s.sample_mask & ((1u << c.samples) - 1)) == (1u << c.samples) - 1 &&
             (!has_depth || (c.depth_write && s.depth_compare == CompareOp::Always));
  for (uint32_t a = 0; a < kMaxColorAttachments; ++a)
    if (pass.color_targets[a].fmt) c.opaque &= c.color_write[a] == 0xf && !s.blend[a].enable;
  c.must_run = s.query_slot != kNoQuerySlot || in.fragment_has_side_effects;
  c.hiz_reject_ok = c.depth_test && c.early_tests && !(in.fragment_writes_depth && !in.early_fragment_tests) &&
                    (!c.stencil_test || (keeps(s.front) && keeps(s.back)));
  c.depth_float = pass.depth_fmt == fmt::D32_SFLOAT;
  c.depth_r = pass.depth_fmt == fmt::D16_UNORM ? 1.0f / 65536.0f : 1.0f / 16777216.0f;
  c.fused_possible = fused_fragment_state(c, pass.color_targets, pass.depth_fmt, has_stencil);
  c.fused_vertex_possible = fused_vertex_state(c);
  // The fragment stage and its routine compile while the front end runs the vertex stage.
  if (c.fused_possible && s.fragment.prepare_fused_fragment) s.fragment.prepare_fused_fragment(s.fragment.stage, &c.fused_state);
}

void Renderer::draw(const DrawState& state, const DrawCall& call) {
  Impl& m = *impl_;
  PassState& p = m.pass;
  if (!m.active || call.count == 0 || call.instance_count == 0) return;
  // Patches only and always with tessellation (anything else: invalid usage,
  // nothing drawn). Adjacency topologies without a geometry stage draw their
  // main primitives (raster/front_end.cpp).
  const bool tess = state.tessellation.control.run_simd_group && state.tessellation.evaluation.run_simd_group;
  if (tess != (state.topology == Topology::PatchList)) return;
  if (tess && (state.tessellation.patch_control_points == 0 || state.tessellation.patch_control_points > abi::kMaxPatchVertices ||
               state.tessellation.output_vertices == 0 || state.tessellation.output_vertices > abi::kMaxPatchVertices))
    return;
  double t0 = now_ms();
  if (state.query_slot != kNoQuerySlot)  // workers index their counters without checks
    for (auto& w : p.ws)
      if (w->queries.size() <= state.query_slot) w->queries.resize(size_t(state.query_slot) + 1);
  DrawContext& ctx = p.contexts.emplace_back();
  m.setup_context(ctx, state);
  bool empty_clip = true;  // no viewport has a pixel to draw
  for (uint32_t i = 0; i < ctx.viewport_count; ++i) {
    const ViewportContext& v = ctx.viewports[i];
    empty_clip &= v.clip_x0 >= v.clip_x1 || v.clip_y0 >= v.clip_y1;
  }
  if (empty_clip && !state.rasterizer_discard) ctx.state.rasterizer_discard = true;  // vertex side effects still run

  DrawJob job;
  job.ctx = &ctx;
  job.call = &call;
  // A patch makes up to thousands of primitives: a few patches per task.
  // Draws of at least 64 big chunks take big ones: a vertex a chunk shares
  // with its neighbours is shaded once per chunk, and bigger chunks share
  // fewer (a 708-cell-wide grid: 0.67 vertices shaded per triangle instead of
  // 1.0). Smaller draws keep small chunks to spread over the workers. The
  // choice depends on the draw alone, not on the thread count.
  const uint64_t ppp = positions_per_primitive(state.topology);
  const uint32_t prims_per_chunk =
      uint64_t(call.count) >= 64 * kBigChunkPrimitives * ppp ? kBigChunkPrimitives : m.prims_per_chunk;
  job.chunk_positions = tess ? kPatchesPerChunk * state.tessellation.patch_control_points
                             : prims_per_chunk * uint32_t(ppp);
  job.chunks = (call.count + job.chunk_positions - 1) / job.chunk_positions;
  std::vector<uint32_t> seg;
  if (call.index_buffer && state.primitive_restart) {
    // Where the restart segment of each chunk's first position begins.
    seg.resize(job.chunks);
    uint32_t rv = restart_value(call.index_size), cur = 0;
    for (uint32_t k = 0; k < call.count; ++k) {
      if (k % job.chunk_positions == 0) seg[k / job.chunk_positions] = cur;
      if (read_index(call, k) == rv) cur = k + 1;
    }
    job.segment_starts = seg.data();
  } else {
    job.segment_starts = nullptr;
  }
  std::vector<uint32_t> bases;
  if ((state.geometry.entry.run_simd_group || state.interface.reads_primitive_id) && !tess) {
    // gl_PrimitiveIDIn (and without a geometry stage the fragment stage's
    // gl_PrimitiveID) counts the instance's primitives from 0, across chunks and restarts.
    bases.resize(job.chunks);
    bool restart = call.index_buffer && state.primitive_restart;
    uint32_t n = 0;
    for (uint32_t ch = 0; ch < job.chunks; ++ch) {
      bases[ch] = n;
      uint32_t p0 = ch * job.chunk_positions, p1 = std::min(call.count, p0 + job.chunk_positions);
      assemble(state.topology, false, call, restart, job.segment_starts ? job.segment_starts[ch] : 0, p0, p1,
               [&](const AssembledPrim&) { ++n; });
    }
    job.primitive_bases = bases.data();
  } else {
    job.primitive_bases = nullptr;
  }
  uint64_t tasks = uint64_t(job.chunks) * call.instance_count;
  job.first_task = p.next_task;
  // Batches of tasks, so the bin budget is checked as the draw goes.
  uint64_t batch = std::max<uint64_t>(16, uint64_t(p.workers) * 4);
  for (uint64_t b0 = 0; b0 < tasks; b0 += batch) {
    uint64_t n = std::min(batch, tasks - b0);
    job.first_task = p.next_task - uint32_t(b0);
    m.pool.parallel_for(n, [&](uint64_t i, unsigned worker) { run_front_end_task(p, job, uint32_t(b0 + i), worker); });
    p.next_task += uint32_t(n);
    if (p.bin_bytes() > m.bin_budget) {
      m.stats.front_end_ms += now_ms() - t0;
      m.flush(false);
      t0 = now_ms();
    }
  }
  m.stats.front_end_ms += now_ms() - t0;
}

namespace {
// Bins a clear over every tile its rectangle (within the render area) touches,
// in each of its layers.
void bin_clear(PassState& p, const ClearPrim& proto, const Rect& rect, uint32_t base_layer, uint32_t layer_count) {
  auto* c = p.ws[0]->prims.alloc_array<ClearPrim>(1);
  *c = proto;
  c->x0 = rect.x;
  c->y0 = rect.y;
  c->x1 = int32_t(std::min<int64_t>(int64_t(rect.x) + rect.width, INT32_MAX));
  c->y1 = int32_t(std::min<int64_t>(int64_t(rect.y) + rect.height, INT32_MAX));
  const TileGrid& g = p.grid;
  BinSink sink{&g, p.bins.data(), p.workers, 0, p.next_task++, &p.ws[0]->prims, &p.ws[0]->stats, nullptr};
  int32_t x0 = std::max(c->x0, g.area_x0), x1 = std::min(c->x1, g.area_x1);
  int32_t y0 = std::max(c->y0, g.area_y0), y1 = std::min(c->y1, g.area_y1);
  if (x0 >= x1 || y0 >= y1) return;
  for (uint32_t l = base_layer; l < g.layers && l - base_layer < layer_count; ++l) {
    sink.set_primitive(l, 0);
    for (int32_t ty = (y0 - g.y0) >> kTileShift; ty <= (y1 - 1 - g.y0) >> kTileShift; ++ty)
      for (int32_t tx = (x0 - g.x0) >> kTileShift; tx <= (x1 - 1 - g.x0) >> kTileShift; ++tx)
        sink.append(uint32_t(ty) * g.cols + uint32_t(tx), c);
  }
}
}  // namespace

void Renderer::clear_color(uint32_t attachment, const TexelValue& value, const Rect& rect, uint32_t base_layer,
                           uint32_t layer_count) {
  Impl& m = *impl_;
  if (!m.active || attachment >= kMaxColorAttachments) return;
  ClearPrim c{};
  c.kind = PrimKind::ClearColor;
  c.attachment = attachment;
  c.value = value;
  bin_clear(m.pass, c, rect, base_layer, layer_count);
}

void Renderer::clear_depth_stencil(bool depth, float depth_value, bool stencil, uint32_t stencil_value, const Rect& rect,
                                   uint32_t base_layer, uint32_t layer_count) {
  Impl& m = *impl_;
  if (!m.active || (!depth && !stencil)) return;
  ClearPrim c{};
  c.kind = PrimKind::ClearDepthStencil;
  c.depth = depth;
  c.stencil = stencil;
  c.depth_value = depth_value;
  c.stencil_value = stencil_value;
  bin_clear(m.pass, c, rect, base_layer, layer_count);
}

void Renderer::Impl::flush(bool final_flush) {
  double t0 = now_ms();
  pass.final_flush = final_flush;
  uint32_t tiles = pass.grid.cols * pass.grid.rows * pass.grid.layers;
  pool.parallel_for(tiles, [&](uint64_t i, unsigned worker) { run_tile(pass, uint32_t(i), worker); });
  for (auto& w : pass.ws) w->prims.reset();
  pass.bins.assign(pass.bins.size(), BinList{});
  pass.flushes++;
  stats.back_end_ms += now_ms() - t0;
}

void Renderer::end() {
  Impl& m = *impl_;
  if (!m.active) return;
  m.flush(true);
  for (auto& w : m.pass.ws) {
    m.stats.add(w->stats);
    if (m.queries.size() < w->queries.size()) m.queries.resize(w->queries.size());
    for (size_t i = 0; i < w->queries.size(); ++i) m.queries[i].add(w->queries[i]);
  }
  // MOSAIC_STATS printing is the ICD's, once per queue submission.
  m.pass.contexts.clear();
  m.active = false;
}

}  // namespace mosaic::raster
