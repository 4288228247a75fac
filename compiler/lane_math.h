// The transcendental functions of glsl_math.h, written once over a lane type
// so that the interpreter (float, int32_t, bool) and the JIT (LLVM vectors of
// the SIMD width, compiler/jit/jit_codegen_math.cpp) run the same sequence of
// IEEE operations and get the same bits (DESIGN §2). Branch-free: every lane
// computes every path on a harmless input, and selects pick the result, so a
// vector instantiation needs no per-lane control flow.
//
// A lane type provides: arithmetic and comparisons on F (float lanes) and I
// (int32 lanes), with float / int32_t constants on either side; & and | on M
// (masks); and the free functions select(M, a, b), bits(F) -> I,
// from_bits(I) -> F, to_int(F) -> I (truncating; only called in range),
// to_float(I) -> F, floor(F), sqrt(F), fconst(F, float) and iconst(F, int32_t)
// (constants of x's width). NaN results may be any NaN: callers canonicalise.
#pragma once
#include <cstdint>

#include "compiler/glsl_math.h"

namespace mosaic::math::lanes {

// The scalar lane type, for the interpreter and constant folding.
inline float select(bool m, float a, float b) { return m ? a : b; }
inline int32_t select(bool m, int32_t a, int32_t b) { return m ? a : b; }
inline int32_t bits(float x) { return static_cast<int32_t>(as_bits(x)); }
inline float from_bits(int32_t i) { return as_float(static_cast<uint32_t>(i)); }
inline int32_t to_int(float x) { return static_cast<int32_t>(x); }
inline float to_float(int32_t i) { return static_cast<float>(i); }
inline float floor(float x) { return math::floor(x); }
inline float sqrt(float x) { return math::sqrt(x); }
inline float fconst(float, float v) { return v; }
inline int32_t iconst(float, int32_t v) { return v; }

constexpr float kPi = 3.14159265358979f;
constexpr float kPiOver2 = 1.57079632679490f;
constexpr float kPiOver4 = 0.785398163397448f;
constexpr float kLn2Hi = 0.693145751953125f;  // few mantissa bits: n*kLn2Hi is exact
constexpr float kLn2Lo = 1.428606765330187e-06f;
constexpr float kLog2e = 1.44269504088896f;
constexpr int32_t kSignBit = INT32_MIN;
constexpr int32_t kAbsMask = 0x7fffffff;
constexpr int32_t kQuietNan = 0x7fc00000;
constexpr int32_t kInf = 0x7f800000;

template <class F> F abs(F x) { return from_bits(bits(x) & kAbsMask); }
template <class F> F copysign(F m, F s) { return from_bits((bits(m) & kAbsMask) | (bits(s) & kSignBit)); }
template <class F> auto is_nan(F x) { return (bits(x) & kAbsMask) > kInf; }
template <class F> F quiet_nan(F x) { return from_bits(iconst(x, kQuietNan)); }
template <class F> F inf(F x) { return from_bits(iconst(x, kInf)); }

// x * 2^n, in `steps` steps of 2^127 or 2^-126 that keep every factor normal
// (steps must cover n: 1 for |n| <= 253, 2 for |n| <= 380).
template <int kSteps, class F, class I> F scale2(F x, I n) {
  for (int s = 0; s < kSteps; ++s) {
    auto big = n > 127;
    x = select(big, x * 0x1p127f, x);
    n = select(big, n - 127, n);
  }
  for (int s = 0; s < kSteps; ++s) {
    auto small = n < -126;
    x = select(small, x * 0x1p-126f, x);
    n = select(small, n + 126, n);
  }
  return x * from_bits((n + 127) << 23);
}

// e^r for |r| <= ln2/2: Taylor to degree 7 (truncation < 1e-8).
template <class F> F exp_poly(F r) {
  F p = r * (1.0f / 5040.0f) + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  return p * r + 1.0f;
}

// Natural log of m in [sqrt(1/2), sqrt(2)) through s = (m-1)/(m+1): ln m = 2 atanh(s).
template <class F> F log_mantissa(F m) {
  F s = (m - 1.0f) / (m + 1.0f);
  F z = s * s;
  F p = z * (1.0f / 11.0f) + 1.0f / 9.0f;
  p = p * z + 1.0f / 7.0f;
  p = p * z + 1.0f / 5.0f;
  p = p * z + 1.0f / 3.0f;
  return s * 2.0f + s * 2.0f * (z * p);
}

// Finite x > 0 as m * 2^e with m in [sqrt(1/2), sqrt(2)); returns e.
template <class F> auto split(F x, F& m) {
  auto sub = x < 0x1p-126f;  // subnormal: normalise first
  x = select(sub, x * 8388608.0f, x);
  auto b = bits(x);
  auto e = (b >> 23) - 127 + select(sub, iconst(x, -23), iconst(x, 0));
  m = from_bits((b & 0x007fffff) | 0x3f800000);
  auto big = m > 1.41421356f;
  m = select(big, m * 0.5f, m);
  return select(big, e + 1, e);
}

// sin and cos of r in [-pi/4, pi/4]: Taylor polynomials (error < 2e-9).
template <class F> F sin_poly(F r) {
  F z = r * r;
  F p = z * (1.0f / 362880.0f) - 1.0f / 5040.0f;
  p = p * z + 1.0f / 120.0f;
  p = p * z - 1.0f / 6.0f;
  return r + r * z * p;
}
template <class F> F cos_poly(F r) {
  F z = r * r;
  F p = z * (1.0f / 40320.0f) - 1.0f / 720.0f;
  p = p * z + 1.0f / 24.0f;
  p = p * z - 0.5f;
  return z * p + 1.0f;
}

// x = k*pi/2 + r (Cody-Waite, three-part pi/2) for |x| <= 1e9; returns k mod 4.
template <class F> auto reduce_half_pi(F x, F& r) {
  F k = floor(x * 0.636619772367581f + 0.5f);
  r = x - k * 1.5703125f;
  r = r - k * 4.837512969970703125e-4f;
  r = r - k * 7.54978995489188216e-8f;
  return to_int(k) & 3;
}

template <class F> F exp(F x) {
  auto in_range = (x <= 88.8f) & (x >= -104.0f);  // false for NaN
  F xc = select(in_range, x, fconst(x, 0.0f));
  F k = floor(xc * kLog2e + 0.5f);
  F r = (xc - k * kLn2Hi) - k * kLn2Lo;
  F v = scale2<1>(exp_poly(r), to_int(k));
  v = select(x > 88.8f, inf(x), v);
  v = select(x < -104.0f, fconst(x, 0.0f), v);
  return select(is_nan(x), x, v);
}
template <class F> F exp2(F x) {
  auto in_range = (x < 128.0f) & (x >= -150.0f);  // false for NaN
  F xc = select(in_range, x, fconst(x, 0.0f));
  F k = floor(xc + 0.5f);
  F f = xc - k;  // exact, |f| <= 1/2
  F v = scale2<1>(exp_poly(f * 0.693147180559945f), to_int(k));
  v = select(x >= 128.0f, inf(x), v);
  v = select(x < -150.0f, fconst(x, 0.0f), v);
  return select(is_nan(x), x, v);
}
// The special cases of log and log2: NaN or negative -> NaN, 0 -> -inf, inf -> inf.
template <class F> F log_special(F x, F v) {
  v = select(x == inf(x), x, v);
  v = select(x == 0.0f, -inf(x), v);
  return select(is_nan(x) | (x < 0.0f), quiet_nan(x), v);
}
template <class F> F log(F x) {
  auto ok = (x > 0.0f) & (x < inf(x));
  F m;
  F fe = to_float(split(select(ok, x, fconst(x, 1.0f)), m));
  return log_special(x, fe * kLn2Hi + (log_mantissa(m) + fe * kLn2Lo));
}
template <class F> F log2(F x) {
  auto ok = (x > 0.0f) & (x < inf(x));
  F m;
  F fe = to_float(split(select(ok, x, fconst(x, 1.0f)), m));
  return log_special(x, fe + log_mantissa(m) * kLog2e);
}
template <class F> F pow(F x, F y) { return exp2(y * log2(x)); }  // the spec's definition

// sin (or cos, with kCos) through the quadrant of the reduction.
template <bool kCos, class F> F sin_cos(F x) {
  auto finite = abs(x) < inf(x);
  auto reduced = abs(x) <= 1.0e9f;  // false for NaN and inf too
  F r;
  auto q = reduce_half_pi(select(reduced, x, fconst(x, 0.0f)), r);
  if (kCos) q = q + 1;  // cos x = sin(x + pi/2)
  F s = sin_poly(r), c = cos_poly(r);
  F v = select((q & 1) != 0, c, s);
  v = select((q & 2) != 0, -v, v);
  v = select(reduced, v, fconst(x, kCos ? 1.0f : 0.0f));  // outside any useful range; deterministic
  return select(finite, v, quiet_nan(x));
}
template <class F> F sin(F x) { return sin_cos<false>(x); }
template <class F> F cos(F x) { return sin_cos<true>(x); }
template <class F> F tan(F x) { return sin(x) / cos(x); }

template <class F> F atan(F x) {
  F a = abs(x);
  auto big = a > 2.414213562373095f;
  auto mid = (a > 0.4142135623730950f) & (a <= 2.414213562373095f);
  F base = select(big, fconst(x, kPiOver2), select(mid, fconst(x, kPiOver4), fconst(x, 0.0f)));
  a = select(big, -1.0f / select(big, a, fconst(x, 1.0f)), select(mid, (a - 1.0f) / (a + 1.0f), a));
  F z = a * a;
  F p = z * 8.05374449538e-2f - 1.38776856032e-1f;
  p = p * z + 1.99777106478e-1f;
  p = p * z - 3.33329491539e-1f;
  F r = base + (p * z * a + a);
  return select(is_nan(x), x, copysign(r, x));
}
template <class F> F atan2(F y, F x) {
  auto x0 = x == 0.0f;
  F r = atan(y / select(x0, fconst(x, 1.0f), x));
  r = select(x < 0.0f, select(y < 0.0f, r - kPi, r + kPi), r);
  auto both_inf = (abs(x) == inf(x)) & (abs(y) == inf(y));
  r = select(both_inf, copysign(select(x > 0.0f, fconst(x, kPiOver4), fconst(x, 3.0f * kPiOver4)), y), r);
  r = select(x0, select(y == 0.0f, fconst(x, 0.0f) /* undefined in GLSL */, copysign(fconst(x, kPiOver2), y)), r);
  return select(is_nan(x) | is_nan(y), quiet_nan(x), r);
}
template <class F> F asin(F x) {
  F r = atan2(x, sqrt((1.0f - x) * (x + 1.0f)));
  return select(abs(x) <= 1.0f, r, quiet_nan(x));
}
template <class F> F acos(F x) {
  F r = atan2(sqrt((1.0f - x) * (x + 1.0f)), x);
  return select(abs(x) <= 1.0f, r, quiet_nan(x));
}
template <class F> F sinh(F x) { return (exp(x) - exp(-x)) * 0.5f; }
template <class F> F cosh(F x) { return (exp(x) + exp(-x)) * 0.5f; }
template <class F> F tanh(F x) {
  F e = exp(x * 2.0f);
  F r = (e - 1.0f) / (e + 1.0f);
  r = select(abs(x) > 10.0f, copysign(fconst(x, 1.0f), x), r);
  return select(is_nan(x), x, r);
}
template <class F> F asinh(F x) {
  F a = abs(x);
  return copysign(log(a + sqrt(a * a + 1.0f)), x);
}
template <class F> F acosh(F x) {
  F r = log(x + sqrt(x * x - 1.0f));
  return select(x >= 1.0f, r, quiet_nan(x));
}
template <class F> F atanh(F x) {
  F r = log((x + 1.0f) / (1.0f - x)) * 0.5f;
  r = select(abs(x) == 1.0f, copysign(inf(x), x), r);
  return select(abs(x) <= 1.0f, r, quiet_nan(x));
}

}  // namespace mosaic::math::lanes
