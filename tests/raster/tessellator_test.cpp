// The tessellator against the spec's rules, written again here: the clamped
// and rounded segment counts, the points of every edge (n - 2 equal segments
// and two equal shorter ones for fractional spacing), the ring points of
// equal spacing, and a covering without gaps or overlaps (every inner edge is
// used once in each direction, the areas add up to the domain's), culling and
// winding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "raster/tessellator.h"

using namespace mosaic::raster;

namespace {

const TessSpacing kSpacings[] = {TessSpacing::Equal, TessSpacing::FractionalEven, TessSpacing::FractionalOdd};
const float kLevels[] = {1.0f, 1.3f, 2.0f, 2.5f, 3.0f, 3.7f, 4.0f, 5.2f, 6.0f, 7.0f, 9.9f, 63.5f, 64.0f, 100.0f};

// Spec "Tessellator Spacing", written independently of raster/.
uint32_t ref_segments(float f, TessSpacing s) {
  if (s == TessSpacing::Equal) return uint32_t(std::ceil(std::min(std::max(f, 1.0f), 64.0f)));
  if (s == TessSpacing::FractionalEven) {
    uint32_t n = uint32_t(std::ceil(std::min(std::max(f, 2.0f), 64.0f)));
    return n + (n & 1);
  }
  uint32_t n = uint32_t(std::ceil(std::min(std::max(f, 1.0f), 63.0f)));
  return n + 1 - (n & 1);
}
float ref_clamped(float f, TessSpacing s) {
  float lo = s == TessSpacing::FractionalEven ? 2.0f : 1.0f, hi = s == TessSpacing::FractionalOdd ? 63.0f : 64.0f;
  return std::min(std::max(f, lo), hi);
}

double signed_area(const Tessellation& t, size_t p) {
  const float* a = &t.coord[t.index[p] * 3];
  const float* b = &t.coord[t.index[p + 1] * 3];
  const float* c = &t.coord[t.index[p + 2] * 3];
  return 0.5 * ((double(b[0]) - a[0]) * (double(c[1]) - a[1]) - (double(c[0]) - a[0]) * (double(b[1]) - a[1]));
}

// Checks that the triangles tile the domain: no negative area (after winding
// normalisation to counter-clockwise in u,v), areas summing to the domain's,
// every directed edge used at most once and every inner edge in both
// directions; boundary edges lie on the domain's boundary.
void expect_tiling(const Tessellation& t, TessDomain d, bool ccw_in_uv) {
  double sum = 0;
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t p = 0; p < t.index.size(); p += 3) {
    double a = signed_area(t, p) * (ccw_in_uv ? 1 : -1);
    ASSERT_GE(a, -1e-9) << "triangle " << p / 3 << " is wound the wrong way";
    sum += a;
    uint32_t v[3] = {t.index[p], t.index[p + 1], t.index[p + 2]};
    if (!ccw_in_uv) std::swap(v[1], v[2]);
    for (int k = 0; k < 3; ++k) {
      int& uses = edges[std::make_pair(v[k], v[(k + 1) % 3])];
      ASSERT_EQ(++uses, 1) << "directed edge used twice";
    }
  }
  EXPECT_NEAR(sum, d == TessDomain::Triangles ? 0.5 : 1.0, 1e-5);
  for (auto& [e, n] : edges) {
    if (edges.count({e.second, e.first})) continue;
    const float* a = &t.coord[e.first * 3];
    const float* b = &t.coord[e.second * 3];
    bool on_boundary = false;
    for (int k = 0; k < (d == TessDomain::Triangles ? 3 : 2); ++k) {
      on_boundary |= a[k] == 0.0f && b[k] == 0.0f;
      if (d == TessDomain::Quads) on_boundary |= a[k] == 1.0f && b[k] == 1.0f;
    }
    EXPECT_TRUE(on_boundary) << "open edge inside the domain: (" << a[0] << "," << a[1] << ")-(" << b[0] << "," << b[1] << ")";
  }
}

