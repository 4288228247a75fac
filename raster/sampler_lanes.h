// The sampler's filtering formulas written once over the lane type: V is
// float (one lane, the generic path in sampler.cpp) or F4 (four lanes, the
// quad path in sampler_quad.cpp), IV is int32_t or I4. Both paths instantiate
// these same templates, so every lane does the same IEEE operations in the
// same order and the quad path is bit-identical to the generic one for every
// input it accepts (tests/raster/sampler_quad_test.cpp checks it).
#pragma once
#include <cmath>
#include <cstdint>

#include "raster/blend.h"  // F4, I4
#include "raster/sampler.h"

namespace mosaic::raster::lanes {

using detail::F4;
using detail::I4;

template <class V>
inline V splat(float x) { return V{} + x; }
template <class IV>
inline IV splat_int(int32_t x) { return IV{} + x; }

// floor_int: the generic one clamps huge or NaN values; the 4-lane one is
// floor for |x| < 2^30, which is all the quad path accepts (quad_in_range).
inline float floor_lane(float x) { return std::floor(x); }
inline int32_t floor_int(float x) {
  if (!(x > -1073741824.0f)) return -1073741824;
  if (x > 1073741824.0f) return 1073741824;
  return static_cast<int32_t>(std::floor(x));
}
inline I4 floor_int(F4 x) {
  const I4 t = __builtin_convertvector(x, I4);  // truncation, exact in range
  return t + (__builtin_convertvector(t, F4) > x);  // true is -1: one less where truncation rounded up
}
inline F4 floor_lane(F4 x) { return __builtin_convertvector(floor_int(x), F4); }
inline float to_float(int32_t i) { return static_cast<float>(i); }
inline F4 to_float(I4 i) { return __builtin_convertvector(i, F4); }

// Round to nearest even (the spec's RNE for array layers), exact.
inline int32_t round_even_int(float x) {
  int32_t f = floor_int(x);
  float diff = x - static_cast<float>(f);
  if (diff > 0.5f || (diff == 0.5f && (f & 1))) ++f;
  return f;
}

// i mod size, in [0, size) (sizes of 2^k by a mask: the same value).
inline int32_t mod_lane(int32_t i, int32_t size) {
  const int32_t r = i % size;
  return r < 0 ? r + size : r;
}
inline I4 mod_lane(I4 i, int32_t size) {
  if ((size & (size - 1)) == 0) return i & (size - 1);
  const I4 r = i % size;
  return r < 0 ? r + size : r;
}

// Weights are quantised to 1/256 (subTexelPrecisionBits / mipmapPrecisionBits = 8).
template <class V>
inline V quantise8(V w) { return floor_lane(w * 256.0f + 0.5f) * (1.0f / 256.0f); }

// Wrap an integer texel coordinate ("Wrapping Operation"); -1 means "border texel".
template <class IV>
inline IV wrap(IV i, int32_t size, AddressMode m) {
  const IV zero = splat_int<IV>(0), last = splat_int<IV>(size - 1);
  switch (m) {
    case AddressMode::kRepeat: return mod_lane(i, size);
    case AddressMode::kMirroredRepeat: {
      const IV r = mod_lane(i, 2 * size);
      return r >= size ? 2 * size - 1 - r : r;
    }
    case AddressMode::kClampToEdge: return i < 0 ? zero : i >= size ? last : i;
    case AddressMode::kClampToBorder: return i < 0 || i >= size ? splat_int<IV>(-1) : i;
    case AddressMode::kMirrorClampToEdge: {
      const IV m2 = i >= 0 ? i : -(1 + i);
      return m2 >= size ? last : m2;
    }
  }
  return zero;
}

// One dimension of a level: u = s * size (unnormalized: s) plus the offset.
template <class V, class IV>
inline V texel_space(V st, int32_t size, IV offset, bool unnormalized) {
  const V u = unnormalized ? st : st * static_cast<float>(size);
  return u + to_float(offset);
}

// Nearest: i = floor(u + offset), wrapped.
template <class V, class IV>
inline IV nearest_texel(V st, int32_t size, IV offset, bool unnormalized, AddressMode m) {
  return wrap(floor_int(texel_space(st, size, offset, unnormalized)), size, m);
}

// Linear (spec "Texel Coordinate Systems"): i0 = floor(u - 0.5), i1 = i0 + 1,
// the weight of i1 quantised; `wrapped` false leaves cube faces for cube_texel.
template <class V, class IV>
inline void linear_texels(V st, int32_t size, IV offset, bool unnormalized, AddressMode m, bool wrapped, IV& i0,
                          IV& i1, V& w) {
  const V b = texel_space(st, size, offset, unnormalized) - 0.5f;
  const IV i = floor_int(b);
  w = quantise8(b - floor_lane(b));
  i0 = wrapped ? wrap(i, size, m) : i;
  i1 = wrapped ? wrap(i + 1, size, m) : i + 1;
}

// The weighted sum of the 2^kDims corners in a fixed order: corner c uses i1
// in dimension k when bit k is set; fetch(c) gives its texel. T is TexelValue
// (float lanes) or a struct of four F4. kDims is a template argument so the
// loops unroll (and the corners' shared address math folds).
template <uint32_t kDims, class T, class V, class Fetch>
[[gnu::always_inline]] inline T linear_sum(const V w[3], Fetch&& fetch) {
  T out;
  for (int j = 0; j < 4; ++j) out.f[j] = splat<V>(0.0f);
#pragma GCC unroll 8
  for (uint32_t c = 0; c < (1u << kDims); ++c) {
    V weight = splat<V>(1.0f);
#pragma GCC unroll 3
    for (uint32_t k = 0; k < kDims; ++k) weight *= ((c >> k) & 1u) ? w[k] : 1.0f - w[k];
    const T t = fetch(c);
    for (int j = 0; j < 4; ++j) out.f[j] += weight * t.f[j];
  }
  return out;
}
template <class T, class V, class Fetch>
inline T linear_sum(uint32_t dims, const V w[3], Fetch&& fetch) {
  if (dims == 1) return linear_sum<1, T>(w, fetch);
  if (dims == 2) return linear_sum<2, T>(w, fetch);
  return linear_sum<3, T>(w, fetch);
}

// Level selection ("Image Level(s) Selection") from lambda (bias and min/max
// LOD already applied); level[0] is the view's base.
struct LevelPick {
  FilterMode filter = FilterMode::kNearest;
  uint32_t level = 0;  // the (first) level to sample
  uint32_t second = 0;  // linear mipmapping: the next level, when blend
  float delta = 0.0f;   // its weight
  bool blend = false;
};
inline LevelPick pick_levels(const SampledImage& img, const SamplerState& s, float lod) {
  LevelPick p;
  const float lambda = s.unnormalized ? 0.0f : lod;
  p.filter = lambda > 0.0f ? s.min_filter : s.mag_filter;
  const float q = static_cast<float>(img.levels - 1);
  const float d = lambda < 0.0f ? 0.0f : lambda > q ? q : lambda;
  if (s.mipmap_mode == MipmapMode::kNearest || s.unnormalized) {
    const float level = std::ceil(d + 0.5f) - 1.0f;
    p.level = level < 0.0f ? 0u : static_cast<uint32_t>(level);
    if (p.level > img.levels - 1) p.level = img.levels - 1;
    return p;
  }
  p.level = static_cast<uint32_t>(std::floor(d));
  p.second = p.level + 1 < img.levels ? p.level + 1 : img.levels - 1;
  p.delta = quantise8(d - std::floor(d));
  p.blend = !(p.delta == 0.0f || p.second == p.level || img.format->kind != ValueKind::Float);
  return p;
}

// The sample at a LevelPick: level(level) alone, or blended with level(second).
template <class T, class Level>
inline T filter_levels(const LevelPick& p, Level&& level) {
  const T a = level(p.level);
  if (!p.blend) return a;
  const T b = level(p.second);
  T m;
  for (int j = 0; j < 4; ++j) m.f[j] = (1.0f - p.delta) * a.f[j] + p.delta * b.f[j];
  return m;
}

// The mean of `probes` isotropic samples at coord + axis * (i / (probes + 1) - 1/2),
// i = 1..probes, summed in probe order; sample(c) filters at coordinates c.
template <class T, class V, class Sample>
inline T anisotropic_mean(uint32_t probes, uint32_t dims, const V coord[3], const float axis[3], Sample&& sample) {
  const float n = static_cast<float>(probes);
  T sum;
  for (int j = 0; j < 4; ++j) sum.f[j] = splat<V>(0.0f);
  V c[3] = {coord[0], coord[1], coord[2]};
  for (uint32_t i = 1; i <= probes; ++i) {
    const float t = static_cast<float>(i) / (n + 1.0f) - 0.5f;
    for (uint32_t k = 0; k < dims; ++k) c[k] = coord[k] + axis[k] * t;
    const T v = sample(c);
    for (int j = 0; j < 4; ++j) sum.f[j] += v.f[j];
  }
  for (int j = 0; j < 4; ++j) sum.f[j] = sum.f[j] / n;
  return sum;
}

// The border colour (CLAMP_TO_BORDER) of the sampler for the view's format.
inline TexelValue border_value(const SampledImage& img, const SamplerState& s) {
  TexelValue v;
  const BorderColor b = s.border;
  if (b == BorderColor::kFloatCustom || b == BorderColor::kIntCustom) {
    // Used as given, like the standard colours: float bits for float-kind
    // formats, integers for integer ones (the application pairs them).
    for (int k = 0; k < 4; ++k) v.u[k] = s.custom_border[k];
    return v;
  }
  const bool opaque = b != BorderColor::kFloatTransparentBlack && b != BorderColor::kIntTransparentBlack;
  const bool white = b == BorderColor::kFloatOpaqueWhite || b == BorderColor::kIntOpaqueWhite;
  if (img.format->kind == ValueKind::Float) {
    const float c = white ? 1.0f : 0.0f;
    v.f[0] = v.f[1] = v.f[2] = c;
    v.f[3] = opaque ? 1.0f : 0.0f;
  } else {
    const uint32_t c = white ? 1u : 0u;
    v.u[0] = v.u[1] = v.u[2] = c;
    v.u[3] = opaque ? 1u : 0u;
  }
  return v;
}

// The depth compare's reference: clamped to [0, 1] for UNORM depth (NaN kept).
template <class V>
inline V depth_reference(const SampledImage& img, V ref) {
  if (img.format->components[0].type != NumericType::Unorm) return ref;
  return ref < 0.0f ? splat<V>(0.0f) : ref > 1.0f ? splat<V>(1.0f) : ref;
}

// A texel after the depth compare (spec "Depth Compare Operation"): (1 or 0, 0, 0, 1).
template <class T, class V>
inline T compare_texel(DepthCompareOp op, V ref, T v) {
  const V d = v.f[0], one = splat<V>(1.0f), zero = splat<V>(0.0f);
  switch (op) {
    case DepthCompareOp::kNever: v.f[0] = zero; break;
    case DepthCompareOp::kLess: v.f[0] = ref < d ? one : zero; break;
    case DepthCompareOp::kEqual: v.f[0] = ref == d ? one : zero; break;
    case DepthCompareOp::kLessOrEqual: v.f[0] = ref <= d ? one : zero; break;
    case DepthCompareOp::kGreater: v.f[0] = ref > d ? one : zero; break;
    case DepthCompareOp::kNotEqual: v.f[0] = ref != d ? one : zero; break;
    case DepthCompareOp::kGreaterOrEqual: v.f[0] = ref >= d ? one : zero; break;
    case DepthCompareOp::kAlways: v.f[0] = one; break;
  }
  v.f[1] = v.f[2] = zero;
  v.f[3] = one;
  return v;
}

// The view's swizzle of a filtered value: component k of the result.
inline uint32_t swizzled(const SampledImage& img, const TexelValue& v, uint32_t k) {
  const Swizzle sw = img.swizzle[k];
  if (sw == Swizzle::kIdentity) return v.u[k];
  if (sw == Swizzle::kZero) return 0;
  if (sw == Swizzle::kOne) return img.format->kind == ValueKind::Float ? 0x3f800000u : 1u;  // 1.0f
  return v.u[static_cast<uint32_t>(sw) - static_cast<uint32_t>(Swizzle::kR)];
}
inline void write_result(const SampledImage& img, const TexelValue& v, uint32_t out[4]) {
  for (uint32_t k = 0; k < 4; ++k) out[k] = swizzled(img, v, k);
}

}  // namespace mosaic::raster::lanes
