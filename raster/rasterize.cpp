// Hierarchical rasterization of a triangle over one tile: 8x8 blocks are
// classified against each edge function at their extreme sample positions
// (rejected, fully inside, or partial), occluded blocks are rejected by the
// tile's hierarchical depth, and partial blocks evaluate the exact integer
// edge functions per sample (32-bit when the block's values fit, else 64-bit).
// Coverage leaves in 2x2 quads, batched for shading.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "raster/depth_quad.h"
#include "raster/depth_stencil.h"
#include "raster/tile.h"

namespace mosaic::raster::detail {
namespace {

// The edges that bound a primitive's coverage: a triangle's three, or a
// line's four (LineCoverage), with the top-left ownership bits.
struct EdgeSet {
  int n;
  int64_t a[4], b[4], c[4];
  uint8_t owns;
  bool center_only;  // every sample takes the pixel centre's coverage
  explicit EdgeSet(const TrianglePrim& t) {
    const LineCoverage* l = t.line;
    n = l ? 4 : 3;
    owns = l ? l->owns : t.top_left;
    center_only = l && l->center_only;
    for (int i = 0; i < n; ++i) {
      a[i] = l ? l->a[i] : t.edge_a[i];
      b[i] = l ? l->b[i] : t.edge_b[i];
      c[i] = l ? l->c[i] : t.edge_c[i];
    }
  }
};

// Coverage of the pixels of a partial block for the edges in `edges`, as
// sample masks in cov[py][px]; T is the integer type the block's values fit in.
template <class T>
void block_coverage(const EdgeSet& es, const int64_t base[4], uint32_t edges, int w, int h, uint32_t S,
                    const SampleOffset* so, uint8_t cov[kBlockSize][kBlockSize]) {
  T A[4], B[4], E[4];
  int n = 0;
  for (int i = 0; i < es.n; ++i)
    if (edges & (1u << i)) {
      A[n] = T(es.a[i]);
      B[n] = T(es.b[i]);
      E[n] = T(base[i]);
      ++n;
    }
  if (S == 1 && !es.center_only && w == kBlockSize) {
    // One sample, whole rows: the same sums a row at a time, in loops of
    // eight lanes the compiler vectorizes (integers: the order of the
    // additions does not matter).
    for (int y = 0; y < h; ++y) {
      uint8_t in[kBlockSize];
      for (int x = 0; x < kBlockSize; ++x) in[x] = 1;
      const T dy = T(y * kSubPixel + so[0].y);
      for (int i = 0; i < n; ++i) {
        const T row = E[i] + B[i] * dy;
        for (int x = 0; x < kBlockSize; ++x) in[x] &= uint8_t(row + A[i] * T(x * kSubPixel + so[0].x) >= 0);
      }
      for (int x = 0; x < kBlockSize; ++x) cov[y][x] &= in[x];
    }
    return;
  }
  const uint32_t evaluated = es.center_only ? 1 : S;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t m = 0;
      for (uint32_t s = 0; s < evaluated; ++s) {
        const SampleOffset o = es.center_only ? kCenter : so[s];
        T dx = T(x * kSubPixel + o.x), dy = T(y * kSubPixel + o.y);
        bool in = true;
        for (int i = 0; i < n; ++i) in &= E[i] + A[i] * dx + B[i] * dy >= 0;
        m |= uint8_t(in) << s;
      }
      if (es.center_only && m) m = 0xff;
      cov[y][x] &= m;
    }
  }
}

}  // namespace