// The sorted parameters of the points on a boundary line (coordinate k == value).
std::vector<float> boundary_points(const Tessellation& t, int k, float value, int along) {
  std::vector<float> r;
  for (uint32_t i = 0; i < t.point_count(); ++i)
    if (t.coord[i * 3 + k] == value) r.push_back(t.coord[i * 3 + along]);
  std::sort(r.begin(), r.end());
  return r;
}

// An edge subdivided for level f: n segments, n - 2 of one length and two
// (equal, symmetric) of length (f - n + 2) / 2 times it, or all equal.
void expect_edge(const std::vector<float>& p, float level, TessSpacing s, float span = 1.0f) {
  const uint32_t n = ref_segments(level, s);
  ASSERT_EQ(p.size(), n + 1) << "level " << level;
  const double f = ref_clamped(level, s);
  const double t = s == TessSpacing::Equal || f == n ? 1.0 : (f - n + 2) / 2;
  const double full = span / (n - 2 + 2 * t);
  std::vector<double> len;
  for (uint32_t i = 0; i < n; ++i) len.push_back(double(p[i + 1]) - p[i]);
  std::sort(len.begin(), len.end());
  if (n == 1) {
    EXPECT_NEAR(len[0], span, 1e-6);
    return;
  }
  EXPECT_NEAR(len[0], t * full, 2e-6) << "level " << level;
  EXPECT_NEAR(len[1], t * full, 2e-6) << "level " << level;
  for (uint32_t i = 2; i < n; ++i) EXPECT_NEAR(len[i], full, 2e-6) << "level " << level;
  for (uint32_t i = 0; i <= n; ++i) EXPECT_NEAR(double(p[i]) + p[n - i], span, 2e-6) << "asymmetric";
}

bool has_point(const Tessellation& t, double u, double v, double w) {
  for (uint32_t i = 0; i < t.point_count(); ++i)
    if (std::fabs(t.coord[i * 3] - u) < 1e-5 && std::fabs(t.coord[i * 3 + 1] - v) < 1e-5 &&
        std::fabs(t.coord[i * 3 + 2] - w) < 1e-5)
      return true;
  return false;
}

}  // namespace

TEST(Tessellator, SegmentCounts) {
  for (TessSpacing s : kSpacings)
    for (float f : kLevels) {
      float c;
      EXPECT_EQ(tess_segments(f, s, &c), ref_segments(f, s)) << f;
      EXPECT_EQ(c, ref_clamped(f, s));
    }
}

TEST(Tessellator, TrianglesTileTheDomainWithTheOuterEdges) {
  for (TessSpacing s : kSpacings)
    for (float o0 : kLevels)
      for (float o1 : {1.0f, 8.0f})
        for (float in : {1.0f, 2.5f, 4.0f, 7.0f, 64.0f}) {
          const float outer[4] = {o0, o1, 2.5f, 0}, inner[2] = {in, 0};
          for (bool ccw : {true, false}) {
            TessMode m{TessDomain::Triangles, s, ccw, false, false};
            Tessellation t;
            tessellate(m, outer, inner, t);
            SCOPED_TRACE(testing::Message() << "spacing " << int(s) << " outer " << o0 << "," << o1 << " inner " << in);
            // Upper-left origin: VertexOrderCcw is clockwise with v up.
            expect_tiling(t, TessDomain::Triangles, !ccw);
            expect_edge(boundary_points(t, 0, 0.0f, 2), o0, s);  // u = 0: outer[0]
            expect_edge(boundary_points(t, 1, 0.0f, 0), o1, s);  // v = 0: outer[1]
            expect_edge(boundary_points(t, 2, 0.0f, 1), 2.5f, s);  // w = 0: outer[2]
            for (uint32_t i = 0; i < t.point_count(); ++i)
              EXPECT_NEAR(t.coord[i * 3] + t.coord[i * 3 + 1] + t.coord[i * 3 + 2], 1.0f, 1e-6);
          }
        }
}

