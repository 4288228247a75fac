// Line segment setup (Vulkan "Line Segments"): the coverage of each line
// rasterization mode as four exact edge functions on the snapped end points,
// and one interpolation triangle whose barycentrics give the spec's
// t = (p - a).(b - a) / |b - a|^2 for every mode.
//  - Rectangular, and Default (strictLines): the rectangle of width w
//    centred on the segment (the offset, normal to it, is snapped once, so
//    the sides stay parallel).
//  - Bresenham: the diamond-exit rule. Its fragments are those between the
//    segment's two lines at +-w/2 along the minor axis (w rounded to an
//    integer), where the top-left rule on those lines is exactly the spec's
//    (eps, eps^2) perturbation of the end points, in the columns (rows for
//    y-major) between the first and last fragment the rule produces, which
//    are found by testing the pixels around each end point.
#include <algorithm>
#include <cmath>

#include "raster/draw_internal.h"

namespace mosaic::raster::detail {
namespace {

// A value v + e1*eps + e2*eps^2 for an infinitesimal eps (the spec's
// perturbation), compared lexicographically.
struct Eps {
  __int128 v;
  int64_t e1, e2;
};
inline int cmp(const Eps& a, const Eps& b) {
  if (a.v != b.v) return a.v < b.v ? -1 : 1;
  if (a.e1 != b.e1) return a.e1 < b.e1 ? -1 : 1;
  if (a.e2 != b.e2) return a.e2 < b.e2 ? -1 : 1;
  return 0;
}
inline Eps add(const Eps& a, const Eps& b) { return {a.v + b.v, a.e1 + b.e1, a.e2 + b.e2}; }
inline Eps neg(const Eps& a) { return {-a.v, -a.e1, -a.e2}; }
inline Eps abs_eps(const Eps& a) { return cmp(a, Eps{0, 0, 0}) < 0 ? neg(a) : a; }

// The diamond-exit rule for pixel (px, py) and the segment a -> b (1/256
// pixel units), both end points moved by -(eps, eps^2): the segment meets the
// open diamond |x - xc| + |y - yc| < 1/2 and b is not inside it. Moving the
// segment by -(eps, eps^2) is moving the diamond by +(eps, eps^2). The
// segment meets the convex diamond unless one of the axes (1, 1), (1, -1) or
// the segment's normal separates them.
bool diamond_exit_produces(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px, int64_t py) {
  const int64_t cx = px * kSubPixel + kSubPixel / 2, cy = py * kSubPixel + kSubPixel / 2;
  const Eps half{kSubPixel / 2, 0, 0};
  // b inside the moved diamond: |bx - cx - eps| + |by - cy - eps^2| < 1/2.
  const Eps ex{bx - cx, -1, 0}, ey{by - cy, 0, -1};
  if (cmp(add(abs_eps(ex), abs_eps(ey)), half) < 0) return false;
  // Axes (1, 1) and (1, -1): the segment's interval [s0, s1] against the
  // diamond's open interval centre +- 1/2.
  auto overlaps = [&](int64_t kx, int64_t ky) {
    const __int128 sa = __int128(kx) * ax + __int128(ky) * ay, sb = __int128(kx) * bx + __int128(ky) * by;
    const Eps c{__int128(kx) * cx + __int128(ky) * cy, kx, ky};
    const Eps s0{std::min(sa, sb), 0, 0}, s1{std::max(sa, sb), 0, 0};
    return cmp(s1, add(c, neg(half))) > 0 && cmp(s0, add(c, half)) < 0;
  };
  if (!overlaps(1, 1) || !overlaps(1, -1)) return false;
  // The normal n = (-dy, dx): the segment is one value, strictly inside the
  // diamond's extent n.c +- |n|_inf / 2.
  const int64_t nx = -(by - ay), ny = bx - ax;
  const Eps s{__int128(nx) * ax + __int128(ny) * ay, 0, 0};
  const Eps c{__int128(nx) * cx + __int128(ny) * cy, nx, ny};
  const Eps r{__int128(std::max(std::llabs(nx), std::llabs(ny))) * (kSubPixel / 2), 0, 0};
  return cmp(s, add(c, neg(r))) > 0 && cmp(s, add(c, r)) < 0;
}

inline int64_t floor_px(int64_t v) { return v >> kSubPixelBits; }

// The first and last major-axis pixel index (columns when x-major) of the
// fragments the diamond-exit rule produces for a -> b; false when none.
// Only the pixels around the end points need testing: every column (row)
// strictly between them is produced.
bool bresenham_span(int64_t ax, int64_t ay, int64_t bx, int64_t by, bool x_major, int64_t& lo, int64_t& hi) {
  const int64_t ma = x_major ? ax : ay, mb = x_major ? bx : by;  // major coordinates
  const int64_t na = x_major ? ay : ax, nb = x_major ? by : bx;  // minor coordinates
  bool any = false;
  lo = INT64_MAX;
  hi = INT64_MIN;
  for (int64_t end : {ma, mb}) {
    for (int64_t m = floor_px(end) - 1; m <= floor_px(end) + 1; ++m) {
      // The segment's minor coordinate at the pixel centre; the rule can only
      // produce the pixels next to it.
      const double t = double(m * kSubPixel + kSubPixel / 2 - ma) / double(mb - ma);
      const int64_t n0 = int64_t(std::floor((double(na) + t * double(nb - na)) / double(kSubPixel)));
      for (int64_t n = n0 - 1; n <= n0 + 1; ++n) {
        const bool hit = x_major ? diamond_exit_produces(ax, ay, bx, by, m, n) : diamond_exit_produces(ax, ay, bx, by, n, m);
        if (!hit) continue;
        any = true;
        lo = std::min(lo, m);
        hi = std::max(hi, m);
      }
    }
  }
  return any;
}

// Edge P -> Q: E(p) = (Q - P) x (p - P), positive to the same side as the
// triangles' (setup.cpp); top-left ownership as there.
void set_edge(LineCoverage& c, int i, int64_t px, int64_t py, int64_t qx, int64_t qy) {
  c.a[i] = -(qy - py);
  c.b[i] = qx - px;
  c.c[i] = -c.a[i] * px - c.b[i] * py;
}

}  // namespace

bool setup_line(const DrawContext& ctx, const ScreenVertex& va, const ScreenVertex& vb, const uint32_t* flat_var,
                int facing, bool polygon, BinSink& sink) {
  const int64_t ax = snap_coord(va.x), ay = snap_coord(va.y), bx = snap_coord(vb.x), by = snap_coord(vb.y);
  const int64_t dx = bx - ax, dy = by - ay;
  if (dx == 0 && dy == 0) return false;
  const LineState& ls = ctx.state.line;
  const float w = ls.width >= kMinLineWidth ? std::min(ls.width, kMaxLineWidth) : kMinLineWidth;  // NaN: 1
  const bool x_major = std::llabs(dx) >= std::llabs(dy);
  // The offset o of the sides: a - o -> b - o and b + o -> a + o.
  int64_t ox = 0, oy = 0;
  if (ls.mode != LineMode::Bresenham) {
    const double len = std::sqrt(double(dx) * double(dx) + double(dy) * double(dy));
    const double h = double(w) * 0.5 * double(kSubPixel) / len;
    ox = int64_t(std::nearbyint(-double(dy) * h));
    oy = int64_t(std::nearbyint(double(dx) * h));
  } else {
    // Bresenham: the integer width's half along the minor axis (x-major when |dx| >= |dy|).
    const int64_t h = int64_t(std::max(1.0, std::floor(double(w) + 0.5))) * (kSubPixel / 2);
    (x_major ? oy : ox) = h;
  }
  const int64_t qx[4] = {ax - ox, bx - ox, bx + ox, ax + ox}, qy[4] = {ay - oy, by - oy, by + oy, ay + oy};
  auto* cov = static_cast<LineCoverage*>(sink.arena->alloc(sizeof(LineCoverage), 16));
  for (int i = 0; i < 4; ++i) set_edge(*cov, i, qx[i], qy[i], qx[(i + 1) & 3], qy[(i + 1) & 3]);
  // Orientation: the interior is where the edges are positive.
  const __int128 area = __int128(qx[1] - qx[0]) * (qy[2] - qy[0]) - __int128(qy[1] - qy[0]) * (qx[2] - qx[0]);
  if (area == 0) return false;
  if (area < 0)
    for (int i = 0; i < 4; ++i) {
      cov->a[i] = -cov->a[i];
      cov->b[i] = -cov->b[i];
      cov->c[i] = -cov->c[i];
    }
  int64_t box[4] = {std::min({qx[0], qx[1], qx[2], qx[3]}), std::min({qy[0], qy[1], qy[2], qy[3]}),
                    std::max({qx[0], qx[1], qx[2], qx[3]}), std::max({qy[0], qy[1], qy[2], qy[3]})};
  cov->center_only = ls.mode == LineMode::Bresenham;
  if (ls.mode == LineMode::Bresenham) {
    // The column (row) range of the segment moved by -(w - 1)/2 along the
    // minor axis, whose width-1 fragments are the first of each column of w.
    const int64_t s = (x_major ? oy : ox) - kSubPixel / 2;
    const int64_t sax = x_major ? ax : ax - s, say = x_major ? ay - s : ay;
    const int64_t sbx = x_major ? bx : bx - s, sby = x_major ? by - s : by;
    int64_t lo, hi;
    if (!bresenham_span(sax, say, sbx, sby, x_major, lo, hi)) return false;
    // Edges 1 and 3 (the ends) become the range's pixel borders, which no
    // pixel centre lies on.
    const int64_t e0 = lo * kSubPixel, e1 = (hi + 1) * kSubPixel;
    for (int i : {1, 3}) {
      const bool low_end = i == 3 ? (x_major ? dx > 0 : dy > 0) : (x_major ? dx < 0 : dy < 0);
      const int64_t sign = low_end ? 1 : -1, border = low_end ? e0 : e1;
      cov->a[i] = x_major ? sign : 0;
      cov->b[i] = x_major ? 0 : sign;
      cov->c[i] = -sign * border;
    }
    // The box: the range along the major axis, a pixel more along the minor.
    (x_major ? box[0] : box[1]) = e0;
    (x_major ? box[2] : box[3]) = e1;
    (x_major ? box[1] : box[0]) -= kSubPixel;
    (x_major ? box[3] : box[2]) += kSubPixel;
  }
  cov->owns = 0;
  for (int i = 0; i < 4; ++i)
    if (cov->a[i] > 0 || (cov->a[i] == 0 && cov->b[i] > 0)) cov->owns |= uint8_t(1u << i);
  // The interpolation triangle a, b, a + (-dy, dx) (area2 = dx^2 + dy^2 > 0).
  const int32_t tx[3] = {int32_t(ax), int32_t(bx), int32_t(ax - dy)}, ty[3] = {int32_t(ay), int32_t(by), int32_t(ay + dx)};
  const ScreenVertex* v[3] = {&va, &vb, &va};
  return setup_prim(ctx, tx, ty, dx * dx + dy * dy, v, flat_var, facing != 0, polygon, sink, nullptr, box, cov);
}

}  // namespace mosaic::raster::detail