void refresh_block_depth(TileCtx& tc, uint32_t block) {
  TileBuffers& tb = *tc.tb;
  if (!tb.block_dirty[block]) return;
  int32_t bx = tc.ox + int32_t(block % kBlocksPerTile) * kBlockSize, by = tc.oy + int32_t(block / kBlocksPerTile) * kBlockSize;
  // A row's samples inside the render area are contiguous: four keys at a
  // time, the rest one by one (the same minimum and maximum in either order).
  const uint32_t S = tc.samples;
  const int32_t x0 = std::max(bx, tc.x0), n = (std::min(bx + kBlockSize, tc.x1) - x0) * int32_t(S);
  F4 vlo = F4{} + 3.4e38f, vhi = F4{} - 3.4e38f;
  float lo = 3.4e38f, hi = -3.4e38f;
  for (int32_t y = std::max(by, tc.y0); y < std::min(by + kBlockSize, tc.y1); ++y) {
    const uint8_t* row = tc.depth_at(x0, y, 0);
    int32_t i = 0;
    for (; i + 4 <= n; i += 4) {
      const uint8_t* p = row + size_t(i) * tc.depth_bytes;
      const F4 k = depth_keys_of_raw_x4(tc.depth_fmt, load_depth_raw_x4(tc.depth_fmt, p, p + 2 * tc.depth_bytes));
      vlo = k < vlo ? k : vlo;
      vhi = vhi < k ? k : vhi;
    }
    for (; i < n; ++i) {
      const float k = load_depth_key(tc.depth_fmt, row + size_t(i) * tc.depth_bytes);
      lo = std::min(lo, k);
      hi = std::max(hi, k);
    }
  }
  for (int k = 0; k < 4; ++k) {
    lo = std::min(lo, vlo[k]);
    hi = std::max(hi, vhi[k]);
  }
  tb.block_zmin[block] = lo;
  tb.block_zmax[block] = hi;
  tb.block_dirty[block] = false;
  tb.block_writes[block] = 0;
}

