// Per-quad fragment work: depth at every covered sample, early depth/stencil
// when the shader allows it, perspective-correct interpolation of the varyings
// (barycentrics from the exact edge functions, weighted by 1/w), the fragment
// shader over a SIMD group of quads with helper lanes, late tests, and the
// colour output of every covered sample.
#include <algorithm>
#include <cstring>

#include "raster/depth_quad.h"
#include "raster/depth_stencil.h"
#include "raster/tile.h"

namespace mosaic::raster::detail {
namespace {

constexpr uint32_t kW = abi::kMaxSimdWidth;
// The lane loops run over blocks of four lanes (F4, raster/blend.h).
inline F4 load4(const void* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store4(void* p, F4 v) { std::memcpy(p, &v, sizeof v); }
inline F4 splat4(float x) { return F4{} + x; }

// V: float for one position, F4 for four lanes.
template <typename V>
struct Bary {
  V l0, l1, l2;     // screen-space barycentrics
  V p1, p2;         // perspective-corrected barycentrics of vertices 1, 2
  V inv_w;          // interpolated 1/w
};

// The triangle's constants the barycentrics need, held in locals: with
// -fno-strict-aliasing, stores in the lane loops could otherwise alias them,
// which keeps those loops scalar.
struct BaryConstants {
  float inv_area2, inv_w0, inv_w1, inv_w2;
  explicit BaryConstants(const TrianglePrim& t)
      : inv_area2(t.inv_area2), inv_w0(t.inv_w[0]), inv_w1(t.inv_w[1]), inv_w2(t.inv_w[2]) {}
};

// Barycentrics from the edge values at a position (V = float) or at four lanes
// (V = F4): the one formula for both, branch-free.
template <typename V>
inline Bary<V> barycentrics_from_edges(const BaryConstants& k, V e0, V e1, V e2) {
  const V zero = V{} + 0.0f, one = V{} + 1.0f;
  Bary<V> b;
  b.l0 = e0 * k.inv_area2;
  b.l1 = e1 * k.inv_area2;
  b.l2 = e2 * k.inv_area2;
  V q0 = b.l0 * k.inv_w0, q1 = b.l1 * k.inv_w1, q2 = b.l2 * k.inv_w2;
  V sum = q0 + q1 + q2;
  b.inv_w = sum;
  V r = one / (sum != zero ? sum : one);
  r = sum != zero ? r : zero;
  b.p1 = q1 * r;
  b.p2 = q2 * r;
  return b;
}

inline Bary<float> barycentrics(const TrianglePrim& t, int64_t fx, int64_t fy) {
  int64_t e[3];
  for (int i = 0; i < 3; ++i) e[i] = int64_t(t.edge_a[i]) * fx + int64_t(t.edge_b[i]) * fy + t.edge_c[i];
  return barycentrics_from_edges(BaryConstants(t), float(e[0]), float(e[1]), float(e[2]));
}

inline uint32_t pixel_bits(uint32_t S) { return (1u << S) - 1; }

// WT: the lane count the per-lane loops run over, a constant so that they
// compile to straight vector code (8 for the usual SIMD width, else 16).
template <uint32_t WT>
void shade_quads_w(TileCtx& tc, const TrianglePrim& t, Quad* quads, uint32_t count) {
  const DrawContext& ctx = *t.ctx;
  const DrawState& s = ctx.state;
  const ViewportContext& vpc = ctx.viewports[t.viewport];  // the primitive's: its depth clamp range
  const uint32_t S = tc.samples;
  const SampleOffset* so = sample_offsets(S);
  RenderStats& st = tc.w->stats;
  const bool has_depth = tc.depth_fmt != 0, has_stencil = !tc.tb->stencil.empty();
  const bool tests = (has_depth && (ctx.depth_test || s.depth_bounds_test)) || (has_stencil && ctx.stencil_test);
  // Occlusion and statistics queries: this worker's counters of the draw's slot.
  QueryCounters* qc = s.query_slot != kNoQuerySlot ? &tc.w->queries[s.query_slot] : nullptr;

  // A fused routine that runs the early depth test itself takes the quads untested.
  if (ctx.fused_possible && ctx.fused_state.depth_format != abi::FusedDepth::kNone)
    if (const abi::FusedFragment* routine = fused_fragment(ctx))
      if (shade_quads_fused(tc, t, quads, nullptr, count, *routine)) return;

  // Depth of every sample of every quad.
  alignas(16) float z[kMaxShadeQuads][4 * kMaxSamples];
  if (has_depth) {
    const QuadDepthPlane plane(t, vpc, S);
    for (uint32_t q = 0; q < count; ++q) plane.eval(quads[q].x, quads[q].y, z[q]);
  }

  // The depth test alone (the common case) runs four samples at a time: a
  // quad's four pixels at one sample, or each pixel's four samples.
  const bool depth_only = has_depth && ctx.depth_test && !ctx.stencil_test && !s.depth_bounds_test;
  auto run_tests = [&](uint32_t q, uint32_t sample_set) {
    Quad& qd = quads[q];
    float lo = 3.4e38f, hi = -3.4e38f;
    if (depth_only && S == 1) {
      if (sample_set & 1)
        qd.coverage = depth_test_x4(tc.depth_fmt, s.depth_compare, ctx.depth_write, z[q], tc.depth_at(qd.x, qd.y, 0),
                                    tc.depth_at(qd.x, qd.y + 1, 0), qd.coverage, lo, hi);
    } else if (depth_only) {
      for (uint32_t p = 0; p < 4; ++p) {
        const uint32_t tested = (qd.coverage >> (p * S)) & sample_set & 0xf;
        if (!tested) continue;
        uint8_t* d = tc.depth_at(qd.x + int32_t(p & 1), qd.y + int32_t(p >> 1), 0);
        const uint32_t passed = depth_test_x4(tc.depth_fmt, s.depth_compare, ctx.depth_write, z[q] + p * S, d,
                                              d + 2 * tc.depth_bytes, tested, lo, hi);
        qd.coverage &= ~((tested & ~passed) << (p * S));
      }
    } else {
      for (uint32_t p = 0; p < 4; ++p)
        for (uint32_t smp = 0; smp < S; ++smp) {
          uint32_t bit = p * S + smp;
          if (!((qd.coverage >> bit) & 1) || !((sample_set >> smp) & 1)) continue;
          int32_t x = qd.x + int32_t(p & 1), y = qd.y + int32_t(p >> 1);
          uint8_t* d = has_depth ? tc.depth_at(x, y, smp) : nullptr;
          uint8_t* sp = has_stencil ? tc.stencil_at(x, y, smp) : nullptr;
          if (!depth_stencil_sample(s, tc.depth_fmt, t.front_facing, has_depth ? z[q][bit] : 0.0f, d, sp,
                                    ctx.depth_test, ctx.depth_write, ctx.stencil_test)) {
            qd.coverage &= ~(1u << bit);
          } else if (ctx.depth_write) {
            float k = load_depth_key(tc.depth_fmt, d);
            lo = std::min(lo, k);
            hi = std::max(hi, k);
          }
        }
    }
    if (lo <= hi) {
      // Widen the block's depth bounds (still conservative); recompute them
      // exactly once enough writes may have made them loose.
      TileBuffers& tb = *tc.tb;
      uint32_t block = uint32_t((qd.y - tc.oy) / kBlockSize) * kBlocksPerTile + uint32_t((qd.x - tc.ox) / kBlockSize);
      if (!tb.block_dirty[block]) {
        tb.block_zmin[block] = std::min(tb.block_zmin[block], lo);
        tb.block_zmax[block] = std::max(tb.block_zmax[block], hi);
        if (++tb.block_writes[block] >= 16) tb.block_dirty[block] = true;
      }
    }
  };

  if (ctx.early_tests && tests) {
    for (uint32_t q = 0; q < count; ++q) {
      run_tests(q, 0xf);
      if (!quads[q].coverage) st.quads_early_killed++;
    }
  }

  if (!ctx.run_fragment_shader) {
    if (!ctx.early_tests && tests)
      for (uint32_t q = 0; q < count; ++q) run_tests(q, 0xf);
    if (qc)
      for (uint32_t q = 0; q < count; ++q) qc->samples_passed += uint32_t(__builtin_popcount(quads[q].coverage));
    return;
  }

  // Live quads go to the shader.
  uint32_t live[kMaxShadeQuads], nlive = 0;
  for (uint32_t q = 0; q < count; ++q)
    if (quads[q].coverage) live[nlive++] = q;
  if (!nlive) return;
  if (ctx.fused_possible && ctx.fused_state.depth_format == abi::FusedDepth::kNone)  // else tested above
    if (const abi::FusedFragment* routine = fused_fragment(ctx))
      if (shade_quads_fused(tc, t, quads, live, nlive, *routine)) return;

  const uint32_t W = std::clamp<uint32_t>(s.fragment.simd_width, 4, kW);
  const uint32_t vc = ctx.varying_count;
  const bool per_sample = s.interface.sample_shading || (s.sample_shading_enable && s.min_sample_shading * float(S) > 1.0f);
  const uint32_t rounds = per_sample ? S : 1;
  bool any_centroid = false;
  for (uint32_t c = 0; c < vc; ++c) any_centroid |= s.interface.varyings[c].location == InterpolationLocation::Centroid;

  FragmentScratch& fs = tc.w->frag;
  auto& in = fs.in;
  auto& out = fs.out;
  auto& fc = fs.fc;
  auto& fdepth = fs.fdepth;
  auto& facing = fs.facing;
  const uint32_t* var = t.varyings();

  bool plain[kMaxColorAttachments];
  bool packed8[kMaxColorAttachments];
  bool blend8[kMaxColorAttachments];  // blended 8-bit UNORM at one sample: four lanes at a time
  uint32_t atts[kMaxColorAttachments], n_atts = 0;  // the attachments written
  alignas(64) uint32_t enc[kMaxColorAttachments][WT];
  for (uint32_t a = 0; a < kMaxColorAttachments; ++a) {
    plain[a] = ctx.color_write[a] == 0xf && !s.blend[a].enable && !(s.logic_op_enable && tc.color[a].logic_op_ok);
    packed8[a] = plain[a] && S == 1 && !s.alpha_to_one &&
                 (tc.color[a].fast == ColorTarget::Fast::RGBA8Unorm || tc.color[a].fast == ColorTarget::Fast::BGRA8Unorm);
    if (ctx.color_write[a]) atts[n_atts++] = a;
  }
  // Dual-source blending reads attachment 0's second colour (location 0, Index 1).
  const bool dual_source = ctx.color_write[0] && uses_src1(s.blend[0]);
  for (uint32_t a = 0; a < kMaxColorAttachments; ++a)
    blend8[a] = ctx.color_write[a] == 0xf && s.blend[a].enable && !(s.logic_op_enable && tc.color[a].logic_op_ok) &&
                S == 1 && !s.alpha_to_one && !(a == 0 && dual_source) &&
                (tc.color[a].fast == ColorTarget::Fast::RGBA8Unorm || tc.color[a].fast == ColorTarget::Fast::BGRA8Unorm);
  // SIMD groups of W / 4 quads; the set-up above is shared by all of them.
  const uint32_t per_group = W / 4;
  for (uint32_t chunk = 0; chunk < nlive; chunk += per_group) {
    const uint32_t* glive = live + chunk;
    const uint32_t gn = std::min(per_group, nlive - chunk);
    // Lanes past the live quads stay 0 (they are outside the execution mask).
    const uint32_t n_lanes = gn * 4;
    alignas(64) float e[3][kW], l1[kW], l2[kW], p1[kW], p2[kW], iw[kW], px[kW], py[kW];
    alignas(64) float cl1[kW], cl2[kW], cp1[kW], cp2[kW];  // centroid barycentrics
    for (uint32_t r = 0; r < rounds; ++r) {
      uint32_t sample_set = per_sample ? (1u << r) : pixel_bits(S);
      uint32_t exec = (1u << n_lanes) - 1, helper = 0;  // n_lanes <= 16
      // Outputs a shader leaves unwritten read as 0, whatever ran before (determinism).
      for (uint32_t ai = 0; ai < n_atts; ++ai)
        for (uint32_t c = 0; c < 4; ++c)
          for (uint32_t l = 0; l < WT; ++l) out[atts[ai] * 4 + c][l] = 0;  // (not memset: rep stos starts slowly)
      if (dual_source)
        for (uint32_t c = 0; c < 4; ++c)
          for (uint32_t l = 0; l < WT; ++l) fs.out1[c][l] = 0;
      // Exact edge values at every lane's shading position (the quad's first one
      // plus whole pixel steps), then barycentrics for all lanes at once in
      // structure-of-arrays loops the compiler vectorizes.
      const SampleOffset pos = per_sample ? so[r] : kCenter;
      for (uint32_t li = 0; li < gn; ++li) {
        const Quad& qd = quads[glive[li]];
        for (int i = 0; i < 3; ++i) {
          int64_t e00 = int64_t(t.edge_a[i]) * (int64_t(qd.x) * kSubPixel + pos.x) +
                        int64_t(t.edge_b[i]) * (int64_t(qd.y) * kSubPixel + pos.y) + t.edge_c[i];
          int64_t ax = int64_t(t.edge_a[i]) * kSubPixel, by = int64_t(t.edge_b[i]) * kSubPixel;
          e[i][li * 4 + 0] = float(e00);
          e[i][li * 4 + 1] = float(e00 + ax);
          e[i][li * 4 + 2] = float(e00 + by);
          e[i][li * 4 + 3] = float(e00 + ax + by);
        }
        for (uint32_t p = 0; p < 4; ++p) {
          uint32_t lane = li * 4 + p;
          if (!((qd.coverage >> (p * S)) & sample_set)) helper |= 1u << lane;
          px[lane] = float(qd.x + int32_t(p & 1));
          py[lane] = float(qd.y + int32_t(p >> 1));
        }
      }
      if (n_lanes < WT)
        for (uint32_t l = n_lanes; l < WT; ++l) e[0][l] = e[1][l] = e[2][l] = px[l] = py[l] = 0.0f;
      {
        // barycentrics_from_edges for all lanes.
        const BaryConstants bk(t);
        for (uint32_t l = 0; l < WT; l += 4) {
          const Bary<F4> b = barycentrics_from_edges(bk, load4(e[0] + l), load4(e[1] + l), load4(e[2] + l));
          store4(l1 + l, b.l1);
          store4(l2 + l, b.l2);
          store4(p1 + l, b.p1);
          store4(p2 + l, b.p2);
          store4(iw + l, b.inv_w);
        }
      }
      if (any_centroid) {
        std::memcpy(cl1, l1, sizeof(float) * WT);
        std::memcpy(cl2, l2, sizeof(float) * WT);
        std::memcpy(cp1, p1, sizeof(float) * WT);
        std::memcpy(cp2, p2, sizeof(float) * WT);
        if (!per_sample)
          for (uint32_t li = 0; li < gn; ++li) {
            const Quad& qd = quads[glive[li]];
            for (uint32_t p = 0; p < 4; ++p) {
              uint32_t pc = (qd.coverage >> (p * S)) & sample_set, lane = li * 4 + p;
              if (!pc || pc == pixel_bits(S)) continue;
              // Partly covered pixel: interpolate at its first covered sample.
              uint32_t first = uint32_t(__builtin_ctz(pc));
              int32_t x = qd.x + int32_t(p & 1), y = qd.y + int32_t(p >> 1);
              Bary<float> bc = barycentrics(t, int64_t(x) * kSubPixel + so[first].x, int64_t(y) * kSubPixel + so[first].y);
              cl1[lane] = bc.l1;
              cl2[lane] = bc.l2;
              cp1[lane] = bc.p1;
              cp2[lane] = bc.p2;
            }
          }
      }
      for (uint32_t c = 0; c < vc; ++c) {
        const Varying v = s.interface.varyings[c];
        const uint32_t* tv = var + c * 3;
        uint32_t* dst = in[c];
        if (v.interpolation == Interpolation::Flat) {
          for (uint32_t l = 0; l < WT; ++l) dst[l] = tv[0];
          continue;
        }
        const bool centroid = v.location == InterpolationLocation::Centroid && any_centroid;
        const bool noperspective = v.interpolation == Interpolation::NoPerspective;
        const float* w1 = noperspective ? (centroid ? cl1 : l1) : (centroid ? cp1 : p1);
        const float* w2 = noperspective ? (centroid ? cl2 : l2) : (centroid ? cp2 : p2);
        float v0, d1, d2;
        std::memcpy(&v0, &tv[0], 4);
        std::memcpy(&d1, &tv[1], 4);
        std::memcpy(&d2, &tv[2], 4);
        for (uint32_t l = 0; l < WT; l += 4) store4(dst + l, v0 + load4(w1 + l) * d1 + load4(w2 + l) * d2);
      }
      const float ox = float(pos.x) / 256.0f, oy = float(pos.y) / 256.0f;
      const uint32_t ff = t.front_facing ? 1u : 0u;
      const float z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2, zlo = vpc.depth_min, zhi = vpc.depth_max;
      alignas(64) float fz[WT];
      {
        const F4 lo = splat4(zlo), hi = splat4(zhi);
        for (uint32_t l = 0; l < WT; l += 4) {
          const F4 zv = z0 + load4(l1 + l) * dz1 + load4(l2 + l) * dz2;
          store4(fz + l, zv < lo ? lo : (hi < zv ? hi : zv));  // std::clamp's order of comparisons
          store4(px + l, load4(px + l) + ox);
          store4(py + l, load4(py + l) + oy);
        }
      }
      std::memcpy(fc[0], px, sizeof(float) * WT);
      std::memcpy(fc[1], py, sizeof(float) * WT);
      std::memcpy(fc[2], fz, sizeof(float) * WT);
      std::memcpy(fc[3], iw, sizeof(float) * WT);
      std::memcpy(fdepth, fz, sizeof(float) * WT);
      if (s.interface.reads_point_coord) {
        // gl_PointCoord = 1/2 + (fragment position - point centre) / size (spec "Basic Point Rasterization").
        const float cx = t.point_x, cy = t.point_y, is = t.point_inv_size;
        for (uint32_t l = 0; l < WT; ++l) {
          fs.point_coord[0][l] = 0.5f + (px[l] - cx) * is;
          fs.point_coord[1][l] = 0.5f + (py[l] - cy) * is;
        }
      }
      for (uint32_t l = 0; l < WT; ++l) {
        facing[l] = ff;
        fs.layer[l] = t.layer;
        fs.primitive_id[l] = t.primitive_id;
        fs.viewport_index[l] = t.viewport;
      }
      abi::SimdGroup g;
      g.lane_count = W;
      // The ABI's masks: exec the covered (live) lanes, helper the quads' other
      // lanes, which run for derivatives only, so their stores and atomics are dropped.
      g.exec_mask = exec & ~helper;
      g.helper_mask = helper;
      for (int k = 0; k < 4; ++k) g.frag_coord[k] = fc[k];
      g.front_facing = facing;
      g.view_index = s.view_index;
      g.inputs = fs.in_ptr;
      g.outputs = fs.out_ptr;
      g.killed_mask = 0;
      if (s.fragment.run_simd_group) {
        int rc = s.fragment.run_simd_group(s.fragment.stage, s.resources, &g);
        if (rc != 0) {
          int expected = 0;
          tc.pass->status.compare_exchange_strong(expected, rc);
        }
      }
      // Plain 8-bit UNORM attachments at one sample: encode every lane at once.
      for (uint32_t ai = 0; ai < n_atts; ++ai) {
        const uint32_t a = atts[ai];
        if (blend8[a]) {
          // The destination texels of all lanes (quads are distinct pixels), blended four at a time.
          for (uint32_t li = 0; li < gn; ++li) {
            const Quad& qd = quads[glive[li]];
            std::memcpy(&enc[a][li * 4], tc.color_at(a, qd.x, qd.y, 0), 8);
            std::memcpy(&enc[a][li * 4 + 2], tc.color_at(a, qd.x, qd.y + 1, 0), 8);
          }
          const bool bgra = tc.color[a].fast == ColorTarget::Fast::BGRA8Unorm;
          for (uint32_t l = 0; l < gn * 4; l += 4) {
            const float* src[4];
            for (uint32_t c = 0; c < 4; ++c) src[c] = reinterpret_cast<const float*>(&out[a * 4 + c][l]);
            blend_unorm8_x4(s, a, bgra, src, &enc[a][l]);
          }
          continue;
        }
        if (!packed8[a]) continue;
        const bool bgra = tc.color[a].fast == ColorTarget::Fast::BGRA8Unorm;
        for (uint32_t l = 0; l < WT; l += 4) {
          const F4 ch[4] = {load4(&out[a * 4][l]), load4(&out[a * 4 + 1][l]), load4(&out[a * 4 + 2][l]),
                            load4(&out[a * 4 + 3][l])};
          const I4 packed = encode_unorm8_x4(ch, bgra);
          std::memcpy(&enc[a][l], &packed, sizeof packed);
        }
      }
      st.quads_shaded += gn;
      if (qc) qc->fs_invocations += uint32_t(__builtin_popcount(exec & ~helper));

      for (uint32_t li = 0; li < gn; ++li) {
        uint32_t q = glive[li];
        Quad& qd = quads[q];
        uint32_t round_cov = 0;
        const bool per_pixel = ((g.killed_mask >> (li * 4)) & 0xf) || (s.interface.fragment_writes_depth && has_depth) ||
                               s.alpha_to_coverage;
        if (!per_pixel) {  // the coverage of this round, unchanged by the shader
          uint32_t pm = 0;
          for (uint32_t p = 0; p < 4; ++p) pm |= (sample_set & pixel_bits(S)) << (p * S);
          round_cov = qd.coverage & pm;
        }
        for (uint32_t p = 0; per_pixel && p < 4; ++p) {
          uint32_t lane = li * 4 + p;
          uint32_t pm = ((sample_set & pixel_bits(S)) << (p * S));
          if ((g.killed_mask >> lane) & 1) qd.coverage &= ~pm;
          if (s.interface.fragment_writes_depth && has_depth) {
            float fd = std::clamp(fdepth[lane], vpc.depth_min, vpc.depth_max);
            for (uint32_t smp = 0; smp < S; ++smp) z[q][p * S + smp] = fd;
          }
          if (s.alpha_to_coverage) {
            float a;
            std::memcpy(&a, &out[3][lane], 4);
            uint32_t n = S == 1 ? (a >= 0.5f ? 1 : 0) : uint32_t(std::clamp(a, 0.0f, 1.0f) * 4.0f + 0.5f);
            qd.coverage &= ~(pm & ~(((1u << n) - 1) << (p * S)));
          }
          round_cov |= qd.coverage & pm;
        }
        if (!ctx.early_tests && tests) run_tests(q, sample_set);
        round_cov &= qd.coverage;
        if (qc) qc->samples_passed += uint32_t(__builtin_popcount(round_cov));
        if (!round_cov) continue;
        for (uint32_t ai = 0; ai < n_atts; ++ai) {
          const uint32_t a = atts[ai];
          if (packed8[a] || blend8[a]) {
            if (round_cov == 0xf) {  // the whole quad: two rows of two texels
              std::memcpy(tc.color_at(a, qd.x, qd.y, 0), &enc[a][li * 4], 8);
              std::memcpy(tc.color_at(a, qd.x, qd.y + 1, 0), &enc[a][li * 4 + 2], 8);
              continue;
            }
            for (uint32_t p = 0; p < 4; ++p)
              if ((round_cov >> p) & 1)
                std::memcpy(tc.color_at(a, qd.x + int32_t(p & 1), qd.y + int32_t(p >> 1), 0), &enc[a][li * 4 + p], 4);
            continue;
          }
          for (uint32_t p = 0; p < 4; ++p) {
            uint32_t lane = li * 4 + p;
            uint32_t src[4] = {out[a * 4][lane], out[a * 4 + 1][lane], out[a * 4 + 2][lane], out[a * 4 + 3][lane]};
            uint32_t second[4];
            const uint32_t* src1 = nullptr;
            if (a == 0 && dual_source) {
              for (uint32_t c = 0; c < 4; ++c) second[c] = fs.out1[c][lane];
              src1 = second;
            }
            if (s.alpha_to_one && tc.color[a].fmt && tc.color[a].fmt->kind == ValueKind::Float) {
              float one = 1.0f;
              std::memcpy(&src[3], &one, 4);
            }
            int32_t x = qd.x + int32_t(p & 1), y = qd.y + int32_t(p >> 1);
            uint8_t encoded[kMaxBlockBytes];
            if (plain[a]) {  // no blend, logic op or mask: encode once for all samples
              if (!((round_cov >> (p * S)) & pixel_bits(S))) continue;
              if (S == 1) {
                encode_color(tc.color[a], src, tc.color_at(a, x, y, 0));
                continue;
              }
              encode_color(tc.color[a], src, encoded);
            }
            for (uint32_t smp = 0; smp < S; ++smp)
              if ((round_cov >> (p * S + smp)) & 1) {
                uint8_t* dst = tc.color_at(a, x, y, smp);
                if (plain[a]) std::memcpy(dst, encoded, tc.color[a].bytes);
                else write_color(tc.color[a], s, a, src, src1, dst);
              }
          }
        }
      }
    }
  }
}

}  // namespace

void shade_quads(TileCtx& tc, const TrianglePrim& t, Quad* quads, uint32_t count) {
  if (t.ctx->state.fragment.simd_width == 8) shade_quads_w<8>(tc, t, quads, count);
  else shade_quads_w<kW>(tc, t, quads, count);
}

}  // namespace mosaic::raster::detail
