// Clipping in homogeneous space (Vulkan clip volume: -w <= x, y <= w,
// 0 <= z <= w). Near and far are clipped exactly unless depth clipping is off
// (DrawState::depth_clip: depth clamp, or VK_EXT_depth_clip_enable);
// x and y only against the guard band, which is as wide as the fixed-point
// range allows, so most triangles are never clipped in x/y. A w > 0 plane
// keeps w <= 0 from ever reaching setup. Then the transform of the primitive's
// viewport (BinSink::viewport, which also gave the guard band), and the
// primitive goes to setup as triangles (lines to line setup, points as
// squares, polygon modes as their edges or vertices). Written clip distances
// (gl_ClipDistance) are further planes: inside where the distance is >= 0,
// interpolated linearly along clipped edges like the position.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "raster/draw_internal.h"

namespace mosaic::raster::detail {
namespace {

constexpr int kMaxPolygon = 16;
constexpr double kMinW = 1e-30;

struct Vert {
  double p[4];
  double d[kMaxClipDistances];  // clip distances (0 when not written)
  float v[kMaxVaryingComponents];
};

// Inside: a . p >= 0, or for a user plane, clip distance `user` >= 0.
struct Plane {
  double a[4];
  int user = -1;
};

struct ClipSetup {
  Plane planes[7 + kMaxClipDistances];
  int count = 0;
};

// The planes a primitive with vertices `p` (clip distances `clip`, or null)
// needs in viewport `vp` (its guard band); false when it is trivially outside.
bool choose_planes(const DrawContext& ctx, const Viewport& vp, const double (*p)[4], const float* const* clip, int n,
                   ClipSetup& cs) {
  const bool clip_z = ctx.state.depth_clip;
  // Trivial reject against the view volume.
  auto all_out = [&](auto f) {
    for (int i = 0; i < n; ++i)
      if (!f(p[i])) return false;
    return true;
  };
  if (all_out([](const double* q) { return q[0] > q[3]; }) || all_out([](const double* q) { return q[0] < -q[3]; }) ||
      all_out([](const double* q) { return q[1] > q[3]; }) || all_out([](const double* q) { return q[1] < -q[3]; }) ||
      all_out([](const double* q) { return q[3] <= 0; }))
    return false;
  if (clip_z && (all_out([](const double* q) { return q[2] < 0; }) || all_out([](const double* q) { return q[2] > q[3]; })))
    return false;
  if (clip) {
    for (int k = 0; k < int(kMaxClipDistances); ++k) {
      int out = 0;
      for (int i = 0; i < n; ++i) out += clip[i][k] < 0;
      if (out == n) return false;
      if (out) cs.planes[cs.count++] = Plane{{0, 0, 0, 0}, k};
    }
  }
  auto add = [&](double a, double b, double c, double d) {
    for (int i = 0; i < n; ++i) {
      if (a * p[i][0] + b * p[i][1] + c * p[i][2] + d * p[i][3] < 0) {
        cs.planes[cs.count++] = Plane{{a, b, c, d}};
        return;
      }
    }
  };
  if (clip_z) {
    add(0, 0, 1, 0);   // near: z >= 0
    add(0, 0, -1, 1);  // far: z <= w
  }
  // Guard band in NDC: the screen position must stay within +-2^kGuardBits pixels.
  double g = double(1 << kGuardBits);
  auto band = [&](double o, double half, int axis) {
    if (half == 0) return;
    double lo = (-g - o) / half, hi = (g - o) / half;
    if (lo > hi) std::swap(lo, hi);
    double a[4] = {0, 0, 0, 0};
    a[axis] = -1;
    a[3] = hi;  // hi * w - x >= 0
    add(a[0], a[1], a[2], a[3]);
    a[axis] = 1;
    a[3] = -lo;  // x - lo * w >= 0
    add(a[0], a[1], a[2], a[3]);
  };
  band(double(vp.x) + double(vp.width) * 0.5, double(vp.width) * 0.5, 0);
  band(double(vp.y) + double(vp.height) * 0.5, double(vp.height) * 0.5, 1);
  // w > 0 (only matters when near clipping is off or the guard band planes are degenerate).
  for (int i = 0; i < n; ++i)
    if (p[i][3] < kMinW) {
      cs.planes[cs.count++] = Plane{{0, 0, 0, 1}};
      break;
    }
  return true;
}

double dist(const Plane& pl, const Vert& v) {
  if (pl.user >= 0) return v.d[pl.user];
  const double* p = v.p;
  double d = pl.a[0] * p[0] + pl.a[1] * p[1] + pl.a[2] * p[2] + pl.a[3] * p[3];
  return pl.a[3] == 1 && pl.a[0] == 0 && pl.a[1] == 0 && pl.a[2] == 0 ? d - kMinW : d;
}

// Point between inside vertex `in` and outside vertex `out`. It depends only
// on (in, out), so a shared edge is clipped identically by both triangles. It
// starts from the nearer end: with t close to 1, in + t·(out - in) would lose
// the small offset from `out` (w of 1e-7 against 1e5 misplaces the point by
// pixels), while out + (1 - t)·(in - out) with 1 - t computed directly keeps it.
void intersect(const Vert& in, double din, const Vert& out, double dout, uint32_t vc, Vert& r) {
  const double t = din / (din - dout), s = -dout / (din - dout);  // s = 1 - t
  const Vert& a = t <= 0.5 ? in : out;
  const Vert& b = t <= 0.5 ? out : in;
  const double f = t <= 0.5 ? t : s;
  for (int k = 0; k < 4; ++k) r.p[k] = a.p[k] + f * (b.p[k] - a.p[k]);
  for (uint32_t k = 0; k < kMaxClipDistances; ++k) r.d[k] = a.d[k] + f * (b.d[k] - a.d[k]);
  const float ff = float(f);
  for (uint32_t c = 0; c < vc; ++c) r.v[c] = a.v[c] + ff * (b.v[c] - a.v[c]);
}

int clip_polygon(const ClipSetup& cs, Vert* a, Vert* b, int n, uint32_t vc, Vert*& result) {
  Vert* src = a;
  Vert* dst = b;
  for (int pi = 0; pi < cs.count && n > 0; ++pi) {
    const Plane& pl = cs.planes[pi];
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Vert& p = src[i];
      const Vert& q = src[(i + 1) % n];
      double dp = dist(pl, p), dq = dist(pl, q);
      if (dp >= 0) {
        if (m < kMaxPolygon) dst[m++] = p;
        if (dq < 0 && m < kMaxPolygon) intersect(p, dp, q, dq, vc, dst[m++]);
      } else if (dq >= 0 && m < kMaxPolygon) {
        intersect(q, dq, p, dp, vc, dst[m++]);
      }
    }
    std::swap(src, dst);
    n = m;
  }
  result = src;
  return n;
}

ScreenVertex project(const Viewport& vp, const double p[4], const uint32_t* var) {
  double iw = 1.0 / p[3];
  ScreenVertex s;
  s.x = double(vp.x) + double(vp.width) * 0.5 + double(vp.width) * 0.5 * (p[0] * iw);
  s.y = double(vp.y) + double(vp.height) * 0.5 + double(vp.height) * 0.5 * (p[1] * iw);
  s.z = double(vp.min_depth) + (double(vp.max_depth) - double(vp.min_depth)) * (p[2] * iw);
  s.inv_w = iw;
  s.var = var;
  return s;
}

ScreenVertex project(const Viewport& vp, const Vert& v) { return project(vp, v.p, reinterpret_cast<const uint32_t*>(v.v)); }

// Every vertex inside the view volume (and w >= kMinW), with a viewport well
// inside the guard band: choose_planes would then choose no plane, so the
// primitive needs neither clipping nor its vertices' copies (most triangles
// of a scene take this path).
bool viewport_within_guard_band(const Viewport& vp) {
  const double g = double(1 << (kGuardBits - 1));
  return std::fabs(double(vp.x)) + std::fabs(double(vp.width)) <= g &&
         std::fabs(double(vp.y)) + std::fabs(double(vp.height)) <= g;
}

// The vertices' part of inside_view_volume.
bool vertices_inside(const DrawContext& ctx, const double (*p)[4], int n) {
  const bool clip_z = ctx.state.depth_clip;
  for (int i = 0; i < n; ++i) {
    const double* q = p[i];
    if (!(q[3] >= kMinW && q[0] <= q[3] && -q[0] <= q[3] && q[1] <= q[3] && -q[1] <= q[3])) return false;
    if (clip_z && !(q[2] >= 0 && q[2] <= q[3])) return false;
  }
  return true;
}

bool inside_view_volume(const DrawContext& ctx, const Viewport& vp, const double (*p)[4], int n) {
  return viewport_within_guard_band(vp) && vertices_inside(ctx, p, n);
}

bool finite4(const float* p) {
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(p[k])) return false;
  return true;
}

