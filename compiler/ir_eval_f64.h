// Semantics of the double-precision pure ops (MOSAIC_IR_F64_OPS) on one lane.
// A double is the register pair (lo, hi); an op reads its operands' words and
// the *Lo / *Hi forms return one half of the double result, so the IR stays
// 32-bit. The arithmetic is C++ double (IEEE binary64: + - * / sqrt correctly
// rounded, fmod/floor/ldexp... exact), which is what Vulkan requires of
// shaderFloat64. Included by ir_eval.h only.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace mosaic::ir::eval {

inline double D(u32 lo, u32 hi) {
  u64 w = W64(lo, hi);
  double d;
  std::memcpy(&d, &w, 8);
  return d;
}
// A NaN result is the canonical quiet NaN, as for 32 bits (canonical_nan in
// ir_eval.h): which NaN operand's payload survives is not fixed by IEEE 754.
inline u64 DB(double d) {
  if (d != d) return 0x7ff8000000000000ull;
  u64 w;
  std::memcpy(&w, &d, 8);
  return w;
}
inline bool dunord(double a, double b) { return a != a || b != b; }
inline double dmin(double x, double y) { return y < x ? y : x; }  // as eval::fmin: NaN x stays
inline double dmax(double x, double y) { return x < y ? y : x; }
inline double dsign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }
inline double dmod_glsl(double x, double y) {  // sign of y, as math::fmod_glsl
  double r = std::fmod(x, y);
  if (r != 0.0 && (std::signbit(r) != std::signbit(y))) r += y;
  return r;
}
inline double dfrexp_mant(double x) {
  if (x == 0.0 || x != x || std::isinf(x)) return x;
  int e;
  return std::frexp(x, &e);
}
inline u32 dfrexp_exp(double x) {
  if (x == 0.0 || x != x || std::isinf(x)) return 0;
  int e;
  std::frexp(x, &e);
  return static_cast<u32>(e);
}
// Out-of-range conversions saturate and NaN gives 0, as the 32-bit ones.
inline u32 dtos(double d) {
  if (d != d) return 0;
  if (d >= 2147483647.0) return 0x7fffffffu;
  if (d <= -2147483648.0) return 0x80000000u;
  return static_cast<u32>(static_cast<int32_t>(d));
}
inline u32 dtou(double d) {
  if (!(d > 0.0)) return 0;
  if (d >= 4294967295.0) return 0xffffffffu;
  return static_cast<u32>(d);
}
inline u64 dtos64(double d) {
  if (d != d) return 0;
  if (d >= 9223372036854775808.0) return (u64(1) << 63) - 1;
  if (d <= -9223372036854775808.0) return u64(1) << 63;
  return static_cast<u64>(static_cast<int64_t>(d));
}
inline u64 dtou64(double d) {
  if (!(d > 0.0)) return 0;
  if (d >= 18446744073709551616.0) return ~u64(0);
  return static_cast<u64>(d);
}