TEST(Tessellator, TriangleRingsOfEqualSpacing) {
  // Ring k of inner level n: scale (n - 2k) / n about the centre, n - 2k
  // segments per edge; a single triangle when every level is 1.
  for (uint32_t n = 1; n <= 9; ++n) {
    const float outer[4] = {3, 4, 5, 0}, inner[2] = {float(n), 0};
    Tessellation t;
    tessellate({TessDomain::Triangles, TessSpacing::Equal, true, false, false}, outer, inner, t);
    const uint32_t ni = std::max(n, 2u);
    uint32_t expected = 3 + 2 + 3 + 4;  // outer ring: corners and edge points
    for (uint32_t k = 1; 2 * k <= ni; ++k) {
      const uint32_t m = ni - 2 * k;
      const double s = double(m) / ni;
      expected += m == 0 ? 1 : 3 * m;
      for (int c = 0; c < 3; ++c)
        for (uint32_t i = 0; i < std::max(m, 1u); ++i) {
          double X[3], Y[3], P[3];
          for (int j = 0; j < 3; ++j) {
            X[j] = 1.0 / 3 + s * ((j == c) - 1.0 / 3);
            Y[j] = 1.0 / 3 + s * ((j == (c + 1) % 3) - 1.0 / 3);
            P[j] = m ? X[j] + (Y[j] - X[j]) * i / m : 1.0 / 3;
          }
          EXPECT_TRUE(has_point(t, P[0], P[1], P[2])) << "n " << n << " ring " << k;
        }
    }
    EXPECT_EQ(t.point_count(), expected) << "n " << n;
  }
  const float ones[4] = {1, 1, 1, 1};
  Tessellation t;
  tessellate({TessDomain::Triangles, TessSpacing::Equal, true, false, true}, ones, ones, t);
  ASSERT_EQ(t.prim_count(), 1u);
  EXPECT_TRUE(has_point(t, 1, 0, 0) && has_point(t, 0, 1, 0) && has_point(t, 0, 0, 1));
  EXPECT_GT(signed_area(t, 0), 0);  // lower-left origin, Ccw: counter-clockwise with v up
}

TEST(Tessellator, QuadsTileTheDomainWithTheGrid) {
  for (TessSpacing s : kSpacings)
    for (float o0 : kLevels)
      for (float i0 : kLevels)
        for (float i1 : {1.0f, 2.5f, 6.0f}) {
          const float outer[4] = {o0, 3.0f, 1.0f, 7.3f}, inner[2] = {i0, i1};
          TessMode m{TessDomain::Quads, s, true, false, true};
          Tessellation t;
          tessellate(m, outer, inner, t);
          SCOPED_TRACE(testing::Message() << "spacing " << int(s) << " outer0 " << o0 << " inner " << i0 << "," << i1);
          expect_tiling(t, TessDomain::Quads, true);
          expect_edge(boundary_points(t, 0, 0.0f, 1), o0, s);    // u = 0: outer[0]
          expect_edge(boundary_points(t, 1, 0.0f, 0), 3.0f, s);  // v = 0: outer[1]
          expect_edge(boundary_points(t, 0, 1.0f, 1), 1.0f, s);  // u = 1: outer[2]
          expect_edge(boundary_points(t, 1, 1.0f, 0), 7.3f, s);  // v = 1: outer[3]
          // The interior points: the inner levels' grid (a level of 1 acts as 1 + epsilon).
          const uint32_t nu = ref_segments(i0 == 1.0f ? 1.0001f : i0, s), nv = ref_segments(i1 == 1.0f ? 1.0001f : i1, s);
          EXPECT_EQ(t.point_count(), (nu - 1) * (nv - 1) + ref_segments(o0, s) + ref_segments(3.0f, s) + ref_segments(1.0f, s) +
                                         ref_segments(7.3f, s));
          std::vector<float> col;
          for (uint32_t i = 0; i < t.point_count(); ++i)
            if (t.coord[i * 3] > 0 && t.coord[i * 3] < 1 && t.coord[i * 3 + 1] > 0 && t.coord[i * 3 + 1] < 1 &&
                std::fabs(t.coord[i * 3 + 1] - t.coord[(t.point_count() - 1) * 3 + 1]) < 1e-7f)
              col.push_back(t.coord[i * 3]);
          col.insert(col.begin(), 0.0f);
          col.push_back(1.0f);
          std::sort(col.begin(), col.end());
          expect_edge(col, i0 == 1.0f ? std::nextafter(1.0f, 2.0f) : i0, s);
        }
  const float ones[4] = {1, 1, 1, 1};
  Tessellation t;
  tessellate({TessDomain::Quads, TessSpacing::FractionalOdd, true, false, true}, ones, ones, t);
  EXPECT_EQ(t.point_count(), 4u);
  EXPECT_EQ(t.prim_count(), 2u);
}