void load(Vert& v, const float* pos, const uint32_t* var, const float* clip, uint32_t vc) {
  for (int k = 0; k < 4; ++k) v.p[k] = pos[k];
  for (uint32_t k = 0; k < kMaxClipDistances; ++k) v.d[k] = clip ? clip[k] : 0.0;
  std::memcpy(v.v, var, vc * 4);
}

// Line segment a-b in screen space, in the line state's mode (line_setup.cpp).
bool emit_line(const DrawContext& ctx, const ScreenVertex& a, const ScreenVertex& b, const uint32_t* flat, int facing,
               bool polygon, BinSink& sink) {
  return setup_line(ctx, a, b, flat, facing < 0 ? 1 : facing, polygon, sink);
}

// A point as the spec's square of side `size` centred on it: two triangles,
// so the top-left rule decides samples on its sides.
bool emit_point(const DrawContext& ctx, const ScreenVertex& p, const uint32_t* flat, int facing, bool polygon,
                float size, BinSink& sink) {
  const double h = 0.5 * double(size);
  const float sprite[3] = {float(p.x), float(p.y), 1.0f / size};
  ScreenVertex q[4] = {p, p, p, p};
  q[0].x -= h; q[0].y -= h;
  q[1].x += h; q[1].y -= h;
  q[2].x += h; q[2].y += h;
  q[3].x -= h; q[3].y += h;
  ScreenVertex t0[3] = {q[0], q[1], q[2]}, t1[3] = {q[0], q[2], q[3]};
  int f = facing < 0 ? 1 : facing;
  bool r0 = setup_triangle(ctx, t0, flat, f, false, polygon, sink, sprite);
  bool r1 = setup_triangle(ctx, t1, flat, f, false, polygon, sink, sprite);
  return r0 || r1;
}

