// The geometry stage of a front-end task: one SIMD lane per input primitive x
// invocation (primitive-major, so lanes are in API order), inputs gathered
// from the vertex stage's SoA outputs into per-vertex slot tables, vertices
// collected by EmitVertex into abi::GeometryOutput, then each lane's strips
// assembled (strip winding and provoking vertex as the strip topologies) and
// sent through the same clip / setup / bin path as vertex-stage primitives.
#include <algorithm>
#include <cstring>

#include "raster/assembly.h"
#include "raster/pass.h"

namespace mosaic::raster::detail {
namespace {

Topology strip_topology(GeometryStrip s) {
  return s == GeometryStrip::Points ? Topology::PointList
         : s == GeometryStrip::LineStrip ? Topology::LineStrip : Topology::TriangleStrip;
}

}  // namespace

StageInputs stage_inputs(const VertexOutputs& vo, uint32_t vertices, uint32_t width, uint32_t table_slots, Arena& scratch) {
  static const uint32_t kZeros[abi::kMaxSimdWidth > abi::kMaxPatchVertices ? abi::kMaxSimdWidth : abi::kMaxPatchVertices] = {};
  StageInputs in;
  in.used = scratch.alloc_array<StageInputs::Slot>(vo.count + 4 + 1 + kMaxClipDistances);
  in.count = 0;
  for (uint32_t k = 0; k < vo.count; ++k) in.used[in.count++] = {k, vo.var + size_t(k) * vo.cap};
  for (uint32_t k = 0; k < 4; ++k)
    in.used[in.count++] = {abi::kSlotPosition + k, reinterpret_cast<const uint32_t*>(vo.pos + size_t(k) * vo.cap)};
  if (vo.point_size) in.used[in.count++] = {abi::kSlotPointSize, reinterpret_cast<const uint32_t*>(vo.point_size)};
  if (vo.clip)
    for (uint32_t k = 0; k < kMaxClipDistances; ++k)
      in.used[in.count++] = {abi::kSlotClipDistance + k, reinterpret_cast<const uint32_t*>(vo.clip + size_t(k) * vo.cap)};
  in.width = width;
  in.lanes = scratch.alloc_array<uint32_t>(size_t(vertices) * in.count * width);
  in.table = scratch.alloc_array<const uint32_t*>(table_slots);
  for (uint32_t k = 0; k < table_slots; ++k) in.table[k] = kZeros;
  for (uint32_t v = 0; v < vertices; ++v)
    for (uint32_t j = 0; j < in.count; ++j) in.table[v * abi::kSlotCount + in.used[j].slot] = in.at(v, j);
  return in;
}

void run_geometry_stage(PassState& pass, const DrawContext& ctx, const AssembledPrim* prims, const uint32_t* prim_slots,
                        uint32_t prim_count, uint32_t first_primitive, const VertexOutputs& vo, Arena& scratch,
                        BinSink& sink) {
  const DrawState& s = ctx.state;
  const GeometryState& gs = s.geometry;
  const uint32_t W = std::clamp<uint32_t>(gs.entry.simd_width, 1, abi::kMaxSimdWidth);
  const uint32_t nv = std::min(gs.input_vertices, abi::kMaxGeometryInputVertices);
  const uint32_t inv = std::max(gs.invocations, 1u);
  const uint32_t maxv = std::max(gs.max_vertices, 1u);

  // Inputs: slot tables per vertex, pointing at gathered lanes (zeros elsewhere).
  const StageInputs in = stage_inputs(vo, nv, W, abi::kGeometryInputSlots, scratch);

  // Outputs: a lane array per slot; EmitVertex copies the declared user
  // slots (GeometryState::output_mask), the position, the clip distances, the
  // point size, gl_Layer and gl_PrimitiveID into the lane's vertex list, so its
  // size follows maxGeometryTotalOutputComponents.
  uint32_t* gout = scratch.alloc_array<uint32_t>(size_t(abi::kSlotCount) * W);
  std::memset(gout, 0, size_t(abi::kSlotCount) * W * 4);  // outputs a shader leaves unwritten read 0
  auto** out_tab = scratch.alloc_array<uint32_t*>(abi::kSlotCount);
  for (uint32_t k = 0; k < abi::kSlotCount; ++k) out_tab[k] = gout + size_t(k) * W;
  const uint32_t vc = ctx.varying_count;
  const bool clipd = s.interface.writes_clip_distance;
  const bool psized = s.interface.writes_point_size;
  uint32_t* capture = scratch.alloc_array<uint32_t>(vc + 4 + kMaxClipDistances + 4);
  uint32_t user = 0;
  for (uint32_t k = 0; k < vc; ++k)
    if (gs.output_mask[k / 32] >> (k % 32) & 1u) capture[user++] = k;
  uint32_t rec = user;
  const uint32_t pos_at = rec;
  for (uint32_t k = 0; k < 4; ++k) capture[rec++] = abi::kSlotPosition + k;
  const uint32_t clip_at = rec;
  for (uint32_t k = 0; clipd && k < kMaxClipDistances; ++k) capture[rec++] = abi::kSlotClipDistance + k;
  const uint32_t psize_at = rec;
  if (psized) capture[rec++] = abi::kSlotPointSize;
  // gl_Layer, gl_PrimitiveID and gl_ViewportIndex per vertex; a primitive takes its provoking vertex's.
  const uint32_t ids_at = rec;
  capture[rec++] = abi::kSlotLayer;
  capture[rec++] = abi::kSlotPrimitiveId;
  capture[rec++] = abi::kSlotViewportIndex;
  // Declared slots 0 .. vc-1 all: the records hold the varyings as clip.cpp
  // reads them. Else each vertex is spread into vc words (zeros between) in a
  // ring of three, enough for the strips' primitives (vertices v-2 .. v).
  const bool dense = user == vc;
  uint32_t* ring = dense ? nullptr : scratch.alloc_array<uint32_t>(size_t(3) * vc);
  abi::GeometryOutput go;
  go.max_vertices = maxv;
  go.slot_count = rec;
  go.slots = capture;
  go.vertices = scratch.alloc_array<uint32_t>(size_t(W) * maxv * rec);
  go.strip_start = scratch.alloc_array<uint8_t>(size_t(W) * maxv);
  uint32_t prim_id[abi::kMaxSimdWidth], inv_id[abi::kMaxSimdWidth];

  const Topology topo = strip_topology(gs.output);
  QueryCounters* qc = sink.query;
  const uint64_t lanes_total = uint64_t(prim_count) * inv;
  for (uint64_t g0 = 0; g0 < lanes_total; g0 += W) {
    const uint32_t n = uint32_t(std::min<uint64_t>(W, lanes_total - g0));
    for (uint32_t l = 0; l < n; ++l) {
      const uint32_t p = uint32_t((g0 + l) / inv);
      prim_id[l] = first_primitive + p;
      inv_id[l] = uint32_t((g0 + l) % inv);
      for (uint32_t v = 0; v < nv; ++v) {
        // Fewer vertices than the shader declares (a mismatched topology) read vertex 0.
        const uint32_t vx = prim_slots[size_t(p) * kMaxPrimVertices + (v < prims[p].count ? v : 0)];
        for (uint32_t j = 0; j < in.count; ++j) in.at(v, j)[l] = in.used[j].soa[vx];
      }
    }
    for (uint32_t l = n; l < W; ++l) prim_id[l] = inv_id[l] = 0;
    std::memset(go.count, 0, sizeof(go.count));
    std::memset(go.cut, 0, sizeof(go.cut));
    abi::SimdGroup grp;
    grp.lane_count = W;
    grp.exec_mask = n >= 32 ? ~0u : (1u << n) - 1;
    grp.inputs = in.table;
    grp.outputs = out_tab;
    grp.primitive_id = prim_id;
    grp.invocation_id = inv_id;
    grp.geometry = &go;
    grp.view_index = s.view_index;
    int r = gs.entry.run_simd_group(gs.entry.stage, s.resources, &grp);
    if (r != 0) {
      int expected = 0;
      pass.status.compare_exchange_strong(expected, r);
    }
    if (qc) qc->gs_invocations += n;
    // Each lane's strips, lane by lane: API order.
    for (uint32_t l = 0; l < n; ++l) {
      const uint32_t* verts = go.vertices + size_t(l) * maxv * rec;
      const uint8_t* starts = go.strip_start + size_t(l) * maxv;
      auto pos_of = [&](uint32_t v) { return reinterpret_cast<const float*>(verts + size_t(v) * rec + pos_at); };
      auto var_of = [&](uint32_t v) { return dense ? verts + size_t(v) * rec : ring + size_t(v % 3) * vc; };
      auto clip_of = [&](uint32_t v) { return clipd ? reinterpret_cast<const float*>(verts + size_t(v) * rec + clip_at) : nullptr; };
      auto psize_of = [&](uint32_t v) {
        float f = 1.0f;
        if (psized) std::memcpy(&f, verts + size_t(v) * rec + psize_at, 4);
        return f;
      };
      uint32_t seg = 0;
      for (uint32_t v = 0; v < go.count[l]; ++v) {
        if (starts[v]) seg = v;
        if (!dense) {
          uint32_t* e = ring + size_t(v % 3) * vc;
          std::memset(e, 0, size_t(vc) * 4);
          for (uint32_t j = 0; j < user; ++j) e[capture[j]] = verts[size_t(v) * rec + j];
        }
        AssembledPrim ap{};
        if (!primitive_at(topo, s.provoking_vertex_last, v, seg, ap)) continue;
        if (qc) qc->gs_primitives += 1;
        if (s.rasterizer_discard) continue;
        if (qc) qc->clip_invocations += 1;
        const uint32_t* ids = verts + size_t(ap.pos[ap.provoking]) * rec + ids_at;
        sink.set_primitive(s.interface.writes_layer ? ids[0] : 0, s.interface.writes_primitive_id ? ids[1] : 0);
        sink.set_viewport(ctx, s.interface.writes_viewport_index ? ids[2] : 0);
        if (ap.count == 3) {
          PrimInput pi;
          for (int i = 0; i < 3; ++i) {
            pi.pos[i] = pos_of(ap.pos[i]);
            pi.var[i] = var_of(ap.pos[i]);
            pi.clip[i] = clip_of(ap.pos[i]);
          }
          pi.provoking = ap.provoking;
          if (psized)
            for (int i = 0; i < 3; ++i) pi.point_size[i] = psize_of(ap.pos[i]);
          process_triangle(ctx, pi, sink);
        } else if (ap.count == 2) {
          const float* lp[2] = {pos_of(ap.pos[0]), pos_of(ap.pos[1])};
          const uint32_t* lv[2] = {var_of(ap.pos[0]), var_of(ap.pos[1])};
          const float* lc[2] = {clip_of(ap.pos[0]), clip_of(ap.pos[1])};
          process_line(ctx, lp, lv, lc, ap.provoking, sink);
        } else {
          process_point(ctx, pos_of(v), var_of(v), clip_of(v), psize_of(v), sink);  // shaderTessellationAndGeometryPointSize
        }
      }
    }
  }
}

}  // namespace mosaic::raster::detail
