// Triangle setup: snap to fixed point (8 sub-pixel bits), cull (zero area,
// facing), exact integer edge functions with the top-left rule, the depth plane
// with depth bias, the interpolation deltas of the varyings, and binning into
// every tile the triangle touches.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "raster/draw_internal.h"

namespace mosaic::raster::detail {
namespace {

inline int32_t snap(double v) {
  constexpr double lim = double(int64_t(1) << (kGuardBits + kSubPixelBits));
  double s = v * double(kSubPixel);
  if (!(s > -lim)) s = -lim;  // also catches NaN
  if (s > lim) s = lim;
  // Round to nearest even (the default mode) without a libm call: adding
  // 1.5 * 2^52 leaves no fraction bits for |s| < 2^51. Clamping first is the
  // same as after, as lim is an integer and rounding is monotonic.
  constexpr double magic = 6755399441055744.0;
  return int32_t((s + magic) - magic);
}

inline int64_t floor_div256(int64_t a) { return a >> kSubPixelBits; }
inline int64_t ceil_div256(int64_t a) { return -((-a) >> kSubPixelBits); }

// Minimum resolvable difference of a float depth primitive: 2^(e - 23), e the
// largest exponent of its depth values (Vulkan "Depth Bias").
float float_depth_r(double zmax_abs) {
  int e = 0;
  if (zmax_abs > 0) std::frexp(zmax_abs, &e);  // zmax_abs = m * 2^e, m in [0.5, 1): exponent e - 1
  return std::ldexp(1.0f, (e - 1) - 23);
}

// Sample positions (1/256 pixel) of a rectangle of pixels: [x0, x1] x [y0, y1].
struct SampleRect {
  int64_t x0, y0, x1, y1;
};

// Edge i of `t` owns every sample of the rectangle: its minimum over the
// rectangle (at a corner) is inside, or on the edge and the edge owns it.
bool edge_holds(const TrianglePrim& t, int i, const SampleRect& r) {
  int64_t e = int64_t(t.edge_a[i]) * (t.edge_a[i] > 0 ? r.x0 : r.x1) +
              int64_t(t.edge_b[i]) * (t.edge_b[i] > 0 ? r.y0 : r.y1) + t.edge_c[i];
  return e > 0 || (e == 0 && (t.top_left >> i & 1));
}

// The rectangle lies within the bounding box of the vertices x, y (n of
// them): else no triangle on those vertices can hold all its samples.
bool box_holds(const int32_t* x, const int32_t* y, int n, const SampleRect& r) {
  int64_t x0 = x[0], x1 = x[0], y0 = y[0], y1 = y[0];
  for (int i = 1; i < n; ++i) {
    x0 = std::min<int64_t>(x0, x[i]);
    x1 = std::max<int64_t>(x1, x[i]);
    y0 = std::min<int64_t>(y0, y[i]);
    y1 = std::max<int64_t>(y1, y[i]);
  }
  return x0 <= r.x0 && r.x1 <= x1 && y0 <= r.y0 && r.y1 <= y1;
}

bool covers(const TrianglePrim& t, const SampleRect& r) {
  return box_holds(t.x, t.y, 3, r) && edge_holds(t, 0, r) && edge_holds(t, 1, r) && edge_holds(t, 2, r);
}

// Two triangles sharing an edge (the same two snapped vertices, opposite
// directions) cover the rectangle when its samples are inside the other four
// edges: their intersection lies in the union (samples on the shared edge
// belong to exactly one of them by the top-left rule).
bool pair_covers(const TrianglePrim& p, const TrianglePrim& t, const SampleRect& r) {
  const int32_t x[6] = {p.x[0], p.x[1], p.x[2], t.x[0], t.x[1], t.x[2]};
  const int32_t y[6] = {p.y[0], p.y[1], p.y[2], t.y[0], t.y[1], t.y[2]};
  if (!box_holds(x, y, 6, r)) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      // Edge i runs from vertex i+1 to vertex i+2.
      const int pa = (i + 1) % 3, pb = (i + 2) % 3, ta = (j + 1) % 3, tb = (j + 2) % 3;
      if (p.x[pa] != t.x[tb] || p.y[pa] != t.y[tb] || p.x[pb] != t.x[ta] || p.y[pb] != t.y[ta]) continue;
      for (int k = 0; k < 3; ++k) {
        if (k != i && !edge_holds(p, k, r)) return false;
        if (k != j && !edge_holds(t, k, r)) return false;
      }
      return true;
    }
  return false;
}

constexpr int kNext[3] = {1, 2, 0};

// The pixels (inclusive bounds px0, py0, px1, py1) with a sample position in
// the sub-pixel bounding box `box`, within the viewport's clip rectangle;
// false when there are none.
[[gnu::always_inline]] inline bool pixel_bounds(const DrawContext& ctx, const ViewportContext& vpc, const int64_t box[4], int64_t px[4]) {
  const int32_t omin = ctx.samples == 1 ? 128 : 32, omax = ctx.samples == 1 ? 128 : 224;
  px[0] = std::max<int64_t>(ceil_div256(box[0] - omax), vpc.clip_x0);
  px[1] = std::max<int64_t>(ceil_div256(box[1] - omax), vpc.clip_y0);
  px[2] = std::min<int64_t>(floor_div256(box[2] - omin), vpc.clip_x1 - 1);
  px[3] = std::min<int64_t>(floor_div256(box[3] - omin), vpc.clip_y1 - 1);
  return px[0] <= px[2] && px[1] <= px[3];
}

bool setup_prim_within(const DrawContext& ctx, const int32_t x[3], const int32_t y[3], int64_t d,
                       const ScreenVertex* const v[3], const uint32_t* flat_var, bool front, bool polygon, BinSink& sink,
                       const float* point, const int64_t px[4], const LineCoverage* line);

// Whether edge functions E_i = a*x + b*y + c hold a sample of the pixels
// [px0, px1] x [py0, py1] (inside, or on an edge that owns it).
bool covers_a_sample(const int32_t a[3], const int32_t b[3], const int64_t c[3], uint8_t owns, int64_t px0,
                     int64_t px1, int64_t py0, int64_t py1, uint32_t samples) {
  const SampleOffset* so = samples == 1 ? &kCenter : kSamples4;
  for (int64_t py = py0; py <= py1; ++py)
    for (int64_t px = px0; px <= px1; ++px)
      for (uint32_t s = 0; s < samples; ++s) {
        const int64_t sx = px * kSubPixel + so[s].x, sy = py * kSubPixel + so[s].y;
        bool in = true;
        for (int i = 0; i < 3; ++i) {
          const int64_t e = a[i] * sx + b[i] * sy + c[i];
          in &= e > 0 || (e == 0 && (owns >> i & 1));
        }
        if (in) return true;
      }
  return false;
}

}  // namespace