// gl_PointSize within pointSizeRange (NaN gives the smallest).
float clamp_point_size(float size) {
  return size >= kMinPointSize ? (size <= kMaxPointSize ? size : kMaxPointSize) : kMinPointSize;
}

// A point is discarded whole when its vertex is outside the clip volume (or a
// clip distance is negative).
bool point_inside(const DrawContext& ctx, const float* pos, const float* clip) {
  bool inside = finite4(pos) && pos[3] > 0 && pos[0] >= -pos[3] && pos[0] <= pos[3] && pos[1] >= -pos[3] &&
                pos[1] <= pos[3] && (!ctx.state.depth_clip || (pos[2] >= 0 && pos[2] <= pos[3]));
  for (uint32_t k = 0; clip && k < kMaxClipDistances; ++k) inside = inside && !(clip[k] < 0);
  return inside;
}

}  // namespace

void project_vertices(const DrawContext& ctx, const Viewport& vp, const float* pos, const uint32_t* var, uint32_t vc,
                      uint32_t count, ProjectedVertex* out) {
  const bool band = viewport_within_guard_band(vp);  // inside_view_volume's test of the viewport, once
  for (uint32_t i = 0; i < count; ++i) {
    const float* q = pos + size_t(i) * 4;
    const double p[1][4] = {{q[0], q[1], q[2], q[3]}};
    ProjectedVertex& o = out[i];
    o.inside = band && finite4(q) && vertices_inside(ctx, p, 1);
    if (!o.inside) continue;
    o.sv = project(vp, p[0], var + size_t(i) * vc);
    o.x = snap_coord(o.sv.x);
    o.y = snap_coord(o.sv.y);
  }
}

