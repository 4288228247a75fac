// Tessellation primitive generation (spec "Tessellation"): levels are clamped
// and rounded per spacing, edges subdivided, and the domain filled ring by
// ring. Every triangle is built counter-clockwise in (u right, v up); the
// winding the execution mode and domain origin ask for is applied at the end.
// The triangulation between rings is the spec's implementation-dependent
// part: here a merge of the two rings' edge points by their position along
// the edge, which is deterministic and leaves no gaps.
#include "raster/tessellator.h"

#include <algorithm>
#include <cmath>

namespace mosaic::raster {

uint32_t tess_segments(float level, TessSpacing spacing, float* clamped) {
  const float lo = spacing == TessSpacing::FractionalEven ? 2.0f : 1.0f;
  const float hi = spacing == TessSpacing::FractionalOdd ? kMaxTessLevel - 1.0f : kMaxTessLevel;
  const float f = std::isnan(level) ? lo : std::clamp(level, lo, hi);
  if (clamped) *clamped = f;
  uint32_t n = uint32_t(std::ceil(f));
  if (spacing == TessSpacing::FractionalEven && n % 2) ++n;
  if (spacing == TessSpacing::FractionalOdd && n % 2 == 0) ++n;
  return n;
}

void tess_subdivide(float f, uint32_t n, TessSpacing spacing, float* p) {
  p[0] = 0.0f;
  p[n] = 1.0f;
  if (n < 2) return;
  const bool fractional = spacing != TessSpacing::Equal && f < float(n);
  // Relative length t of the two short segments; full ones are L, short ones t * L.
  const double t = fractional ? (double(f) - double(n) + 2.0) / 2.0 : 1.0;
  const double full = 1.0 / (double(n) - 2.0 + 2.0 * t);
  // The short segment of the first half: beside the middle point (even n) or
  // beside the middle segment (odd n).
  const uint32_t short_seg = n % 2 == 0 ? n / 2 - 1 : (n - 3) / 2;
  double at = 0.0;
  for (uint32_t i = 1; i <= n / 2; ++i) {
    const uint32_t seg = i - 1;
    at += fractional && seg == short_seg ? t * full : full;
    p[i] = spacing == TessSpacing::Equal || !fractional ? float(double(i) / double(n)) : float(at);
  }
  if (n % 2 == 0) p[n / 2] = 0.5f;
  for (uint32_t i = 1; i <= n / 2; ++i) p[n - i] = 1.0f - p[i];
}

namespace {

struct Builder {
  Tessellation& t;
  uint32_t point(float u, float v, float w) {
    t.coord.push_back(u);
    t.coord.push_back(v);
    t.coord.push_back(w);
    return t.point_count() - 1;
  }
  const float* at(uint32_t i) const { return &t.coord[size_t(i) * 3]; }
  void tri(uint32_t a, uint32_t b, uint32_t c) {
    t.index.push_back(a);
    t.index.push_back(b);
    t.index.push_back(c);
  }
};

// Triangulates the strip between two polylines that run the same way with the
// domain's interior on their left: outer o[0..a], inner in[0..b], with their
// positions po / pi along the edge. Each step advances the polyline whose next
// point comes first, so the triangles are counter-clockwise and cover the strip.
void stitch(Builder& bld, const uint32_t* o, const float* po, uint32_t a, const uint32_t* in, const float* pi,
            uint32_t b) {
  uint32_t x = 0, y = 0;
  while (x < a || y < b) {
    if (y == b || (x < a && po[x + 1] <= pi[y + 1])) {
      bld.tri(o[x], o[x + 1], in[y]);
      ++x;
    } else {
      bld.tri(o[x], in[y + 1], in[y]);
      ++y;
    }
  }
}

// A level of 1 where more than one segment is required is treated as 1 + epsilon.
void raise_level_one(TessSpacing spacing, float& f, uint32_t& n) {
  if (n != 1) return;
  float g = std::nextafter(1.0f, 2.0f);
  n = tess_segments(g, spacing, &f);
}

// Triangle domain: concentric triangles, homothetic about the centre. Ring k
// has n - 2k segments per edge; a ring's inner neighbour has its corners where
// the perpendiculars through the points next to the corners meet, which for
// an equilateral ring of scale s with first edge parameter q is scale s(1 - 2q).
void triangles(TessSpacing sp, const float outer[4], const float inner[2], Builder& bld) {
  // Ring edge e runs from corner e to corner e + 1 (corners u, v, w):
  // edge 0 is w = 0 (outer[2]), edge 1 is u = 0 (outer[0]), edge 2 is v = 0 (outer[1]).
  static const int kOuterOfEdge[3] = {2, 0, 1};
  float fo[3];
  uint32_t no[3];
  for (int e = 0; e < 3; ++e) no[e] = tess_segments(outer[kOuterOfEdge[e]], sp, &fo[e]);
  float fi;
  uint32_t ni = tess_segments(inner[0], sp, &fi);
  if (ni == 1 && no[0] == 1 && no[1] == 1 && no[2] == 1) {
    bld.tri(bld.point(1, 0, 0), bld.point(0, 1, 0), bld.point(0, 0, 1));
    return;
  }
  raise_level_one(sp, fi, ni);

  // Ring corners as barycentric coordinates: 1/3 + s (e_c - 1/3).
  auto corner = [](float s, int c, float out[3]) {
    for (int k = 0; k < 3; ++k) out[k] = float(1.0 / 3.0 + double(s) * ((k == c ? 1.0 : 0.0) - 1.0 / 3.0));
  };
  // Position of point i along ring edge e (X -> Y, third corner Z): its projection (1 + P_Y - P_X) / 2.
  auto along = [&](uint32_t i, int e) {
    const float* p = bld.at(i);
    return (1.0f + p[(e + 1) % 3] - p[e]) * 0.5f;
  };
  // One ring: the point indices of its three edges, corner to corner.
  struct Ring {
    std::vector<uint32_t> edge[3];
    std::vector<float> pos[3];
  };
  auto make_ring = [&](float s, const uint32_t segs[3], const float lev[3], Ring& r) {
    float c[3][3];
    uint32_t ci[3];
    for (int k = 0; k < 3; ++k) {
      corner(s, k, c[k]);
      ci[k] = bld.point(c[k][0], c[k][1], c[k][2]);
    }
    std::vector<float> par;
    for (int e = 0; e < 3; ++e) {
      const float* X = c[e];
      const float* Y = c[(e + 1) % 3];
      par.assign(segs[e] + 1, 0.0f);
      tess_subdivide(lev[e], segs[e], sp, par.data());
      r.edge[e].assign(1, ci[e]);
      for (uint32_t i = 1; i < segs[e]; ++i) {
        float q = par[i];
        r.edge[e].push_back(bld.point(X[0] + q * (Y[0] - X[0]), X[1] + q * (Y[1] - X[1]), X[2] + q * (Y[2] - X[2])));
      }
      r.edge[e].push_back(ci[(e + 1) % 3]);
      r.pos[e].clear();
      for (uint32_t i : r.edge[e]) r.pos[e].push_back(along(i, e));
    }
  };

  Ring outer_ring, inner_ring;
  const float lev0[3] = {fo[0], fo[1], fo[2]};
  make_ring(1.0f, no, lev0, outer_ring);
  float scale = 1.0f;
  uint32_t m = ni;
  float fm = fi;
  std::vector<float> par(ni + 1);
  while (m >= 2) {
    // The next ring's scale from this ring's inner-level subdivision.
    tess_subdivide(fm, m, sp, par.data());
    scale *= 1.0f - 2.0f * par[1];
    m -= 2;
    fm -= 2.0f;
    if (m == 0) {
      // Even levels end in the centre point: a fan from each edge.
      uint32_t c = bld.point(1.0f / 3.0f, 1.0f / 3.0f, 1.0f / 3.0f);
      float pc = 0.5f;
      for (int e = 0; e < 3; ++e) {
        auto& o = outer_ring.edge[e];
        stitch(bld, o.data(), outer_ring.pos[e].data(), uint32_t(o.size() - 1), &c, &pc, 0);
      }
      return;
    }
    const uint32_t segs[3] = {m, m, m};
    const float lev[3] = {fm, fm, fm};
    make_ring(scale, segs, lev, inner_ring);
    for (int e = 0; e < 3; ++e)
      stitch(bld, outer_ring.edge[e].data(), outer_ring.pos[e].data(), uint32_t(outer_ring.edge[e].size() - 1),
             inner_ring.edge[e].data(), inner_ring.pos[e].data(), uint32_t(inner_ring.edge[e].size() - 1));
    std::swap(outer_ring, inner_ring);
  }
  // Odd levels end in a triangle of one segment per edge.
  bld.tri(outer_ring.edge[0][0], outer_ring.edge[1][0], outer_ring.edge[2][0]);
}

// Quad domain: the inner levels subdivide u and v into a grid whose interior
// points are every inner ring's vertices; the outer ring (outer levels) is
// stitched to the grid's boundary, and the grid's cells are split in two.
void quads(TessSpacing sp, const float outer[4], const float inner[2], Builder& bld) {
  // Ring edges counter-clockwise: v = 0 (outer[1]), u = 1 (outer[2]), v = 1 (outer[3]), u = 0 (outer[0]).
  static const int kOuterOfEdge[4] = {1, 2, 3, 0};
  float fo[4];
  uint32_t no[4];
  for (int e = 0; e < 4; ++e) no[e] = tess_segments(outer[kOuterOfEdge[e]], sp, &fo[e]);
  float fu, fv;
  uint32_t nu = tess_segments(inner[0], sp, &fu), nv = tess_segments(inner[1], sp, &fv);
  if (nu == 1 && nv == 1 && no[0] == 1 && no[1] == 1 && no[2] == 1 && no[3] == 1) {
    uint32_t a = bld.point(0, 0, 0), b = bld.point(1, 0, 0), c = bld.point(1, 1, 0), d = bld.point(0, 1, 0);
    bld.tri(a, b, c);
    bld.tri(a, c, d);
    return;
  }
  raise_level_one(sp, fu, nu);
  raise_level_one(sp, fv, nv);
  std::vector<float> pu(nu + 1), pv(nv + 1);
  tess_subdivide(fu, nu, sp, pu.data());
  tess_subdivide(fv, nv, sp, pv.data());

  // Edge e's corner-to-corner points and their positions along it.
  static const float kCorner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  auto along = [&](uint32_t i, int e) {
    const float* p = bld.at(i);
    return e == 0 ? p[0] : e == 1 ? p[1] : e == 2 ? 1.0f - p[0] : 1.0f - p[1];
  };
  std::vector<uint32_t> oe[4];
  std::vector<float> op[4];
  uint32_t ci[4];
  for (int k = 0; k < 4; ++k) ci[k] = bld.point(kCorner[k][0], kCorner[k][1], 0);
  std::vector<float> par;
  for (int e = 0; e < 4; ++e) {
    const float* X = kCorner[e];
    const float* Y = kCorner[(e + 1) % 4];
    par.assign(no[e] + 1, 0.0f);
    tess_subdivide(fo[e], no[e], sp, par.data());
    oe[e].assign(1, ci[e]);
    for (uint32_t i = 1; i < no[e]; ++i) {
      float q = par[i];
      oe[e].push_back(bld.point(X[0] + q * (Y[0] - X[0]), X[1] + q * (Y[1] - X[1]), 0));
    }
    oe[e].push_back(ci[(e + 1) % 4]);
    for (uint32_t i : oe[e]) op[e].push_back(along(i, e));
  }
  // Grid points (pu[i], pv[j]), 1 <= i < nu, 1 <= j < nv.
  const uint32_t gw = nu - 1, gh = nv - 1;
  const uint32_t g0 = bld.t.point_count();
  for (uint32_t j = 1; j < nv; ++j)
    for (uint32_t i = 1; i < nu; ++i) bld.point(pu[i], pv[j], 0);
  auto g = [&](uint32_t i, uint32_t j) { return g0 + (j - 1) * gw + (i - 1); };
  // The grid's boundary, edge by edge in the same order as the outer ring.
  std::vector<uint32_t> ie[4];
  for (uint32_t i = 1; i < nu; ++i) ie[0].push_back(g(i, 1));
  for (uint32_t j = 1; j < nv; ++j) ie[1].push_back(g(nu - 1, j));
  for (uint32_t i = nu - 1; i >= 1; --i) ie[2].push_back(g(i, nv - 1));
  for (uint32_t j = nv - 1; j >= 1; --j) ie[3].push_back(g(1, j));
  for (int e = 0; e < 4; ++e) {
    std::vector<float> ip;
    for (uint32_t i : ie[e]) ip.push_back(along(i, e));
    stitch(bld, oe[e].data(), op[e].data(), uint32_t(oe[e].size() - 1), ie[e].data(), ip.data(),
           uint32_t(ie[e].size() - 1));
  }
  for (uint32_t j = 1; j + 1 <= gh; ++j)
    for (uint32_t i = 1; i + 1 <= gw; ++i) {
      if (i + 1 >= nu || j + 1 >= nv) continue;
      bld.tri(g(i, j), g(i + 1, j), g(i + 1, j + 1));
      bld.tri(g(i, j), g(i + 1, j + 1), g(i, j + 1));
    }
}

// Isolines: outer[0] lines (always equal spacing) at v = j / n0, each cut
// into outer[1] segments with the pipeline's spacing.
void isolines(TessSpacing sp, const float outer[4], Builder& bld, bool points) {
  const uint32_t lines = tess_segments(outer[0], TessSpacing::Equal);
  float f;
  const uint32_t n = tess_segments(outer[1], sp, &f);
  std::vector<float> par(n + 1);
  tess_subdivide(f, n, sp, par.data());
  for (uint32_t j = 0; j < lines; ++j) {
    const float v = float(double(j) / double(lines));
    for (uint32_t i = 0; i <= n; ++i) {
      uint32_t k = bld.point(par[i], v, 0);
      if (!points && i > 0) {
        bld.t.index.push_back(k - 1);
        bld.t.index.push_back(k);
      }
    }
  }
}

}  // namespace

void tessellate(const TessMode& mode, const float outer[4], const float inner[2], Tessellation& out) {
  out.coord.clear();
  out.index.clear();
  const uint32_t relevant = mode.domain == TessDomain::Triangles ? 3 : mode.domain == TessDomain::Quads ? 4 : 2;
  out.prim_vertices = mode.point_mode ? 1 : mode.domain == TessDomain::Isolines ? 2 : 3;
  for (uint32_t k = 0; k < relevant; ++k)
    if (!(outer[k] > 0.0f)) return;  // <= 0 or NaN: the patch is discarded
  Builder bld{out};
  switch (mode.domain) {
    case TessDomain::Triangles: triangles(mode.spacing, outer, inner, bld); break;
    case TessDomain::Quads: quads(mode.spacing, outer, inner, bld); break;
    case TessDomain::Isolines: isolines(mode.spacing, outer, bld, mode.point_mode); break;
  }
  if (mode.point_mode) {
    // Every domain point once, in generation order.
    out.index.resize(out.point_count());
    for (uint32_t i = 0; i < out.point_count(); ++i) out.index[i] = i;
    return;
  }
  // Built counter-clockwise in (u right, v up), i.e. a lower-left origin;
  // an upper-left origin mirrors v, so Ccw there is clockwise here.
  if (out.prim_vertices == 3 && mode.ccw != mode.lower_left_origin)
    for (size_t t = 0; t < out.index.size(); t += 3) std::swap(out.index[t + 1], out.index[t + 2]);
}

}  // namespace mosaic::raster