void BinSink::append(uint32_t tile, const void* prim, uint8_t flags) {
  BinList& l = lists[(size_t(tile) + layer_tiles) * workers + worker];
  BinBlock* b = l.tail;
  if (!b || b->count == BinBlock::kEntries) {
    BinBlock* nb = arena->alloc_array<BinBlock>(1);
    nb->next = nullptr;
    nb->count = 0;
    if (b) b->next = nb; else l.head = nb;
    l.tail = nb;
    b = nb;
  }
  b->entries[b->count++] = BinEntry{task, flags, prim};
}

const void* BinSink::last_prim(uint32_t tile) const {
  const BinBlock* b = lists[(size_t(tile) + layer_tiles) * workers + worker].tail;
  return b && b->count ? b->entries[b->count - 1].prim : nullptr;
}

int32_t snap_coord(double v) { return snap(v); }

bool setup_triangle(const DrawContext& ctx, const ScreenVertex vin[3], const uint32_t* flat_var, int facing,
                    bool cull_faces, bool polygon, BinSink& sink, const float* point) {
  int32_t X[3], Y[3];
  for (int i = 0; i < 3; ++i) {
    X[i] = snap(vin[i].x);
    Y[i] = snap(vin[i].y);
  }
  const ScreenVertex* v[3] = {&vin[0], &vin[1], &vin[2]};
  return setup_snapped_triangle(ctx, v, X, Y, flat_var, facing, cull_faces, polygon, sink, point);
}

