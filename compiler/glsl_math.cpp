// Deterministic float math; see glsl_math.h. Every function is a fixed
// sequence of IEEE operations, so results are identical on all x86-64 targets
// (the build uses -ffp-contract=off, SSE arithmetic).
#include "compiler/glsl_math.h"

namespace mosaic::math {
namespace {
constexpr float kTwo23 = 8388608.0f;
constexpr float kPi = 3.14159265358979f;
constexpr float kPiOver2 = 1.57079632679490f;
constexpr float kPiOver4 = 0.785398163397448f;
constexpr float kLn2Hi = 0.693145751953125f;  // few mantissa bits: n*kLn2Hi is exact
constexpr float kLn2Lo = 1.428606765330187e-06f;
constexpr float kLog2e = 1.44269504088896f;
float quiet_nan() { return as_float(0x7fc00000u); }
float inf() { return as_float(0x7f800000u); }
float abs(float x) { return as_float(as_bits(x) & 0x7fffffffu); }
float copysign(float m, float s) { return as_float((as_bits(m) & 0x7fffffffu) | (as_bits(s) & 0x80000000u)); }

// x * 2^n for any n, by steps that stay in the normal range.
float scale2(float x, int32_t n) {
  while (n > 127) { x *= as_float(0x7f000000u); n -= 127; }
  while (n < -126) { x *= as_float(0x00800000u); n += 126; }
  return x * as_float(static_cast<uint32_t>(n + 127) << 23);
}

// e^r for |r| <= ln2/2: Taylor to degree 7 (truncation < 1e-8).
float exp_poly(float r) {
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  return p * r + 1.0f;
}

// Natural log of m in [sqrt(1/2), sqrt(2)) through s = (m-1)/(m+1): ln m = 2 atanh(s).
float log_mantissa(float m) {
  float s = (m - 1.0f) / (m + 1.0f);
  float z = s * s;
  float p = 1.0f / 11.0f;
  p = p * z + 1.0f / 9.0f;
  p = p * z + 1.0f / 7.0f;
  p = p * z + 1.0f / 5.0f;
  p = p * z + 1.0f / 3.0f;
  return 2.0f * s + 2.0f * s * (z * p);
}

// Splits finite x > 0 into m * 2^e with m in [sqrt(1/2), sqrt(2)).
void split(float x, float& m, int32_t& e) {
  int32_t bias = 0;
  if (x < as_float(0x00800000u)) { x *= kTwo23; bias = -23; }
  uint32_t b = as_bits(x);
  e = static_cast<int32_t>(b >> 23) - 127 + bias;
  m = as_float((b & 0x007fffffu) | 0x3f800000u);
  if (m > 1.41421356f) { m *= 0.5f; e += 1; }
}

// sin and cos of r in [-pi/4, pi/4]: Taylor polynomials (error < 2e-9).
float sin_poly(float r) {
  float z = r * r;
  float p = 1.0f / 362880.0f;
  p = p * z - 1.0f / 5040.0f;
  p = p * z + 1.0f / 120.0f;
  p = p * z - 1.0f / 6.0f;
  return r + r * z * p;
}
float cos_poly(float r) {
  float z = r * r;
  float p = 1.0f / 40320.0f;
  p = p * z - 1.0f / 720.0f;
  p = p * z + 1.0f / 24.0f;
  p = p * z - 0.5f;
  return 1.0f + z * p;
}

// x = k*pi/2 + r (Cody-Waite, three-part pi/2); quadrant k mod 4.
float reduce_half_pi(float x, int32_t& quadrant) {
  float k = floor(x * 0.636619772367581f + 0.5f);
  float r = x - k * 1.5703125f;
  r = r - k * 4.837512969970703125e-4f;
  r = r - k * 7.54978995489188216e-8f;
  // |k| < 2^31 is guaranteed by the caller; the quadrant is k mod 4.
  quadrant = static_cast<int32_t>(static_cast<int64_t>(k) & 3);
  return r;
}
}  // namespace

float trunc(float x) {
  if (!(abs(x) < kTwo23)) return x;  // integral already, inf or NaN
  return copysign(static_cast<float>(static_cast<int32_t>(x)), x);
}
float floor(float x) {
  float t = trunc(x);
  return t > x ? t - 1.0f : t;
}
float ceil(float x) {
  float t = trunc(x);
  return t < x ? copysign(t + 1.0f, x) : t;
}
float round_even(float x) {
  if (!(abs(x) < kTwo23)) return x;
  float a = abs(x);
  float r = (a + kTwo23) - kTwo23;  // the add rounds to nearest even
  return copysign(r, x);
}
float round_away(float x) {
  float t = trunc(x);
  if (abs(x - t) >= 0.5f) t += copysign(1.0f, x);
  return t;
}
float fract(float x) { return x - floor(x); }
float sqrt(float x) { return __builtin_sqrtf(x); }  // IEEE correctly rounded (sqrtss)
float inverse_sqrt(float x) { return 1.0f / sqrt(x); }

float exp(float x) {
  if (is_nan(x)) return x;
  if (x > 88.8f) return inf();
  if (x < -104.0f) return 0.0f;
  float k = floor(x * kLog2e + 0.5f);
  float r = (x - k * kLn2Hi) - k * kLn2Lo;
  return scale2(exp_poly(r), static_cast<int32_t>(k));
}
float exp2(float x) {
  if (is_nan(x)) return x;
  if (x >= 128.0f) return inf();
  if (x < -150.0f) return 0.0f;
  float k = floor(x + 0.5f);
  float f = x - k;  // exact, |f| <= 1/2
  return scale2(exp_poly(f * 0.693147180559945f), static_cast<int32_t>(k));
}
float log(float x) {
  if (is_nan(x) || x < 0.0f) return quiet_nan();
  if (x == 0.0f) return -inf();
  if (is_inf(x)) return x;
  float m;
  int32_t e;
  split(x, m, e);
  float fe = static_cast<float>(e);
  return fe * kLn2Hi + (log_mantissa(m) + fe * kLn2Lo);
}
float log2(float x) {
  if (is_nan(x) || x < 0.0f) return quiet_nan();
  if (x == 0.0f) return -inf();
  if (is_inf(x)) return x;
  float m;
  int32_t e;
  split(x, m, e);
  return static_cast<float>(e) + log_mantissa(m) * kLog2e;
}
float pow(float x, float y) { return exp2(y * log2(x)); }  // the spec's definition

float sin(float x) {
  if (is_nan(x) || is_inf(x)) return quiet_nan();
  if (abs(x) > 1.0e9f) return 0.0f;  // outside any useful range; deterministic
  int32_t q;
  float r = reduce_half_pi(x, q);
  switch (q) {
    case 0: return sin_poly(r);
    case 1: return cos_poly(r);
    case 2: return -sin_poly(r);
    default: return -cos_poly(r);
  }
}
float cos(float x) {
  if (is_nan(x) || is_inf(x)) return quiet_nan();
  if (abs(x) > 1.0e9f) return 1.0f;
  int32_t q;
  float r = reduce_half_pi(x, q);
  switch (q) {
    case 0: return cos_poly(r);
    case 1: return -sin_poly(r);
    case 2: return -cos_poly(r);
    default: return sin_poly(r);
  }
}
float tan(float x) { return sin(x) / cos(x); }

float atan(float x) {
  if (is_nan(x)) return x;
  float a = abs(x);
  float base = 0.0f;
  if (a > 2.414213562373095f) {
    base = kPiOver2;
    a = -1.0f / a;
  } else if (a > 0.4142135623730950f) {
    base = kPiOver4;
    a = (a - 1.0f) / (a + 1.0f);
  }
  float z = a * a;
  float p = 8.05374449538e-2f;
  p = p * z - 1.38776856032e-1f;
  p = p * z + 1.99777106478e-1f;
  p = p * z - 3.33329491539e-1f;
  float r = base + (p * z * a + a);
  return copysign(r, x);
}
float atan2(float y, float x) {
  if (is_nan(x) || is_nan(y)) return quiet_nan();
  if (x == 0.0f) {
    if (y == 0.0f) return 0.0f;  // undefined in GLSL
    return copysign(kPiOver2, y);
  }
  if (is_inf(x) && is_inf(y)) {
    float a = x > 0.0f ? kPiOver4 : 3.0f * kPiOver4;
    return copysign(a, y);
  }
  float r = atan(y / x);
  if (x < 0.0f) r = y < 0.0f ? r - kPi : r + kPi;
  return r;
}
float asin(float x) {
  if (!(abs(x) <= 1.0f)) return quiet_nan();
  return atan2(x, sqrt((1.0f - x) * (1.0f + x)));
}
float acos(float x) {
  if (!(abs(x) <= 1.0f)) return quiet_nan();
  return atan2(sqrt((1.0f - x) * (1.0f + x)), x);
}
float sinh(float x) { return (exp(x) - exp(-x)) * 0.5f; }
float cosh(float x) { return (exp(x) + exp(-x)) * 0.5f; }
float tanh(float x) {
  if (is_nan(x)) return x;
  if (abs(x) > 10.0f) return copysign(1.0f, x);
  float e = exp(2.0f * x);
  return (e - 1.0f) / (e + 1.0f);
}
float asinh(float x) {
  float a = abs(x);
  return copysign(log(a + sqrt(a * a + 1.0f)), x);
}
float acosh(float x) {
  if (!(x >= 1.0f)) return quiet_nan();
  return log(x + sqrt(x * x - 1.0f));
}
float atanh(float x) {
  if (!(abs(x) < 1.0f)) return abs(x) == 1.0f ? copysign(inf(), x) : quiet_nan();
  return 0.5f * log((1.0f + x) / (1.0f - x));
}

float ldexp(float x, int32_t e) {
  if (e > 300) e = 300;
  if (e < -300) e = -300;
  return scale2(x, e);
}
float frexp_mantissa(float x) {
  if (x == 0.0f || is_nan(x) || is_inf(x)) return x;
  if (abs(x) < as_float(0x00800000u)) x *= kTwo23;  // subnormal: normalise first
  return as_float((as_bits(x) & 0x807fffffu) | 0x3f000000u);  // [0.5, 1)
}
int32_t frexp_exponent(float x) {
  if (x == 0.0f || is_nan(x) || is_inf(x)) return 0;
  int32_t bias = 0;
  if (abs(x) < as_float(0x00800000u)) { x *= kTwo23; bias = -23; }
  return static_cast<int32_t>((as_bits(x) >> 23) & 0xffu) - 126 + bias;
}
float frem(float x, float y) { return __builtin_fmodf(x, y); }  // exact; no rounding involved
float fmod_glsl(float x, float y) {
  float r = __builtin_fmodf(x, y);
  if (r != 0.0f && ((as_bits(r) ^ as_bits(y)) & 0x80000000u)) r += y;
  return r;
}

uint16_t float_to_half(float f) {
  uint32_t b = as_bits(f);
  uint32_t sign = (b >> 16) & 0x8000u;
  uint32_t a = b & 0x7fffffffu;
  if (a > 0x7f800000u) return static_cast<uint16_t>(sign | 0x7e00u);
  if (a >= 0x477ff000u) return static_cast<uint16_t>(sign | 0x7c00u);  // rounds to >= 65520: inf
  if (a < 0x38800000u) {  // subnormal half (or zero): round a * 2^24 to an integer
    float v = as_float(a) * 16777216.0f;
    uint32_t m = static_cast<uint32_t>(round_even(v));
    return static_cast<uint16_t>(sign | m);
  }
  uint32_t m = a + 0xc8000000u;  // rebias exponent from 127 to 15
  uint32_t round = 0xfffu + ((m >> 13) & 1u);
  return static_cast<uint16_t>(sign | ((m + round) >> 13));
}
float half_to_float(uint16_t h) {
  uint32_t sign = (h & 0x8000u) << 16;
  uint32_t e = (h >> 10) & 0x1fu;
  uint32_t m = h & 0x3ffu;
  if (e == 0) return copysign(static_cast<float>(m) * as_float(0x33800000u), as_float(sign));  // m * 2^-24
  if (e == 31) return as_float(sign | 0x7f800000u | (m << 13));
  return as_float(sign | ((e + 112) << 23) | (m << 13));
}

}  // namespace mosaic::math
