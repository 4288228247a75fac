// Depth of a 2x2 quad's samples and the depth test alone (no stencil, no depth
// bounds) four samples at a time: the per-quad depth work of fragment.cpp.
// Both give exactly what the per-sample formulas give (depth_at in
// fragment.cpp, depth_stencil_sample): the same integer edge values, the same
// IEEE operations in the same order, so only the instruction count changes.
#pragma once
#include <algorithm>
#include <cstring>

#include "raster/depth_stencil.h"
#include "raster/tile.h"

namespace mosaic::raster::detail {

// The depth plane of a triangle, set up once per batch of quads: a sample's
// depth is clamp(z0 + l1 * dz1 + l2 * dz2) with l_i = float(E_i) * inv_area2
// from the exact edge values, which are the quad's corner value plus a
// per-sample constant (additions instead of two 64-bit products per sample).
class QuadDepthPlane {
 public:
  QuadDepthPlane(const TrianglePrim& t, const ViewportContext& vp, uint32_t samples)
      : a1_(t.edge_a[1]), b1_(t.edge_b[1]), c1_(t.edge_c[1]), a2_(t.edge_a[2]), b2_(t.edge_b[2]), c2_(t.edge_c[2]),
        n_(4 * samples), inv_area2_(t.inv_area2), z0_(t.z0), dz1_(t.dz1), dz2_(t.dz2), lo_(vp.depth_min),
        hi_(vp.depth_max) {
    const SampleOffset* so = samples == 1 ? &kCenter : kSamples4;
    for (uint32_t p = 0; p < 4; ++p)
      for (uint32_t s = 0; s < samples; ++s) {
        const int64_t dx = int64_t(p & 1) * kSubPixel + so[s].x, dy = int64_t(p >> 1) * kSubPixel + so[s].y;
        d1_[p * samples + s] = a1_ * dx + b1_ * dy;
        d2_[p * samples + s] = a2_ * dx + b2_ * dy;
      }
  }

  // The depth of all 4 * samples samples of the quad at (qx, qy), in the bit
  // order of Quad::coverage (uncovered samples too: their values are unused).
  void eval(int32_t qx, int32_t qy, float* z) const {
    const int64_t fx = int64_t(qx) * kSubPixel, fy = int64_t(qy) * kSubPixel;
    const int64_t e1 = a1_ * fx + b1_ * fy + c1_, e2 = a2_ * fx + b2_ * fy + c2_;
    const F4 lo = F4{} + lo_, hi = F4{} + hi_;
    for (uint32_t b = 0; b < n_; b += 4) {
      F4 f1, f2;
      for (int k = 0; k < 4; ++k) {
        f1[k] = float(e1 + d1_[b + k]);
        f2[k] = float(e2 + d2_[b + k]);
      }
      const F4 l1 = f1 * inv_area2_, l2 = f2 * inv_area2_;
      const F4 zv = z0_ + l1 * dz1_ + l2 * dz2_;
      const F4 c = zv < lo ? lo : (hi < zv ? hi : zv);  // std::clamp's order of comparisons
      std::memcpy(z + b, &c, sizeof c);
    }
  }