bool setup_snapped_triangle(const DrawContext& ctx, const ScreenVertex* const vin[3], const int32_t X[3],
                            const int32_t Y[3], const uint32_t* flat_var, int facing, bool cull_faces, bool polygon,
                            BinSink& sink, const float* point) {
  // The bounding box does not depend on the vertex order: a triangle between
  // pixel samples (half of a dense mesh's) is dropped before anything else,
  // as setup_prim would drop it.
  const int64_t box[4] = {std::min({X[0], X[1], X[2]}), std::min({Y[0], Y[1], Y[2]}), std::max({X[0], X[1], X[2]}),
                          std::max({Y[0], Y[1], Y[2]})};
  int64_t px[4];
  if (!pixel_bounds(ctx, ctx.viewports[sink.viewport], box, px)) return false;
  int64_t d = (int64_t(X[1]) - X[0]) * (int64_t(Y[2]) - Y[0]) - (int64_t(Y[1]) - Y[0]) * (int64_t(X[2]) - X[0]);
  if (d == 0) return false;
  // Vulkan: a = -1/2 sum(x_i y_i+1 - x_i+1 y_i) > 0 is counter-clockwise; d = -2a here.
  bool ccw = d < 0;
  bool front = facing >= 0 ? facing == 1 : (ctx.state.front_face_clockwise ? !ccw : ccw);
  if (cull_faces) {
    uint8_t cm = uint8_t(ctx.state.cull_mode);
    if ((front && (cm & 1)) || (!front && (cm & 2))) return false;
  }
  // Orient so that area2 > 0: swap vertices 1 and 2.
  int o[3] = {0, 1, 2};
  if (d < 0) {
    o[1] = 2;
    o[2] = 1;
    d = -d;
  }
  int32_t x[3] = {X[o[0]], X[o[1]], X[o[2]]}, y[3] = {Y[o[0]], Y[o[1]], Y[o[2]]};
  const ScreenVertex* v[3] = {vin[o[0]], vin[o[1]], vin[o[2]]};
  return setup_prim_within(ctx, x, y, d, v, flat_var, front, polygon, sink, point, px, nullptr);
}

bool setup_prim(const DrawContext& ctx, const int32_t x[3], const int32_t y[3], int64_t d, const ScreenVertex* const v[3],
                const uint32_t* flat_var, bool front, bool polygon, BinSink& sink, const float* point,
                const int64_t box[4], const LineCoverage* line) {
  // Pixel bounds: pixels with a sample position inside the bounding box,
  // within the primitive's viewport and scissor.
  int64_t px[4];
  if (!pixel_bounds(ctx, ctx.viewports[sink.viewport], box, px)) return false;
  return setup_prim_within(ctx, x, y, d, v, flat_var, front, polygon, sink, point, px, line);
}

