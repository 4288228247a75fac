// Deterministic float math; see glsl_math.h. Every function is a fixed
// sequence of IEEE operations, so results are identical on all x86-64 targets
// (the build uses -ffp-contract=off, SSE arithmetic).
#include "compiler/glsl_math.h"

#include "compiler/lane_math.h"

namespace mosaic::math {
namespace {
constexpr float kTwo23 = 8388608.0f;
float abs(float x) { return as_float(as_bits(x) & 0x7fffffffu); }
float copysign(float m, float s) { return as_float((as_bits(m) & 0x7fffffffu) | (as_bits(s) & 0x80000000u)); }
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

// The transcendentals: lane_math.h, shared with the JIT.
float exp(float x) { return lanes::exp(x); }
float exp2(float x) { return lanes::exp2(x); }
float log(float x) { return lanes::log(x); }
float log2(float x) { return lanes::log2(x); }
float sin(float x) { return lanes::sin(x); }
float cos(float x) { return lanes::cos(x); }
float tan(float x) { return lanes::tan(x); }
float asin(float x) { return lanes::asin(x); }
float acos(float x) { return lanes::acos(x); }
float atan(float x) { return lanes::atan(x); }
float sinh(float x) { return lanes::sinh(x); }
float cosh(float x) { return lanes::cosh(x); }
float tanh(float x) { return lanes::tanh(x); }
float asinh(float x) { return lanes::asinh(x); }
float acosh(float x) { return lanes::acosh(x); }
float atanh(float x) { return lanes::atanh(x); }
float pow(float x, float y) { return lanes::pow(x, y); }
float atan2(float y, float x) { return lanes::atan2(y, x); }

float ldexp(float x, int32_t e) {
  if (e > 300) e = 300;
  if (e < -300) e = -300;
  return lanes::scale2<2>(x, e);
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