TEST(Tessellator, IsolinesAndPointMode) {
  for (TessSpacing s : kSpacings)
    for (float o0 : {1.0f, 2.2f, 5.0f})
      for (float o1 : kLevels) {
        const float outer[4] = {o0, o1, 0, 0}, inner[2] = {0, 0};
        Tessellation t;
        tessellate({TessDomain::Isolines, s, true, false, false}, outer, inner, t);
        const uint32_t lines = ref_segments(o0, TessSpacing::Equal), n = ref_segments(o1, s);
        ASSERT_EQ(t.prim_vertices, 2u);
        ASSERT_EQ(t.prim_count(), lines * n);
        for (uint32_t j = 0; j < lines; ++j) {
          expect_edge(boundary_points(t, 1, float(double(j) / lines), 0), o1, s);
          EXPECT_TRUE(has_point(t, 0, double(j) / lines, 0));
        }
        EXPECT_EQ(boundary_points(t, 1, 1.0f, 0).size(), 0u) << "no line at v = 1";
        Tessellation p;
        tessellate({TessDomain::Isolines, s, true, true, false}, outer, inner, p);
        EXPECT_EQ(p.prim_vertices, 1u);
        EXPECT_EQ(p.prim_count(), lines * (n + 1));
      }
  // Point mode: every domain point once.
  const float outer[4] = {3, 4, 5, 6}, inner[2] = {4.5f, 2};
  for (TessDomain d : {TessDomain::Triangles, TessDomain::Quads}) {
    Tessellation tri, pts;
    tessellate({d, TessSpacing::FractionalEven, true, false, false}, outer, inner, tri);
    tessellate({d, TessSpacing::FractionalEven, true, true, false}, outer, inner, pts);
    ASSERT_EQ(pts.prim_count(), tri.point_count());
    std::vector<uint32_t> seen(pts.point_count(), 0);
    for (uint32_t i : pts.index) seen[i]++;
    for (uint32_t c : seen) EXPECT_EQ(c, 1u);
    for (uint32_t i : tri.index) EXPECT_LT(i, tri.point_count());
  }
}

TEST(Tessellator, OuterLevelZeroNegativeOrNaNDiscardsThePatch) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inner[2] = {4, 4};
  for (TessDomain d : {TessDomain::Triangles, TessDomain::Quads, TessDomain::Isolines}) {
    const uint32_t relevant = d == TessDomain::Triangles ? 3 : d == TessDomain::Quads ? 4 : 2;
    for (uint32_t k = 0; k < 4; ++k)
      for (float bad : {0.0f, -1.0f, nan}) {
        float outer[4] = {2, 2, 2, 2};
        outer[k] = bad;
        Tessellation t;
        tessellate({d, TessSpacing::Equal, true, false, false}, outer, inner, t);
        EXPECT_EQ(t.prim_count() == 0, k < relevant) << "domain " << int(d) << " level " << k << " = " << bad;
      }
  }
}