#define E(name) inline u32 ev_##name([[maybe_unused]] u32 a, [[maybe_unused]] u32 b, [[maybe_unused]] u32 c, [[maybe_unused]] u32 d)
// Binary ops on (a, b) = x, (c, d) = y; unary ops on (a, b) = x.
#define MOSAIC_D2(name, expr)                                  \
  E(name##Lo) { double x = D(a, b), y = D(c, d); return lo32(DB(expr)); } \
  E(name##Hi) { double x = D(a, b), y = D(c, d); return hi32(DB(expr)); }
#define MOSAIC_D1(name, expr)                        \
  E(name##Lo) { double x = D(a, b); return lo32(DB(expr)); } \
  E(name##Hi) { double x = D(a, b); return hi32(DB(expr)); }
MOSAIC_D2(DAdd, x + y)
MOSAIC_D2(DSub, x - y)
MOSAIC_D2(DMul, x * y)
MOSAIC_D2(DDiv, x / y)
MOSAIC_D2(DRem, std::fmod(x, y))  // exact; sign of x
MOSAIC_D2(DMod, dmod_glsl(x, y))
MOSAIC_D2(DMin, dmin(x, y))
MOSAIC_D2(DMax, dmax(x, y))
MOSAIC_D1(DFloor, std::floor(x))
MOSAIC_D1(DCeil, std::ceil(x))
MOSAIC_D1(DTrunc, std::trunc(x))
MOSAIC_D1(DRound, std::round(x))           // halves away from zero
MOSAIC_D1(DRoundEven, std::nearbyint(x))   // the default rounding mode: to nearest even
MOSAIC_D1(DFract, x - std::floor(x))       // as math::fract
MOSAIC_D1(DSqrt, std::sqrt(x))             // correctly rounded
MOSAIC_D1(DInverseSqrt, 1.0 / std::sqrt(x))
MOSAIC_D1(DSign, dsign(x))
MOSAIC_D1(DFrexpMant, dfrexp_mant(x))
#undef MOSAIC_D1
#undef MOSAIC_D2
E(DOrdEq) { return B(D(a, b) == D(c, d)); }
E(DOrdNe) { return B(!dunord(D(a, b), D(c, d)) && D(a, b) != D(c, d)); }
E(DOrdLt) { return B(D(a, b) < D(c, d)); }
E(DOrdLe) { return B(D(a, b) <= D(c, d)); }
E(DOrdGt) { return B(D(a, b) > D(c, d)); }
E(DOrdGe) { return B(D(a, b) >= D(c, d)); }
E(DUnordEq) { return B(dunord(D(a, b), D(c, d)) || D(a, b) == D(c, d)); }
E(DUnordNe) { return B(D(a, b) != D(c, d)); }
E(DUnordLt) { return B(dunord(D(a, b), D(c, d)) || D(a, b) < D(c, d)); }
E(DUnordLe) { return B(dunord(D(a, b), D(c, d)) || D(a, b) <= D(c, d)); }
E(DUnordGt) { return B(dunord(D(a, b), D(c, d)) || D(a, b) > D(c, d)); }
E(DUnordGe) { return B(dunord(D(a, b), D(c, d)) || D(a, b) >= D(c, d)); }
E(DIsNan) { return B(D(a, b) != D(a, b)); }
E(DIsInf) { return B(std::isinf(D(a, b))); }
E(DFrexpExp) { return dfrexp_exp(D(a, b)); }
E(DLdexpLo) { return lo32(DB(std::ldexp(D(a, b), S(c)))); }  // exact unless it over/underflows
E(DLdexpHi) { return hi32(DB(std::ldexp(D(a, b), S(c)))); }
E(DToF) { return canonical_nan(U(static_cast<float>(D(a, b)))); }  // round to nearest even
E(FToDLo) { return lo32(DB(static_cast<double>(F(a)))); }  // exact
E(FToDHi) { return hi32(DB(static_cast<double>(F(a)))); }
E(DToS) { return dtos(D(a, b)); }
E(DToU) { return dtou(D(a, b)); }
E(SToDLo) { return lo32(DB(static_cast<double>(S(a)))); }  // exact
E(SToDHi) { return hi32(DB(static_cast<double>(S(a)))); }
E(UToDLo) { return lo32(DB(static_cast<double>(a))); }
E(UToDHi) { return hi32(DB(static_cast<double>(a))); }
E(S64ToDLo) { return lo32(DB(static_cast<double>(S64(a, b)))); }  // round to nearest even
E(S64ToDHi) { return hi32(DB(static_cast<double>(S64(a, b)))); }
E(U64ToDLo) { return lo32(DB(static_cast<double>(W64(a, b)))); }
E(U64ToDHi) { return hi32(DB(static_cast<double>(W64(a, b)))); }
E(DToS64Lo) { return lo32(dtos64(D(a, b))); }
E(DToS64Hi) { return hi32(dtos64(D(a, b))); }
E(DToU64Lo) { return lo32(dtou64(D(a, b))); }
E(DToU64Hi) { return hi32(dtou64(D(a, b))); }
#undef E

}  // namespace mosaic::ir::eval
