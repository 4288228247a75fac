// The front end of one task (one instance x one chunk of ~1000 primitives):
// primitive assembly, the post-transform cache (each unique vertex of the chunk
// is fetched and shaded once), vertex shading in SIMD groups, then clip, setup
// and binning of every primitive. Runs on any worker; writes only that
// worker's bins and arenas.
#include <algorithm>
#include <cstring>

#include "raster/assembly.h"
#include "raster/pass.h"

namespace mosaic::raster::detail {
namespace {

const uint32_t kZeroLanes[abi::kMaxSimdWidth] = {};

// Open-addressing map from vertex id to cache slot, sized per chunk.
struct VertexCache {
  uint32_t* keys;
  uint32_t* slots;
  uint8_t* used;
  uint32_t mask;
  uint32_t lookup_or_add(uint32_t id, uint32_t& count, uint32_t* ids) {
    uint32_t h = (id * 0x9E3779B1u) & mask;
    for (;;) {
      if (!used[h]) {
        used[h] = 1;
        keys[h] = id;
        ids[count] = id;
        return slots[h] = count++;
      }
      if (keys[h] == id) return slots[h];
      h = (h + 1) & mask;
    }
  }
};

// Cull distances (spec "Clipping"): a primitive is discarded when all its
// vertices have a negative distance for the same plane. NaN is not negative.
bool culled_by_distance(const float* cull_soa, uint32_t cap, const uint32_t* slots, uint32_t n) {
  for (uint32_t k = 0; k < kMaxClipDistances; ++k) {
    const float* d = cull_soa + size_t(k) * cap;
    bool all = true;
    for (uint32_t i = 0; i < n && all; ++i) all = d[slots[i]] < 0.0f;
    if (all) return true;
  }
  return false;
}

// Topologies whose primitives (without a geometry stage) are triangles.
bool makes_triangles(Topology t) {
  return t == Topology::TriangleList || t == Topology::TriangleStrip || t == Topology::TriangleFan ||
         t == Topology::TriangleListWithAdjacency || t == Topology::TriangleStripWithAdjacency;
}

}  // namespace

void run_front_end_task(PassState& pass, const DrawJob& job, uint32_t task, unsigned worker) {
  WorkerState& w = *pass.ws[worker];
  const DrawContext& ctx = *job.ctx;
  const DrawState& s = ctx.state;
  const DrawCall& c = *job.call;
  Arena& scratch = w.scratch;
  scratch.reset();

  uint32_t instance = task / job.chunks, chunk = task % job.chunks;
  uint32_t p0 = chunk * job.chunk_positions, p1 = std::min(c.count, p0 + job.chunk_positions);
  bool indexed = c.index_buffer != nullptr;
  bool restart = indexed && s.primitive_restart;
  uint32_t seg = job.segment_starts ? job.segment_starts[chunk] : 0;

  // 1. Assembly and the post-transform cache.
  uint32_t max_prims = p1 - p0;
  // Positions a chunk's primitives reference: from 7 before p0 (a triangle
  // strip with adjacency's b - 2) to one after p1 (its b + 6).
  uint32_t max_verts = (p1 - p0) + 8;
  auto* prims = scratch.alloc_array<AssembledPrim>(max_prims);
  auto* prim_slots = scratch.alloc_array<uint32_t>(size_t(max_prims) * kMaxPrimVertices);
  uint32_t prim_count = 0;
  uint32_t table = 16;
  while (table < max_verts * 2) table <<= 1;
  VertexCache cache{scratch.alloc_array<uint32_t>(table), scratch.alloc_array<uint32_t>(table),
                    scratch.alloc_array<uint8_t>(table), table - 1};
  std::memset(cache.used, 0, table);
  uint32_t* ids = scratch.alloc_array<uint32_t>(max_verts + abi::kMaxSimdWidth);
  uint32_t vcount = 0;
  // Patches: consecutive runs of patch_control_points positions (chunks hold
  // whole patches; a last incomplete patch is dropped).
  const bool tess = s.tessellation.control.run_simd_group != nullptr;
  const uint32_t patch_n = std::max(s.tessellation.patch_control_points, 1u);
  uint32_t* patch_slots = nullptr;
  if (tess) {
    prim_count = (p1 - p0) / patch_n;
    patch_slots = scratch.alloc_array<uint32_t>(size_t(prim_count) * patch_n);
    for (uint32_t k = 0; k < prim_count * patch_n; ++k) {
      uint32_t id = indexed ? read_index(c, p0 + k) : c.first + p0 + k;
      patch_slots[k] = cache.lookup_or_add(id, vcount, ids);
    }
  } else {
    const bool main_only = !s.geometry.entry.run_simd_group;
    assemble(s.topology, s.provoking_vertex_last, c, restart, seg, p0, p1, [&](const AssembledPrim& p) {
      uint32_t* slots = prim_slots + size_t(prim_count) * kMaxPrimVertices;
      for (uint32_t i = 0; i < p.count; ++i) {
        uint32_t id = indexed ? read_index(c, p.pos[i]) : c.first + p.pos[i];
        slots[i] = cache.lookup_or_add(id, vcount, ids);
      }
      prims[prim_count++] = main_only && p.count > 3 ? main_primitive(p, slots) : p;
    });
  }
  if (prim_count == 0) return;

  // 2. Vertex fetch and shading, SIMD group by SIMD group, into SoA arrays.
  const uint32_t W = std::clamp<uint32_t>(s.vertex.simd_width, 1, abi::kMaxSimdWidth);
  uint32_t cap = (vcount + W - 1) / W * W;
  uint32_t in_comp = 0;
  for (uint32_t a = 0; a < s.attribute_count; ++a) in_comp = std::max(in_comp, (s.attributes[a].location + 1) * 4);
  in_comp = std::min<uint32_t>(in_comp, kMaxVaryingComponents);
  // With a geometry or tessellation stage the vertex outputs are its inputs, not the varyings.
  const bool geometry = s.geometry.entry.run_simd_group != nullptr;
  const bool next_stage = geometry || tess;
  uint32_t vc = next_stage ? std::min(s.interface.vertex_output_count, kMaxVaryingComponents) : ctx.varying_count;
  uint32_t* out_soa = scratch.alloc_array<uint32_t>(size_t(vc) * cap);
  float* pos_soa = scratch.alloc_array<float>(size_t(4) * cap);
  uint32_t* vid = scratch.alloc_array<uint32_t>(cap);
  uint32_t* sink_lanes = scratch.alloc_array<uint32_t>(abi::kMaxSimdWidth);
  std::memset(out_soa, 0, size_t(vc) * cap * 4);
  // gl_ClipDistance outputs, when written; unwritten elements stay 0 (inside).
  const bool clipd = next_stage ? s.interface.vertex_writes_clip_distance : s.interface.writes_clip_distance;
  float* clip_soa = clipd ? scratch.alloc_array<float>(size_t(kMaxClipDistances) * cap) : nullptr;
  if (clipd) std::memset(clip_soa, 0, size_t(kMaxClipDistances) * cap * 4);
  // gl_CullDistance outputs, when written; unwritten elements stay 0 (kept).
  // With a geometry stage its outputs would decide: not carried yet.
  const bool culld = !next_stage && s.interface.writes_cull_distance;
  float* cull_soa = culld ? scratch.alloc_array<float>(size_t(kMaxClipDistances) * cap) : nullptr;
  if (culld) std::memset(cull_soa, 0, size_t(kMaxClipDistances) * cap * 4);
  // gl_PointSize, when written: of point primitives (and polygon-mode points),
  // or as the next stage's gl_in[].gl_PointSize (else every point has size 1).
  const bool psized = next_stage ? s.interface.vertex_writes_point_size
                                 : s.interface.writes_point_size &&
                                       (s.topology == Topology::PointList || s.polygon_mode == PolygonMode::Point);
  float* psize_soa = psized ? scratch.alloc_array<float>(cap) : nullptr;
  if (psized) std::fill(psize_soa, psize_soa + cap, 1.0f);
  // gl_Layer of the vertex stage (shaderOutputLayer), when it is the last
  // pre-rasterization stage: each primitive takes its provoking vertex's.
  const bool layered = !geometry && s.interface.writes_layer;
  uint32_t* layer_soa = layered ? scratch.alloc_array<uint32_t>(cap) : nullptr;
  if (layered) std::memset(layer_soa, 0, size_t(cap) * 4);
  // gl_ViewportIndex of the vertex stage (shaderOutputViewportIndex), when it
  // is the last pre-rasterization stage: the provoking vertex's again.
  const bool viewported = !next_stage && s.interface.writes_viewport_index;
  uint32_t* viewport_soa = viewported ? scratch.alloc_array<uint32_t>(cap) : nullptr;
  if (viewported) std::memset(viewport_soa, 0, size_t(cap) * 4);
  std::memset(pos_soa, 0, size_t(4) * cap * 4);
  for (uint32_t i = 0; i < cap; ++i) {
    uint32_t id = i < vcount ? ids[i] : ids[0];
    ids[i] = id;
    vid[i] = indexed ? uint32_t(int64_t(id) + c.vertex_offset) : id;
  }

  // The ABI's interface slots: user locations, then gl_Position and the other
  // built-in outputs (compiler/shader_abi.h).
  // The slots the stage does not use point at constant lanes, set once; the
  // group loop moves only the used ones: output slot out_list[j] of group g
  // is out_base[j] + g.
  const uint32_t* group_in[abi::kSlotCount];
  uint32_t* group_out[abi::kSlotCount];
  for (uint32_t k = 0; k < abi::kSlotCount; ++k) {
    group_in[k] = kZeroLanes;
    group_out[k] = sink_lanes;
  }
  uint32_t out_list[abi::kSlotCount];
  uint32_t* out_base[abi::kSlotCount];
  uint32_t out_count = 0;
  auto add_out = [&](uint32_t slot, void* base) {
    out_list[out_count] = slot;
    out_base[out_count++] = static_cast<uint32_t*>(base);
  };
  for (uint32_t k = 0; k < vc; ++k) add_out(k, out_soa + size_t(k) * cap);
  for (uint32_t k = 0; k < 4; ++k) add_out(abi::kSlotPosition + k, pos_soa + size_t(k) * cap);
  for (uint32_t k = 0; clipd && k < kMaxClipDistances; ++k) add_out(abi::kSlotClipDistance + k, clip_soa + size_t(k) * cap);
  for (uint32_t k = 0; culld && k < kMaxClipDistances; ++k) add_out(abi::kSlotCullDistance + k, cull_soa + size_t(k) * cap);
  if (psized) add_out(abi::kSlotPointSize, psize_soa);
  if (layered) add_out(abi::kSlotLayer, layer_soa);
  if (viewported) add_out(abi::kSlotViewportIndex, viewport_soa);
  const abi::FusedVertex* fused = ctx.fused_vertex_possible ? fused_vertex(ctx) : nullptr;
  if (fused) {
    // Attributes straight into the shader's input rows, the rest zero.
    uint32_t* rows = scratch.alloc_array<uint32_t>(size_t(in_comp) * abi::kMaxSimdWidth);
    std::memset(rows, 0, size_t(in_comp) * abi::kMaxSimdWidth * 4);
    for (uint32_t k = 0; k < in_comp; ++k) group_in[k] = rows + size_t(k) * abi::kMaxSimdWidth;
    const VertexGroups vg{vid, vcount, cap, W, group_in, rows, group_out, out_list, out_base, out_count};
    if (int r = run_vertices_fused(*fused, ctx, c, instance, vg); r != 0) {
      int expected = 0;
      pass.status.compare_exchange_strong(expected, r);
    }
    w.stats.vertices_fused += vcount;
  } else {
    uint32_t* in_soa = scratch.alloc_array<uint32_t>(size_t(in_comp) * cap);
    uint32_t* iid = scratch.alloc_array<uint32_t>(cap);
    for (uint32_t i = 0; i < cap; ++i) iid[i] = c.first_instance + instance;
    uint32_t* in_ptr[kMaxVaryingComponents];
    for (uint32_t k = 0; k < in_comp; ++k) in_ptr[k] = in_soa + size_t(k) * cap;
    std::memset(in_soa, 0, size_t(in_comp) * cap * 4);
    fetch_vertices(s, c, vid, instance, vcount, in_ptr, in_comp);
    for (uint32_t g = 0; g < cap; g += W) {
      for (uint32_t k = 0; k < in_comp; ++k) group_in[k] = in_ptr[k] + g;
      for (uint32_t j = 0; j < out_count; ++j) group_out[out_list[j]] = out_base[j] + g;
      abi::SimdGroup grp;
      grp.lane_count = W;
      uint32_t live = std::min(W, vcount - std::min(vcount, g));
      grp.exec_mask = live >= 32 ? 0xffffffffu : (1u << live) - 1;
      grp.vertex_index = vid + g;
      grp.instance_index = iid + g;
      grp.base_vertex = indexed ? uint32_t(c.vertex_offset) : c.first;
      grp.base_instance = c.first_instance;
      grp.draw_index = c.draw_index;
      grp.view_index = s.view_index;
      grp.inputs = group_in;
      grp.outputs = group_out;
      if (s.vertex.run_simd_group) {
        int r = s.vertex.run_simd_group(s.vertex.stage, s.resources, &grp);
        if (r != 0) {
          int expected = 0;
          pass.status.compare_exchange_strong(expected, r);
        }
      }
    }
  }
  w.stats.vertices_shaded += vcount;
  QueryCounters* qc = s.query_slot != kNoQuerySlot ? &w.queries[s.query_slot] : nullptr;
  if (qc) {
    uint32_t positions = p1 - p0;
    if (restart) {
      uint32_t rv = restart_value(c.index_size);
      for (uint32_t k = p0; k < p1; ++k) positions -= read_index(c, k) == rv;
    }
    qc->ia_vertices += positions;
    qc->ia_primitives += prim_count;
    qc->vs_invocations += vcount;
    if (!s.rasterizer_discard && !next_stage) qc->clip_invocations += prim_count;
  }
  BinSink sink{&pass.grid, pass.bins.data(), pass.workers, worker, job.first_task + task, &w.prims, &w.stats, qc};
  if (tess) {
    const VertexOutputs vo{out_soa, vc, pos_soa, clip_soa, psize_soa, cap};
    run_tessellation_stage(pass, ctx, patch_slots, prim_count, p0 / patch_n, vo, worker, sink);
    return;
  }
  if (geometry) {
    const VertexOutputs vo{out_soa, vc, pos_soa, clip_soa, psize_soa, cap};
    const uint32_t first_primitive = job.primitive_bases ? job.primitive_bases[chunk] : 0;
    run_geometry_stage(pass, ctx, prims, prim_slots, prim_count, first_primitive, vo, scratch, sink);
    return;
  }
  if (s.rasterizer_discard) return;

  // Transpose to per-vertex records for clipping and setup.
  float* pos = scratch.alloc_array<float>(size_t(vcount) * 4);
  uint32_t* var = scratch.alloc_array<uint32_t>(size_t(vcount) * (vc ? vc : 1));
  float* clip = clipd ? scratch.alloc_array<float>(size_t(vcount) * kMaxClipDistances) : nullptr;
  for (uint32_t i = 0; i < vcount; ++i) {
    for (int k = 0; k < 4; ++k) pos[i * 4 + k] = pos_soa[size_t(k) * cap + i];
    for (uint32_t k = 0; k < vc; ++k) var[size_t(i) * vc + k] = out_soa[size_t(k) * cap + i];
    if (clipd)
      for (uint32_t k = 0; k < kMaxClipDistances; ++k) clip[i * kMaxClipDistances + k] = clip_soa[size_t(k) * cap + i];
  }
  auto clip_of = [&](uint32_t slot) -> const float* { return clip ? clip + size_t(slot) * kMaxClipDistances : nullptr; };
  // Triangles in one viewport without clip distances: projection and snapping once per vertex.
  ProjectedVertex* projected = nullptr;
  if (!clipd && !viewported && makes_triangles(s.topology) && s.polygon_mode == PolygonMode::Fill) {
    projected = scratch.alloc_array<ProjectedVertex>(vcount);
    project_vertices(ctx, ctx.viewports[0].vp, pos, var, vc, vcount, projected);
  }

  // 3. Clip, set up and bin, in API order.
  const uint32_t first_primitive = job.primitive_bases ? job.primitive_bases[chunk] : 0;
  for (uint32_t p = 0; p < prim_count; ++p) {
    const AssembledPrim& ap = prims[p];
    const uint32_t* sl = prim_slots + p * kMaxPrimVertices;
    sink.set_primitive(layered ? layer_soa[sl[ap.provoking]] : 0, first_primitive + p);
    if (viewported) sink.set_viewport(ctx, viewport_soa[sl[ap.provoking]]);
    if (culld && culled_by_distance(cull_soa, cap, sl, ap.count)) {
      w.stats.primitives_in++;
      w.stats.primitives_culled++;
      continue;
    }
    if (ap.count == 3) {
      if (projected) {  // most triangles: straight to setup, without a PrimInput
        const ProjectedVertex* pv[3] = {projected + sl[0], projected + sl[1], projected + sl[2]};
        if (process_projected_triangle(ctx, pv, var + size_t(sl[ap.provoking]) * vc, sink)) continue;
      }
      PrimInput in;
      for (int i = 0; i < 3; ++i) {
        in.pos[i] = pos + sl[i] * 4;
        in.var[i] = var + size_t(sl[i]) * vc;
        in.clip[i] = clip_of(sl[i]);
        if (psized) in.point_size[i] = psize_soa[sl[i]];
        if (projected) in.projected[i] = projected + sl[i];
      }
      in.provoking = ap.provoking;
      process_triangle(ctx, in, sink);
    } else if (ap.count == 2) {
      const float* lp[2] = {pos + sl[0] * 4, pos + sl[1] * 4};
      const uint32_t* lv[2] = {var + size_t(sl[0]) * vc, var + size_t(sl[1]) * vc};
      const float* lc[2] = {clip_of(sl[0]), clip_of(sl[1])};
      process_line(ctx, lp, lv, lc, ap.provoking, sink);
    } else {
      process_point(ctx, pos + sl[0] * 4, var + size_t(sl[0]) * vc, clip_of(sl[0]), psized ? psize_soa[sl[0]] : 1.0f,
                    sink);
    }
  }
}

}  // namespace mosaic::raster::detail
