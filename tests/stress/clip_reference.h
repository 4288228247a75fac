// The stress suite's exact reference: coverage, depth and perspective-correct
// attributes of a clip-space triangle at a screen point, in double precision,
// without clipping or projecting anything.
//
// A screen point (px, py) in NDC is the image of every clip-space point with
// x = px·w and y = py·w. On the triangle P(λ) = Σ λi·Vi (Σ λi = 1) that gives
// three linear equations in λ, so the point's barycentrics are unique (unless
// the triangle is seen edge-on). The
// point is covered iff every λi ≥ 0 (inside the triangle), w(λ) > 0 (in front
// of the eye), 0 ≤ z(λ) ≤ w(λ) (between Vulkan's near and far planes) and the
// point is inside the viewport (-w ≤ x, y ≤ w: |px|, |py| ≤ 1). λ are exactly the
// perspective-correct interpolation weights, so attributes are Σ λi·ai and the
// depth is z(λ)/w(λ). This is independent of the engine's clipper, guard band,
// snapping and edge functions.
#pragma once
#include <cmath>

namespace mosaic::stress {

struct ClipVertex {
  double x, y, z, w;
  double a[3];  // attributes
};

struct RefSample {
  bool covered = false;
  bool degenerate = false;  // the triangle is edge-on through this point
  double depth = 0;
  double a[3] = {0, 0, 0};
};

// The triangle prepared for many points: with M = [x; y; w] (rows over the
// three vertices), the unnormalised barycentrics of screen point (px, py) are
// adj(M)·(px, py, 1), and λ = those / their sum.
struct RefTriangle {
  double adj[3][3];
  double z[3], w[3], a[3][3];
  explicit RefTriangle(const ClipVertex v[3]) {
    const double m[3][3] = {{v[0].x, v[1].x, v[2].x}, {v[0].y, v[1].y, v[2].y}, {v[0].w, v[1].w, v[2].w}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        // adj[i][j] = cofactor of m[j][i]
        const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
        adj[i][j] = m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
      }
    for (int i = 0; i < 3; ++i) {
      z[i] = v[i].z;
      w[i] = v[i].w;
      for (int k = 0; k < 3; ++k) a[i][k] = v[i].a[k];
    }
  }
  RefSample at(double px, double py) const {
    RefSample r;
    double e[3], sum = 0, mag = 0;
    for (int i = 0; i < 3; ++i) {
      e[i] = adj[i][0] * px + adj[i][1] * py + adj[i][2];
      sum += e[i];
      mag = std::fmax(mag, std::fabs(e[i]));
    }
    if (!(std::fabs(sum) > 1e-12 * mag)) {  // edge-on through this point (or NaN)
      r.degenerate = true;
      return r;
    }
    double lambda[3], wp = 0, zp = 0;
    for (int i = 0; i < 3; ++i) {
      lambda[i] = e[i] / sum;
      wp += lambda[i] * w[i];
      zp += lambda[i] * z[i];
    }
    // |px|, |py| <= 1: the x/y planes of the clip volume, i.e. inside the viewport.
    r.covered = lambda[0] >= 0 && lambda[1] >= 0 && lambda[2] >= 0 && wp > 0 && zp >= 0 && zp <= wp &&
                std::fabs(px) <= 1 && std::fabs(py) <= 1;
    if (r.covered) {
      r.depth = zp / wp;
      for (int k = 0; k < 3; ++k) r.a[k] = lambda[0] * a[0][k] + lambda[1] * a[1][k] + lambda[2] * a[2][k];
    }
    return r;
  }
};

inline RefSample ref_sample(const ClipVertex v[3], double px, double py) { return RefTriangle(v).at(px, py); }

// Framebuffer position (fx, fy) to NDC: the viewport maps [-1, 1] onto
// [vx, vx + vw] x [vy, vy + vh].
struct RefViewport {
  double x, y, width, height;
  RefSample at(const RefTriangle& t, double fx, double fy) const {
    return t.at((fx - x) / width * 2.0 - 1.0, (fy - y) / height * 2.0 - 1.0);
  }
};

// Does coverage change within `delta` pixels of (fx, fy)? Then either answer
// is right there (vertices snap to 1/256 pixel). Rings of 16 points at radii
// delta/4, delta/2 and delta, so that needles much thinner than delta cannot
// slip between the points; only asked for pixels where the answers differ.
inline bool near_boundary(const RefTriangle& t, const RefViewport& vp, double fx, double fy, double delta) {
  const RefSample c = vp.at(t, fx, fy);
  if (c.degenerate) return true;
  for (int k = 0; k < 16; ++k) {
    const double cx = std::cos(k * 0.39269908169872414), cy = std::sin(k * 0.39269908169872414);
    for (double r : {delta / 4, delta / 2, delta}) {
      const RefSample s = vp.at(t, fx + cx * r, fy + cy * r);
      if (s.degenerate || s.covered != c.covered) return true;
    }
  }
  return false;
}

// How much the exact depth and attributes vary within `radius` pixels of a
// covered point: the error bound allowed for values interpolated from
// snapped, float-clipped vertices (the plane through snapped vertices tilts,
// so slivers need more than the snapping distance itself).
struct RefSpread {
  double depth = 0, attr = 0;
};
inline RefSpread spread(const RefTriangle& t, const RefViewport& vp, const RefSample& c, double fx, double fy,
                        double radius) {
  RefSpread sp;
  for (int k = 0; k < 16; ++k) {
    const double a = k * 0.39269908169872414;
    const RefSample s = vp.at(t, fx + std::cos(a) * radius, fy + std::sin(a) * radius);
    if (!s.covered) continue;
    sp.depth = std::fmax(sp.depth, std::fabs(s.depth - c.depth));
    for (int i = 0; i < 3; ++i) sp.attr = std::fmax(sp.attr, std::fabs(s.a[i] - c.a[i]));
  }
  return sp;
}

}  // namespace mosaic::stress