bool process_projected_triangle(const DrawContext& ctx, const ProjectedVertex* const pv[3], const uint32_t* flat,
                                BinSink& sink) {
  if (!(pv[0]->inside && pv[1]->inside && pv[2]->inside)) return false;
  // What process_triangle does for such a triangle, from the per-vertex results.
  RenderStats& st = *sink.stats;
  st.primitives_in++;
  if (sink.query) sink.query->clip_primitives++;
  const ScreenVertex* sv[3] = {&pv[0]->sv, &pv[1]->sv, &pv[2]->sv};
  const int32_t x[3] = {pv[0]->x, pv[1]->x, pv[2]->x}, y[3] = {pv[0]->y, pv[1]->y, pv[2]->y};
  if (!setup_snapped_triangle(ctx, sv, x, y, flat, -1, true, true, sink)) st.primitives_culled++;
  return true;
}

void process_triangle(const DrawContext& ctx, const PrimInput& in, BinSink& sink) {
  const ProjectedVertex* const* pv = in.projected;
  if (pv[0] && ctx.state.polygon_mode == PolygonMode::Fill && !in.clip[0] &&
      process_projected_triangle(ctx, pv, in.var[in.provoking], sink))
    return;
  RenderStats& st = *sink.stats;
  st.primitives_in++;
  uint32_t vc = ctx.varying_count;
  for (int i = 0; i < 3; ++i)
    if (!finite4(in.pos[i])) { st.primitives_culled++; return; }
  Vert bufa[kMaxPolygon], bufb[kMaxPolygon];
  double p[3][4];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) p[i][k] = in.pos[i][k];
  const Viewport& vp = ctx.viewports[sink.viewport].vp;
  const uint32_t* flat = in.var[in.provoking];
  ScreenVertex sv[kMaxPolygon];
  int n = 3;
  if (!in.clip[0] && inside_view_volume(ctx, vp, p, 3)) {
    if (sink.query) sink.query->clip_primitives++;
    for (int i = 0; i < 3; ++i) sv[i] = project(vp, p[i], in.var[i]);
  } else {
    ClipSetup cs;
    if (!choose_planes(ctx, vp, p, in.clip[0] ? in.clip : nullptr, 3, cs)) { st.primitives_culled++; return; }
    Vert* poly = bufa;
    for (int i = 0; i < 3; ++i) load(bufa[i], in.pos[i], in.var[i], in.clip[i], vc);
    if (cs.count) {
      st.primitives_clipped++;
      n = clip_polygon(cs, bufa, bufb, 3, vc, poly);
    }
    if (n < 3) { st.primitives_culled++; return; }
    if (sink.query) sink.query->clip_primitives++;
    for (int i = 0; i < n; ++i) sv[i] = project(vp, poly[i]);
  }
  bool any = false;
  PolygonMode mode = ctx.state.polygon_mode;
  if (mode == PolygonMode::Fill) {
    for (int i = 1; i + 1 < n; ++i) {
      ScreenVertex t[3] = {sv[0], sv[i], sv[i + 1]};
      any |= setup_triangle(ctx, t, flat, -1, true, true, sink);
    }
  } else {
    // Facing of the whole polygon from its signed area (shoelace).
    double a2 = 0;
    for (int i = 0; i < n; ++i) a2 += sv[i].x * sv[(i + 1) % n].y - sv[(i + 1) % n].x * sv[i].y;
    if (a2 == 0) { st.primitives_culled++; return; }
    bool ccw = a2 < 0;  // y down
    bool front = ctx.state.front_face_clockwise ? !ccw : ccw;
    uint8_t cm = uint8_t(ctx.state.cull_mode);
    if ((front && (cm & 1)) || (!front && (cm & 2))) { st.primitives_culled++; return; }
    if (mode == PolygonMode::Line) {
      for (int i = 0; i < n; ++i) any |= emit_line(ctx, sv[i], sv[(i + 1) % n], flat, front ? 1 : 0, true, sink);
    } else {
      // Polygon mode POINT: the triangle's own vertices, each clipped as a
      // point (not the clipped polygon's), of their gl_PointSize.
      for (int i = 0; i < 3; ++i) {
        if (!point_inside(ctx, in.pos[i], in.clip[i])) continue;
        Vert v;
        load(v, in.pos[i], in.var[i], in.clip[i], vc);
        any |= emit_point(ctx, project(vp, v), flat, front ? 1 : 0, true, clamp_point_size(in.point_size[i]), sink);
      }
    }
  }
  if (!any) st.primitives_culled++;
}