namespace {

// The range of the depths fragment.cpp computes for the samples of a
// triangle inside the sample rectangle [sxl, sxh] x [syl, syh] (sub-pixels).
// A covered sample has 0 <= E1, E2 <= area2 (all three edge values are >= 0
// and they sum to area2), and the float evaluation clamp(z0 + (float(E1) *
// inv_area2) * dz1 + (float(E2) * inv_area2) * dz2) is monotone in each edge
// value (every rounding is), so evaluating it at the extreme edge values bounds
// it without any rounding slack. False (no bounds) when a term is infinite or
// NaN: a sample between the extremes could then have a NaN depth.
bool block_depth_range(const TrianglePrim& t, const ViewportContext& vp, int64_t sxl, int64_t sxh, int64_t syl,
                       int64_t syh, float& zlo, float& zhi) {
  if (!std::isfinite(t.z0)) return false;
  float u[2][2];  // per edge 1, 2: the smaller and the larger term l_i * dz_i
  for (int i = 1; i < 3; ++i) {
    const int64_t A = t.edge_a[i], B = t.edge_b[i];
    const int64_t lo = std::max<int64_t>(0, A * (A > 0 ? sxl : sxh) + B * (B > 0 ? syl : syh) + t.edge_c[i]);
    const int64_t hi = std::min(t.area2, A * (A > 0 ? sxh : sxl) + B * (B > 0 ? syh : syl) + t.edge_c[i]);
    if (lo > hi) return false;
    const float dz = i == 1 ? t.dz1 : t.dz2;
    const float a = (float(lo) * t.inv_area2) * dz, b = (float(hi) * t.inv_area2) * dz;
    if (!std::isfinite(a) || !std::isfinite(b)) return false;  // samples between may give NaN
    u[i - 1][0] = std::min(a, b);
    u[i - 1][1] = std::max(a, b);
  }
  zlo = std::clamp(t.z0 + u[0][0] + u[1][0], vp.depth_min, vp.depth_max);
  zhi = std::clamp(t.z0 + u[0][1] + u[1][1], vp.depth_min, vp.depth_max);
  return zlo <= zhi;
}

// True when no covered sample of the block (sample rectangle [sxl, sxh] x
// [syl, syh]) can pass the depth test.
bool block_occluded(TileCtx& tc, const TrianglePrim& t, uint32_t block, int64_t sxl, int64_t sxh, int64_t syl,
                    int64_t syh) {
  const CompareOp op = t.ctx->state.depth_compare;
  if (op == CompareOp::Equal || op == CompareOp::NotEqual || op == CompareOp::Always) return false;
  float zlo = t.zmin, zhi = t.zmax;  // lines: the depth range (setup)
  if (!t.line && !block_depth_range(t, t.ctx->viewports[t.viewport], sxl, sxh, syl, syh, zlo, zhi)) return false;
  refresh_block_depth(tc, block);
  const TileBuffers& tb = *tc.tb;
  float kmin = depth_key_of_fragment(tc.depth_fmt, zlo), kmax = depth_key_of_fragment(tc.depth_fmt, zhi);
  switch (op) {
    case CompareOp::Never: return true;
    case CompareOp::Less: return kmin >= tb.block_zmax[block];
    case CompareOp::LessOrEqual: return kmin > tb.block_zmax[block];
    case CompareOp::Greater: return kmax <= tb.block_zmin[block];
    case CompareOp::GreaterOrEqual: return kmax < tb.block_zmin[block];
    default: return false;
  }
}

// A triangle (not a line) whose pixels in the tile, [rx0, rx1] x [ry0, ry1],
// lie in one 2x2 quad: the general path's steps for its single block (the
// same edge test of the rectangle, hierarchical depth, the edge functions at
// each sample, exact in 64 bits) without the block loop and coverage array.
// Most triangles of a dense mesh take it.
void rasterize_quad(TileCtx& tc, const TrianglePrim& t, int32_t rx0, int32_t rx1, int32_t ry0, int32_t ry1) {
  const uint32_t S = tc.samples;
  const SampleOffset* so = sample_offsets(S);
  const int64_t omin = S == 1 ? 128 : 32, omax = S == 1 ? 128 : 224;
  const int64_t sxl = int64_t(rx0) * kSubPixel + omin, sxh = int64_t(rx1) * kSubPixel + omax;
  const int64_t syl = int64_t(ry0) * kSubPixel + omin, syh = int64_t(ry1) * kSubPixel + omax;
  int64_t bias[3];
  for (int i = 0; i < 3; ++i) {
    const int64_t A = t.edge_a[i], B = t.edge_b[i];
    bias[i] = (t.top_left >> i) & 1 ? 0 : -1;
    if (A * (A > 0 ? sxh : sxl) + B * (B > 0 ? syh : syl) + t.edge_c[i] + bias[i] < 0) return;
  }
  const int32_t qx = rx0 & ~1, qy = ry0 & ~1;
  const uint32_t block = uint32_t((qy - tc.oy) / kBlockSize) * kBlocksPerTile + uint32_t((qx - tc.ox) / kBlockSize);
  RenderStats& st = tc.w->stats;
  if (t.ctx->hiz_reject_ok && tc.depth_fmt != 0 && block_occluded(tc, t, block, sxl, sxh, syl, syh)) {
    st.blocks_depth_rejected++;
    return;
  }
  const uint32_t smask = t.ctx->state.sample_mask & ((1u << S) - 1);
  uint32_t qc = 0;
  for (int p = 0; p < 4; ++p) {
    const int32_t x = qx + (p & 1), y = qy + (p >> 1);
    if (x < rx0 || x > rx1 || y < ry0 || y > ry1) continue;
    uint32_t m = 0;
    for (uint32_t s = 0; s < S; ++s) {
      const int64_t sx = int64_t(x) * kSubPixel + so[s].x, sy = int64_t(y) * kSubPixel + so[s].y;
      bool in = true;
      for (int i = 0; i < 3; ++i) in &= int64_t(t.edge_a[i]) * sx + int64_t(t.edge_b[i]) * sy + t.edge_c[i] + bias[i] >= 0;
      m |= uint32_t(in) << s;
    }
    qc |= (m & smask) << (p * S);
  }
  if (!qc) return;
  st.quads_rasterized++;
  Quad q{qx, qy, qc};
  shade_quads(tc, t, &q, 1);
}

}  // namespace