namespace {
// setup_prim of a primitive whose pixel bounds `px` (non-empty) are known.
bool setup_prim_within(const DrawContext& ctx, const int32_t x[3], const int32_t y[3], int64_t d,
                       const ScreenVertex* const v[3], const uint32_t* flat_var, bool front, bool polygon, BinSink& sink,
                       const float* point, const int64_t px[4], const LineCoverage* line) {
  const ViewportContext& vpc = ctx.viewports[sink.viewport];
  const int32_t omin = ctx.samples == 1 ? 128 : 32, omax = ctx.samples == 1 ? 128 : 224;
  const int64_t px0 = px[0], py0 = px[1], px1 = px[2], py1 = px[3];

  int32_t edge_a[3], edge_b[3];
  int64_t edge_c[3];
  uint8_t top_left = 0;
  for (int i = 0; i < 3; ++i) {
    // Edge i runs from vertex i+1 to vertex i+2; E_i(vertex i) = area2 > 0.
    const int a = kNext[i], b = kNext[a];
    const int32_t A = -(y[b] - y[a]), B = x[b] - x[a];
    edge_a[i] = A;
    edge_b[i] = B;
    edge_c[i] = -int64_t(A) * x[a] - int64_t(B) * y[a];
    // Top-left rule (y down): a left edge has the interior at +x (A > 0), a top
    // edge is horizontal with the interior at +y (A == 0, B > 0).
    if (A > 0 || (A == 0 && B > 0)) top_left |= uint8_t(1u << i);
  }
  // A triangle whose pixel bounds hold at most 4 samples (most of a dense
  // mesh's) has them tested here, by the rasterizer's rule: one covering none
  // needs no prim, bin entries or tile work.
  if (!line && (px1 - px0 + 1) * (py1 - py0 + 1) * ctx.samples <= 4 &&
      !covers_a_sample(edge_a, edge_b, edge_c, top_left, px0, px1, py0, py1, ctx.samples))
    return false;

  uint32_t vc = ctx.varying_count;
  auto* t = static_cast<TrianglePrim*>(sink.arena->alloc(sizeof(TrianglePrim) + size_t(vc) * 12, 16));
  t->kind = PrimKind::Triangle;
  t->front_facing = front;
  t->ctx = &ctx;
  t->top_left = top_left;
  t->viewport = uint8_t(sink.viewport);
  for (int i = 0; i < 3; ++i) {
    t->x[i] = x[i];
    t->y[i] = y[i];
    t->edge_a[i] = edge_a[i];
    t->edge_b[i] = edge_b[i];
    t->edge_c[i] = edge_c[i];
  }
  t->area2 = d;
  t->point_x = point ? point[0] : 0.0f;
  t->point_y = point ? point[1] : 0.0f;
  t->point_inv_size = point ? point[2] : 0.0f;
  t->layer = sink.layer;
  t->primitive_id = sink.primitive_id;
  t->line = line;
  t->inv_area2 = float(1.0 / double(d));
  t->min_px = int32_t(px0);
  t->max_px = int32_t(px1);
  t->min_py = int32_t(py0);
  t->max_py = int32_t(py1);

  // Depth plane and bias (Vulkan "Depth Bias"): m = max(|dz/dx|, |dz/dy|).
  double z0 = v[0]->z, z1 = v[1]->z, z2 = v[2]->z;
  double bias = 0;
  if (ctx.state.depth_bias_enable && polygon) {
    double fx1 = (x[1] - x[0]) / 256.0, fy1 = (y[1] - y[0]) / 256.0;
    double fx2 = (x[2] - x[0]) / 256.0, fy2 = (y[2] - y[0]) / 256.0;
    double dp = fx1 * fy2 - fy1 * fx2;
    double dzdx = ((z1 - z0) * fy2 - (z2 - z0) * fy1) / dp;
    double dzdy = ((z2 - z0) * fx1 - (z1 - z0) * fx2) / dp;
    double m = std::max(std::fabs(dzdx), std::fabs(dzdy));
    double r = ctx.depth_float ? float_depth_r(std::max({std::fabs(z0), std::fabs(z1), std::fabs(z2)})) : ctx.depth_r;
    bias = m * ctx.state.depth_bias_slope + r * ctx.state.depth_bias_constant;
    float cl = ctx.state.depth_bias_clamp;
    if (cl > 0) bias = std::min(bias, double(cl));
    else if (cl < 0) bias = std::max(bias, double(cl));
  }
  t->z0 = float(z0 + bias);
  t->dz1 = float(z1 - z0);
  t->dz2 = float(z2 - z0);
  float zlo = float(std::min({z0, z1, z2}) + bias), zhi = float(std::max({z0, z1, z2}) + bias);
  t->zmin = std::clamp(zlo, vpc.depth_min, vpc.depth_max);
  t->zmax = std::clamp(zhi, vpc.depth_min, vpc.depth_max);
  if (line) {
    // Line fragments may lie past the ends (t < 0 or > 1): no depth range.
    t->zmin = vpc.depth_min;
    t->zmax = vpc.depth_max;
  }
  for (int i = 0; i < 3; ++i) t->inv_w[i] = float(v[i]->inv_w);

  uint32_t* out = t->varyings();
  const Varying* vary = ctx.state.interface.varyings;
  for (uint32_t c = 0; c < vc; ++c) {
    if (vary[c].interpolation == Interpolation::Flat) {
      out[c * 3] = flat_var[c];
      out[c * 3 + 1] = 0;
      out[c * 3 + 2] = 0;
    } else {
      float a, b1, b2;
      std::memcpy(&a, &v[0]->var[c], 4);
      std::memcpy(&b1, &v[1]->var[c], 4);
      std::memcpy(&b2, &v[2]->var[c], 4);
      float d1 = b1 - a, d2 = b2 - a;
      std::memcpy(&out[c * 3], &a, 4);
      std::memcpy(&out[c * 3 + 1], &d1, 4);
      std::memcpy(&out[c * 3 + 2], &d2, 4);
    }
  }

  // Binning: every tile of the bounding box, minus those an edge rejects whole.
  const TileGrid& g = *sink.grid;
  int32_t tx0 = (int32_t(px0) - g.x0) >> kTileShift, tx1 = (int32_t(px1) - g.x0) >> kTileShift;
  int32_t ty0 = (int32_t(py0) - g.y0) >> kTileShift, ty1 = (int32_t(py1) - g.y0) >> kTileShift;
  bool test_edges = tx1 > tx0 && ty1 > ty0;
  // The edges that bound the coverage: a line's own, else the triangle's.
  int64_t ea[4], eb[4], ec[4];
  const int ne = line ? 4 : 3;
  const uint8_t owns = line ? line->owns : t->top_left;
  for (int i = 0; i < ne; ++i) {
    ea[i] = line ? line->a[i] : t->edge_a[i];
    eb[i] = line ? line->b[i] : t->edge_b[i];
    ec[i] = line ? line->c[i] : t->edge_c[i];
  }
  for (int32_t ty = ty0; ty <= ty1; ++ty) {
    for (int32_t tx = tx0; tx <= tx1; ++tx) {
      if (test_edges) {
        int64_t sx0 = int64_t(g.x0 + tx * kTileSize) * kSubPixel + omin;
        int64_t sy0 = int64_t(g.y0 + ty * kTileSize) * kSubPixel + omin;
        int64_t sx1 = sx0 + (kTileSize - 1) * kSubPixel + (omax - omin);
        int64_t sy1 = sy0 + (kTileSize - 1) * kSubPixel + (omax - omin);
        bool out_of_tile = false;
        for (int i = 0; i < ne && !out_of_tile; ++i) {
          int64_t e = ea[i] * (ea[i] > 0 ? sx1 : sx0) + eb[i] * (eb[i] > 0 ? sy1 : sy0) + ec[i];
          if (e < 0 || (e == 0 && !(owns & (1u << i)))) out_of_tile = true;
        }
        if (out_of_tile) continue;
      }
      const uint32_t tile = uint32_t(ty) * g.cols + uint32_t(tx);
      uint8_t flags = ctx.must_run ? kMustRun : 0;
      if (ctx.opaque && !line) {
        // The tile's pixels inside the render area; the primitive's clip rectangle must hold them all.
        const int32_t rx0 = std::max(g.x0 + tx * kTileSize, g.area_x0), ry0 = std::max(g.y0 + ty * kTileSize, g.area_y0);
        const int32_t rx1 = std::min(g.x0 + (tx + 1) * kTileSize, g.area_x1) - 1;
        const int32_t ry1 = std::min(g.y0 + (ty + 1) * kTileSize, g.area_y1) - 1;
        if (vpc.clip_x0 <= rx0 && vpc.clip_y0 <= ry0 && vpc.clip_x1 > rx1 && vpc.clip_y1 > ry1) {
          const SampleRect r{int64_t(rx0) * kSubPixel + omin, int64_t(ry0) * kSubPixel + omin,
                             int64_t(rx1) * kSubPixel + omax, int64_t(ry1) * kSubPixel + omax};
          // Pixel bounds first (a box holding r's samples holds its pixels
          // within the clip rectangle): small triangles fail there cheaply.
          auto spans = [&](int32_t x0, int32_t y0, int32_t x1, int32_t y1) {
            return x0 <= rx0 && y0 <= ry0 && x1 >= rx1 && y1 >= ry1;
          };
          const auto* prev = static_cast<const TrianglePrim*>(sink.last_prim(tile));
          if (spans(t->min_px, t->min_py, t->max_px, t->max_py) && covers(*t, r)) flags |= kCoversTile;
          else if (prev && prev->kind == PrimKind::Triangle && prev->ctx == &ctx && !prev->line && prev->viewport == t->viewport &&
                   spans(std::min(prev->min_px, t->min_px), std::min(prev->min_py, t->min_py), std::max(prev->max_px, t->max_px),
                         std::max(prev->max_py, t->max_py)) &&
                   pair_covers(*prev, *t, r))
            flags |= kCoversTileWithPrevious;
        }
      }
      sink.append(tile, t, flags);
    }
  }
  return true;
}
}  // namespace

}  // namespace mosaic::raster::detail