void process_line(const DrawContext& ctx, const float* const pos[2], const uint32_t* const var[2],
                  const float* const clip[2], uint32_t provoking, BinSink& sink) {
  RenderStats& st = *sink.stats;
  st.primitives_in++;
  uint32_t vc = ctx.varying_count;
  if (!finite4(pos[0]) || !finite4(pos[1])) { st.primitives_culled++; return; }
  double p[2][4];
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 4; ++k) p[i][k] = pos[i][k];
  const Viewport& vp = ctx.viewports[sink.viewport].vp;
  ClipSetup cs;
  if (!choose_planes(ctx, vp, p, clip[0] ? clip : nullptr, 2, cs)) { st.primitives_culled++; return; }
  Vert v[2];
  load(v[0], pos[0], var[0], clip[0], vc);
  load(v[1], pos[1], var[1], clip[1], vc);
  if (cs.count) st.primitives_clipped++;
  for (int pi = 0; pi < cs.count; ++pi) {
    double d0 = dist(cs.planes[pi], v[0]), d1 = dist(cs.planes[pi], v[1]);
    if (d0 < 0 && d1 < 0) { st.primitives_culled++; return; }
    if (d0 < 0) { Vert r; intersect(v[1], d1, v[0], d0, vc, r); v[0] = r; }
    else if (d1 < 0) { Vert r; intersect(v[0], d0, v[1], d1, vc, r); v[1] = r; }
  }
  if (sink.query) sink.query->clip_primitives++;
  ScreenVertex a = project(vp, v[0]), b = project(vp, v[1]);
  if (!emit_line(ctx, a, b, var[provoking], 1, false, sink)) st.primitives_culled++;
}

void process_point(const DrawContext& ctx, const float* pos, const uint32_t* var, const float* clip, float size,
                   BinSink& sink) {
  RenderStats& st = *sink.stats;
  st.primitives_in++;
  uint32_t vc = ctx.varying_count;
  if (!point_inside(ctx, pos, clip)) { st.primitives_culled++; return; }
  if (sink.query) sink.query->clip_primitives++;
  Vert v;
  load(v, pos, var, clip, vc);
  ScreenVertex s = project(ctx.viewports[sink.viewport].vp, v);
  if (!emit_point(ctx, s, var, 1, false, clamp_point_size(size), sink)) st.primitives_culled++;
}

}  // namespace mosaic::raster::detail