void rasterize_triangle(TileCtx& tc, const TrianglePrim& t) {
  const DrawContext& ctx = *t.ctx;
  int32_t rx0 = std::max(t.min_px, tc.x0), rx1 = std::min(t.max_px, tc.x1 - 1);
  int32_t ry0 = std::max(t.min_py, tc.y0), ry1 = std::min(t.max_py, tc.y1 - 1);
  if (rx0 > rx1 || ry0 > ry1) return;
  if (!t.line && (rx0 & ~1) == (rx1 & ~1) && (ry0 & ~1) == (ry1 & ~1))
    return rasterize_quad(tc, t, rx0, rx1, ry0, ry1);
  const uint32_t S = tc.samples;
  const SampleOffset* so = sample_offsets(S);
  const int32_t omin = S == 1 ? 128 : 32, omax = S == 1 ? 128 : 224;
  const uint8_t all = uint8_t((1u << S) - 1);
  const uint8_t smask = uint8_t(ctx.state.sample_mask & all);
  const EdgeSet es(t);
  int64_t bias[4];
  for (int i = 0; i < es.n; ++i) bias[i] = (es.owns >> i) & 1 ? 0 : -1;
  bool hiz = ctx.hiz_reject_ok && tc.depth_fmt != 0;

  // Batches of kMaxShadeQuads for shade_quads, or of up to kMaxFusedQuads
  // straight to a fused routine that takes them untested (its per-call
  // set-up is then shared by up to a tile's quads). Both form the same
  // consecutive runs of quads, so the SIMD groups are the same.
  // The routine is asked for at the first batch (it may still be compiling).
  const bool untested = fused_untested(tc, t);
  const uint32_t cap = untested ? kMaxFusedQuads : kMaxShadeQuads;
  Quad batch[kMaxFusedQuads];
  uint32_t nq = 0;
  RenderStats& st = tc.w->stats;
  auto flush = [&] {
    st.quads_rasterized += nq;
    const abi::FusedFragment* fused = untested ? fused_fragment(ctx) : nullptr;
    if (!fused || !shade_quads_fused(tc, t, batch, nullptr, nq, *fused))
      for (uint32_t i = 0; i < nq; i += kMaxShadeQuads) shade_quads(tc, t, batch + i, std::min(kMaxShadeQuads, nq - i));
    nq = 0;
  };
  auto emit = [&](int32_t qx, int32_t qy, uint32_t qc) {
    batch[nq++] = Quad{qx, qy, qc};
    if (nq == cap) flush();
  };
  // A block inside every edge: each of its 16 quads has the sample mask at
  // all four pixels; written at once where the batch has room (cap is a
  // multiple of 16, so the batches stay the same).
  const uint32_t full_qc = uint32_t(smask) * (S == 1 ? 0xfu : 0x1111u);
  auto emit_full_block = [&](int32_t bx0, int32_t by0) {
    if (!full_qc) return;
    if (nq + 16 > cap) {
      for (int32_t qy = by0; qy < by0 + kBlockSize; qy += 2)
        for (int32_t qx = bx0; qx < bx0 + kBlockSize; qx += 2) emit(qx, qy, full_qc);
      return;
    }
    Quad* q = batch + nq;
    for (int32_t j = 0; j < kBlockSize; j += 2)
      for (int32_t i = 0; i < kBlockSize; i += 2) *q++ = Quad{bx0 + i, by0 + j, full_qc};
    nq += 16;
    if (nq == cap) flush();
  };

  // A whole tile inside every edge, without hierarchical depth to consult:
  // every block is full, in the block loop's order, without its tests.
  if (!hiz && rx0 == tc.ox && ry0 == tc.oy && rx1 == tc.ox + kTileSize - 1 && ry1 == tc.oy + kTileSize - 1) {
    const int64_t sxl = int64_t(rx0) * kSubPixel + omin, sxh = int64_t(rx1) * kSubPixel + omax;
    const int64_t syl = int64_t(ry0) * kSubPixel + omin, syh = int64_t(ry1) * kSubPixel + omax;
    bool inside = true;
    for (int i = 0; i < es.n; ++i) {
      const int64_t A = es.a[i], B = es.b[i];
      inside &= A * (A > 0 ? sxl : sxh) + B * (B > 0 ? syl : syh) + es.c[i] + bias[i] >= 0;
    }
    if (inside) {
      for (int32_t by0 = ry0; by0 <= ry1; by0 += kBlockSize)
        for (int32_t bx0 = rx0; bx0 <= rx1; bx0 += kBlockSize) emit_full_block(bx0, by0);
      if (nq) flush();
      return;
    }
  }

  for (int32_t by = (ry0 - tc.oy) / kBlockSize; by <= (ry1 - tc.oy) / kBlockSize; ++by) {
    for (int32_t bx = (rx0 - tc.ox) / kBlockSize; bx <= (rx1 - tc.ox) / kBlockSize; ++bx) {
      int32_t bx0 = std::max(rx0, tc.ox + bx * kBlockSize), bx1 = std::min(rx1, tc.ox + bx * kBlockSize + kBlockSize - 1);
      int32_t by0 = std::max(ry0, tc.oy + by * kBlockSize), by1 = std::min(ry1, tc.oy + by * kBlockSize + kBlockSize - 1);
      int64_t sxl = int64_t(bx0) * kSubPixel + omin, sxh = int64_t(bx1) * kSubPixel + omax;
      int64_t syl = int64_t(by0) * kSubPixel + omin, syh = int64_t(by1) * kSubPixel + omax;
      uint32_t partial = 0;
      bool reject = false;
      for (int i = 0; i < es.n; ++i) {
        int64_t A = es.a[i], B = es.b[i];
        int64_t lo = A * (A > 0 ? sxl : sxh) + B * (B > 0 ? syl : syh) + es.c[i] + bias[i];
        int64_t hi = A * (A > 0 ? sxh : sxl) + B * (B > 0 ? syh : syl) + es.c[i] + bias[i];
        if (hi < 0) { reject = true; break; }
        if (lo < 0) partial |= 1u << i;
      }
      if (reject) continue;
      uint32_t block = uint32_t(by) * kBlocksPerTile + uint32_t(bx);
      if (hiz && block_occluded(tc, t, block, sxl, sxh, syl, syh)) {
        st.blocks_depth_rejected++;
        continue;
      }

      int w = bx1 - bx0 + 1, h = by1 - by0 + 1;
      if (!partial && w == kBlockSize && h == kBlockSize) {
        emit_full_block(bx0, by0);
        continue;
      }
      uint8_t cov[kBlockSize][kBlockSize];
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) cov[y][x] = smask;
      if (partial) {
        int64_t base[4];
        bool fits32 = true;
        for (int i = 0; i < es.n; ++i) {
          base[i] = es.a[i] * (int64_t(bx0) * kSubPixel) + es.b[i] * (int64_t(by0) * kSubPixel) + es.c[i] + bias[i];
          // A partial edge crosses the block, so |E| <= (|A| + |B|) * 2 * 8 * 256 there.
          if ((partial >> i) & 1) fits32 &= std::llabs(es.a[i]) + std::llabs(es.b[i]) < (int64_t(1) << 18);
        }
        if (fits32) block_coverage<int32_t>(es, base, partial, w, h, S, so, cov);
        else block_coverage<int64_t>(es, base, partial, w, h, S, so, cov);
      }
      // Quads are aligned to even pixels (tile origins are multiples of 64).
      for (int32_t qy = by0 & ~1; qy <= by1; qy += 2) {
        for (int32_t qx = bx0 & ~1; qx <= bx1; qx += 2) {
          uint32_t qc = 0;
          for (int p = 0; p < 4; ++p) {
            int32_t x = qx + (p & 1), y = qy + (p >> 1);
            if (x < bx0 || x > bx1 || y < by0 || y > by1) continue;
            qc |= uint32_t(cov[y - by0][x - bx0]) << (p * S);
          }
          if (qc) emit(qx, qy, qc);
        }
      }
    }
  }
  if (nq) flush();
}

}  // namespace mosaic::raster::detail
