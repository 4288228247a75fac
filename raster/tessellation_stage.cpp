// The tessellation stages of a front-end task, patch by patch in API order:
//
// 1. Control: one SIMD group per patch whose lanes are the patch's
//    invocations (OutputVertices). Why not one lane per patch looping over its
//    vertices: barrier() must make every invocation's outputs visible to the
//    others, and within one SIMD group every backend runs the lanes in
//    lockstep, so a barrier costs nothing (compiler/lower_arith.cpp drops it);
//    the per-vertex and patch outputs are the patch's memory
//    (abi::kMaxPatchVertices), which all lanes share. A patch of more
//    invocations than the stage's SIMD width runs as one group of 32 lanes
//    (the interpreter; the JIT's code has the stage's width).
// 2. The tessellator (tessellator.cpp) on the patch's levels.
// 3. Evaluation: SIMD groups of domain points, reading the patch memory.
// 4. The generated primitives into the geometry stage, or clip, setup and bin.
#include <algorithm>
#include <cstring>

#include "raster/assembly.h"
#include "raster/pass.h"

namespace mosaic::raster::detail {
namespace {

const uint32_t kZeroLanes[abi::kMaxPatchVertices] = {};

void report(PassState& pass, int r) {
  if (r == 0) return;
  int expected = 0;
  pass.status.compare_exchange_strong(expected, r);
}

// The evaluation stage's outputs for one patch, SoA [slot][cap].
struct DomainOutputs {
  uint32_t* var;
  uint32_t count;
  float* pos;
  float* clip;   // or null
  float* psize;  // or null
  uint32_t cap;
  uint32_t* layer = nullptr;     // gl_Layer, or null
  uint32_t* viewport = nullptr;  // gl_ViewportIndex, or null
};

}  // namespace

void run_tessellation_stage(PassState& pass, const DrawContext& ctx, const uint32_t* patch_slots, uint32_t patch_count,
                            uint32_t first_patch, const VertexOutputs& vo, unsigned worker, BinSink& sink) {
  WorkerState& w = *pass.ws[worker];
  Arena& scratch = w.scratch;
  const DrawState& s = ctx.state;
  const TessellationState& ts = s.tessellation;
  const uint32_t N = ts.patch_control_points, M = ts.output_vertices;
  const uint32_t Wc = std::clamp<uint32_t>(ts.control.simd_width, 1, abi::kMaxSimdWidth);
  const uint32_t lanes = M <= Wc ? Wc : abi::kMaxPatchVertices;
  const bool geometry = s.geometry.entry.run_simd_group != nullptr;
  QueryCounters* qc = sink.query;

  // Control inputs: per-vertex slot tables (as the geometry stage's), every
  // lane of the patch reading the same values.
  const StageInputs cin = stage_inputs(vo, N, lanes, abi::kTessInputSlots, scratch);
  // Neither stage writes Output-space slots but the evaluation's own; the control's go nowhere.
  uint32_t* sink_lanes = scratch.alloc_array<uint32_t>(abi::kMaxPatchVertices);
  auto** cout_tab = scratch.alloc_array<uint32_t*>(abi::kSlotCount);
  for (uint32_t k = 0; k < abi::kSlotCount; ++k) cout_tab[k] = sink_lanes;
  auto** ein_tab = scratch.alloc_array<const uint32_t*>(abi::kSlotCount);
  for (uint32_t k = 0; k < abi::kSlotCount; ++k) ein_tab[k] = kZeroLanes;
  const uint32_t words = abi::patch_memory_words(M);
  uint32_t* mem = scratch.alloc_array<uint32_t>(words);
  uint32_t inv_id[abi::kMaxPatchVertices], prim_id[abi::kMaxPatchVertices];
  for (uint32_t l = 0; l < abi::kMaxPatchVertices; ++l) inv_id[l] = l;

  // What the evaluation stage writes: the varyings, or a geometry stage's inputs.
  const uint32_t evc = geometry ? std::min(ts.evaluation_output_count, kMaxVaryingComponents) : ctx.varying_count;
  const bool clipd = geometry ? ts.evaluation_writes_clip_distance : s.interface.writes_clip_distance;
  // gl_PointSize of point-mode points and polygon-mode points (shaderTessellationAndGeometryPointSize).
  const bool psized = geometry ? ts.evaluation_writes_point_size
                               : s.interface.writes_point_size && (ts.mode.point_mode || s.polygon_mode == PolygonMode::Point);
  // gl_Layer and gl_ViewportIndex (shaderOutputLayer, shaderOutputViewportIndex)
  // when the evaluation stage is the last one: the provoking vertex's.
  const bool layered = !geometry && s.interface.writes_layer;
  const bool viewported = !geometry && s.interface.writes_viewport_index;
  const uint32_t We = std::clamp<uint32_t>(ts.evaluation.simd_width, 1, abi::kMaxSimdWidth);
  Tessellation& tess = w.tessellation;
  Arena& ps = w.patch_scratch;

  for (uint32_t p = 0; p < patch_count; ++p) {
    const uint32_t* slots = patch_slots + size_t(p) * N;
    for (uint32_t v = 0; v < N; ++v)
      for (uint32_t j = 0; j < cin.count; ++j) std::fill(cin.at(v, j), cin.at(v, j) + lanes, cin.used[j].soa[slots[v]]);
    // Outputs the control stage does not write read as 0.
    std::memset(mem, 0, size_t(words) * 4);
    for (uint32_t l = 0; l < abi::kMaxPatchVertices; ++l) prim_id[l] = first_patch + p;

    abi::SimdGroup cg;
    cg.lane_count = lanes;
    cg.exec_mask = M >= 32 ? ~0u : (1u << M) - 1;
    cg.inputs = cin.table;
    cg.outputs = cout_tab;
    cg.primitive_id = prim_id;
    cg.invocation_id = inv_id;
    cg.patch = reinterpret_cast<uint8_t*>(mem);
    cg.patch_size = words * 4;
    cg.patch_vertices = N;
    cg.view_index = s.view_index;
    report(pass, ts.control.run_simd_group(ts.control.stage, s.resources, &cg));
    if (qc) qc->tcs_patches += 1;

    float outer[4], inner[2];
    std::memcpy(outer, mem + abi::kPatchSlotTessLevelOuter, sizeof(outer));
    std::memcpy(inner, mem + abi::kPatchSlotTessLevelInner, sizeof(inner));
    tessellate(ts.mode, outer, inner, tess);
    const uint32_t P = tess.point_count(), prims = tess.prim_count();
    if (prims == 0) continue;  // discarded by its outer levels

    // Evaluation, SIMD group by SIMD group over the domain points.
    ps.reset();
    const uint32_t cap = (P + We - 1) / We * We;
    DomainOutputs d{ps.alloc_array<uint32_t>(size_t(evc) * cap), evc, ps.alloc_array<float>(size_t(4) * cap),
                    clipd ? ps.alloc_array<float>(size_t(kMaxClipDistances) * cap) : nullptr,
                    psized ? ps.alloc_array<float>(cap) : nullptr, cap};
    std::memset(d.var, 0, size_t(evc) * cap * 4);
    std::memset(d.pos, 0, size_t(4) * cap * 4);
    if (d.clip) std::memset(d.clip, 0, size_t(kMaxClipDistances) * cap * 4);
    if (d.psize) std::fill(d.psize, d.psize + cap, 1.0f);
    if (layered) {
      d.layer = ps.alloc_array<uint32_t>(cap);
      std::memset(d.layer, 0, size_t(cap) * 4);
    }
    if (viewported) {
      d.viewport = ps.alloc_array<uint32_t>(cap);
      std::memset(d.viewport, 0, size_t(cap) * 4);
    }
    float* tc = ps.alloc_array<float>(size_t(3) * cap);
    for (uint32_t i = 0; i < cap; ++i)
      for (uint32_t k = 0; k < 3; ++k) tc[size_t(k) * cap + i] = i < P ? tess.coord[size_t(i) * 3 + k] : 0.0f;
    uint32_t* eout[abi::kSlotCount];
    for (uint32_t g = 0; g < cap; g += We) {
      for (uint32_t k = 0; k < abi::kSlotCount; ++k) eout[k] = k < evc ? d.var + size_t(k) * cap + g : sink_lanes;
      for (uint32_t k = 0; k < 4; ++k) eout[abi::kSlotPosition + k] = reinterpret_cast<uint32_t*>(d.pos + size_t(k) * cap + g);
      if (d.clip)
        for (uint32_t k = 0; k < kMaxClipDistances; ++k)
          eout[abi::kSlotClipDistance + k] = reinterpret_cast<uint32_t*>(d.clip + size_t(k) * cap + g);
      if (d.psize) eout[abi::kSlotPointSize] = reinterpret_cast<uint32_t*>(d.psize + g);
      if (d.layer) eout[abi::kSlotLayer] = d.layer + g;
      if (d.viewport) eout[abi::kSlotViewportIndex] = d.viewport + g;
      abi::SimdGroup eg;
      eg.lane_count = We;
      const uint32_t live = std::min(We, P - g);
      eg.exec_mask = live >= 32 ? ~0u : (1u << live) - 1;
      eg.inputs = ein_tab;
      eg.outputs = eout;
      eg.primitive_id = prim_id;
      eg.patch = reinterpret_cast<uint8_t*>(mem);
      eg.patch_size = words * 4;
      eg.patch_vertices = M;
      for (uint32_t k = 0; k < 3; ++k) eg.tess_coord[k] = tc + size_t(k) * cap + g;
      eg.view_index = s.view_index;
      report(pass, ts.evaluation.run_simd_group(ts.evaluation.stage, s.resources, &eg));
    }
    if (qc) qc->tes_invocations += P;

    const uint32_t pv = tess.prim_vertices;
    if (geometry) {
      auto* ap = ps.alloc_array<AssembledPrim>(prims);
      auto* ap_slots = ps.alloc_array<uint32_t>(size_t(prims) * kMaxPrimVertices);
      for (uint32_t i = 0; i < prims; ++i) {
        ap[i] = AssembledPrim{};
        ap[i].count = uint8_t(pv);
        ap[i].provoking = uint8_t(s.provoking_vertex_last ? pv - 1 : 0);
        for (uint32_t k = 0; k < pv; ++k) {
          ap[i].pos[k] = tess.index[size_t(i) * pv + k];
          ap_slots[size_t(i) * kMaxPrimVertices + k] = ap[i].pos[k];
        }
      }
      const VertexOutputs to{d.var, evc, d.pos, d.clip, d.psize, cap};
      run_geometry_stage(pass, ctx, ap, ap_slots, prims, first_patch + p, to, ps, sink);
      continue;
    }
    if (s.rasterizer_discard) continue;
    if (qc) qc->clip_invocations += prims;
    // Per-vertex records for clipping and setup.
    float* pos = ps.alloc_array<float>(size_t(P) * 4);
    uint32_t* var = ps.alloc_array<uint32_t>(size_t(P) * (evc ? evc : 1));
    float* clip = clipd ? ps.alloc_array<float>(size_t(P) * kMaxClipDistances) : nullptr;
    for (uint32_t i = 0; i < P; ++i) {
      for (uint32_t k = 0; k < 4; ++k) pos[i * 4 + k] = d.pos[size_t(k) * cap + i];
      for (uint32_t k = 0; k < evc; ++k) var[size_t(i) * evc + k] = d.var[size_t(k) * cap + i];
      if (clip)
        for (uint32_t k = 0; k < kMaxClipDistances; ++k) clip[i * kMaxClipDistances + k] = d.clip[size_t(k) * cap + i];
    }
    auto clip_of = [&](uint32_t v) -> const float* { return clip ? clip + size_t(v) * kMaxClipDistances : nullptr; };
    const uint32_t prov = s.provoking_vertex_last ? pv - 1 : 0;
    for (uint32_t i = 0; i < prims; ++i) {
      const uint32_t* ix = tess.index.data() + size_t(i) * pv;
      // The fragment stage's gl_PrimitiveID is the patch's (the evaluation stage's input).
      sink.set_primitive(d.layer ? d.layer[ix[prov]] : 0, first_patch + p);
      if (d.viewport) sink.set_viewport(ctx, d.viewport[ix[prov]]);
      if (pv == 3) {
        PrimInput in;
        for (int k = 0; k < 3; ++k) {
          in.pos[k] = pos + size_t(ix[k]) * 4;
          in.var[k] = var + size_t(ix[k]) * evc;
          in.clip[k] = clip_of(ix[k]);
          if (d.psize) in.point_size[k] = d.psize[ix[k]];
        }
        in.provoking = prov;
        process_triangle(ctx, in, sink);
      } else if (pv == 2) {
        const float* lp[2] = {pos + size_t(ix[0]) * 4, pos + size_t(ix[1]) * 4};
        const uint32_t* lv[2] = {var + size_t(ix[0]) * evc, var + size_t(ix[1]) * evc};
        const float* lc[2] = {clip_of(ix[0]), clip_of(ix[1])};
        process_line(ctx, lp, lv, lc, prov, sink);
      } else {
        process_point(ctx, pos + size_t(ix[0]) * 4, var + size_t(ix[0]) * evc, clip_of(ix[0]),
                      d.psize ? d.psize[ix[0]] : 1.0f, sink);
      }
    }
  }
}

}  // namespace mosaic::raster::detail