 private:
  int64_t a1_, b1_, c1_, a2_, b2_, c2_;
  int64_t d1_[4 * kMaxSamples], d2_[4 * kMaxSamples];
  uint32_t n_;
  float inv_area2_, z0_, dz1_, dz2_, lo_, hi_;
};

// depth_key_of_fragment of four depths: the float itself for D32_SFLOAT, else
// floor(z * (2^n - 1) + 0.5) in double after clamping to [0, 1] (NaN: 0),
// which is the scalar function's value in each of its cases.
inline F4 depth_keys_x4(FormatId f, F4 z) {
  if (f == fmt::D32_SFLOAT) return z;
  const F4 zero = F4{}, one = F4{} + 1.0f;
  const F4 zc = z > zero ? (z < one ? z : one) : zero;
  const double m = f == fmt::D16_UNORM ? 65535.0 : 16777215.0;
  const D4 k = __builtin_convertvector(zc, D4) * m + 0.5;  // >= 0.5: truncation is floor
  return __builtin_convertvector(__builtin_convertvector(k, I4), F4);
}

// The raw words of four stored depths, two by two at `p01` and `p23`.
inline I4 load_depth_raw_x4(FormatId f, const uint8_t* p01, const uint8_t* p23) {
  if (f == fmt::D16_UNORM) {
    uint16_t v[4];
    std::memcpy(v, p01, 4);
    std::memcpy(v + 2, p23, 4);
    return I4{v[0], v[1], v[2], v[3]};
  }
  I4 raw;
  std::memcpy(&raw, p01, 8);
  std::memcpy(reinterpret_cast<uint8_t*>(&raw) + 8, p23, 8);
  return raw;
}
// load_depth_key of four raw words.
inline F4 depth_keys_of_raw_x4(FormatId f, I4 raw) {
  if (f != fmt::D32_SFLOAT) return __builtin_convertvector(f == fmt::D16_UNORM ? raw : raw & 0xffffff, F4);
  F4 k;
  std::memcpy(&k, &raw, sizeof k);
  return k;
}

// The depth test of four samples whose stored values lie two by two at `p01`
// and `p23` (a quad's two rows at one sample per pixel, or one pixel's four
// samples). Bit k of `mask` says sample k is tested; returns the bits of the
// samples that pass. Passing samples are written when `write`, and their keys
// widen [lo, hi] in lane order, as depth_stencil_sample does per sample.
inline uint32_t depth_test_x4(FormatId f, CompareOp op, bool write, const float* z, uint8_t* p01, uint8_t* p23,
                              uint32_t mask, float& lo, float& hi) {
  const I4 raw = load_depth_raw_x4(f, p01, p23);
  const F4 stored = depth_keys_of_raw_x4(f, raw);
  F4 zv;
  std::memcpy(&zv, z, sizeof zv);
  const F4 key = depth_keys_x4(f, zv);
  I4 pass;
  switch (op) {
    case CompareOp::Never: pass = I4{}; break;
    case CompareOp::Less: pass = key < stored; break;
    case CompareOp::Equal: pass = key == stored; break;
    case CompareOp::LessOrEqual: pass = key <= stored; break;
    case CompareOp::Greater: pass = key > stored; break;
    case CompareOp::NotEqual: pass = key != stored; break;
    case CompareOp::GreaterOrEqual: pass = key >= stored; break;
    default: pass = I4{} - 1; break;
  }
  const I4 bits = {1, 2, 4, 8};
  pass &= (((I4{} + int32_t(mask)) & bits) != 0);
  const I4 pb = pass & bits;
  const uint32_t passed = uint32_t(pb[0] | pb[1] | pb[2] | pb[3]);
  if (!write || !passed) return passed;
  I4 nraw;
  if (f == fmt::D32_SFLOAT) std::memcpy(&nraw, &key, sizeof nraw);
  else nraw = __builtin_convertvector(key, I4);  // keys are integers below 2^24
  nraw = pass ? nraw : raw;
  if (f == fmt::D16_UNORM) {
    const uint16_t v[4] = {uint16_t(nraw[0]), uint16_t(nraw[1]), uint16_t(nraw[2]), uint16_t(nraw[3])};
    std::memcpy(p01, v, 4);
    std::memcpy(p23, v + 2, 4);
  } else {
    std::memcpy(p01, &nraw, 8);
    std::memcpy(p23, reinterpret_cast<const uint8_t*>(&nraw) + 8, 8);
  }
  for (int k = 0; k < 4; ++k)
    if ((passed >> k) & 1) {
      lo = std::min(lo, key[k]);
      hi = std::max(hi, key[k]);
    }
  return passed;
}

}  // namespace mosaic::raster::detail
