// Small-float conversions, bit-exact and independent of the compiler's _Float16:
// IEEE binary16, the unsigned 11- and 10-bit floats of B10G11R11, and the shared
// exponent format E5B9G9R9 (Vulkan spec, "Fixed-Point / Floating-Point Data
// Conversions"). All conversions from float round to nearest, ties to even.
#pragma once
#include <cstdint>
#include <cstring>

namespace mosaic::raster {

inline uint32_t float_bits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }
inline float bits_float(uint32_t u) { float f; std::memcpy(&f, &u, 4); return f; }

// Rounds the magnitude bits of a finite float (sign cleared) to a float with
// `mbits` mantissa bits and exponent bias `bias`, `ebits` exponent bits. Returns the
// encoded magnitude; values that round past the largest finite become infinity
// (all-ones exponent, zero mantissa). Denormals of the target are handled.
inline uint32_t round_small_float(uint32_t mag, int mbits, int ebits, int bias) {
  const int exp = int(mag >> 23) - 127;  // unbiased exponent of the float
  const int emin = 1 - bias;             // smallest normal exponent of the target
  const uint32_t inf = ((1u << ebits) - 1) << mbits;
  if (mag == 0) return 0;
  uint32_t mant;   // 24-bit significand with the implicit bit (float denormals have none)
  int e;
  if ((mag >> 23) == 0) { mant = mag & 0x7FFFFF; e = -126; } else { mant = (mag & 0x7FFFFF) | 0x800000; e = exp; }
  // Shift so that the target's last mantissa bit is bit 0: target spacing 2^(e' - mbits).
  int target_e = e < emin ? emin : e;
  int shift = 23 - mbits + (target_e - e);  // bits to drop
  if (shift > 25) return 0;  // far below half the smallest denormal
  uint32_t kept = mant >> shift;
  uint32_t rem = mant & ((1u << shift) - 1);
  uint32_t half = 1u << (shift - 1);
  if (rem > half || (rem == half && (kept & 1))) kept++;
  // kept is the significand in units of 2^(target_e - mbits); below 2^mbits it is a denormal.
  // Re-encode: biased exponent = target_e + bias when kept has the implicit bit.
  uint32_t out;
  if (kept < (1u << mbits)) {
    out = kept;  // denormal (target_e == emin) or zero
  } else {
    if (kept >= (2u << mbits)) { kept >>= 1; target_e++; }  // rounding carried into the next binade
    int be = target_e + bias;
    if (be >= (1 << ebits) - 1) return inf;
    out = (uint32_t(be) << mbits) | (kept & ((1u << mbits) - 1));
  }
  return out;
}

// Value of a small unsigned float magnitude (exponent ebits, mantissa mbits).
inline float expand_small_float(uint32_t v, int mbits, int ebits, int bias) {
  const uint32_t e = v >> mbits, m = v & ((1u << mbits) - 1);
  if (e == (1u << ebits) - 1) return bits_float(m ? 0x7FC00000u : 0x7F800000u);
  if (e == 0) {
    // m * 2^(1 - bias - mbits), exact in float.
    return float(m) * bits_float(uint32_t(127 + 1 - bias - mbits) << 23);
  }
  return bits_float(((e - bias + 127) << 23) | (m << (23 - mbits)));
}

inline uint16_t float_to_half(float f) {
  const uint32_t u = float_bits(f), sign = (u >> 16) & 0x8000, mag = u & 0x7FFFFFFF;
  if (mag > 0x7F800000) return uint16_t(sign | 0x7E00 | ((mag >> 13) & 0x3FF));  // NaN, keep payload top bits
  if (mag == 0x7F800000) return uint16_t(sign | 0x7C00);
  return uint16_t(sign | round_small_float(mag, 10, 5, 15));
}

inline float half_to_float(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000) << 16;
  const uint32_t e = (h >> 10) & 0x1F, m = h & 0x3FF;
  if (e == 31) return bits_float(sign | 0x7F800000 | (m << 13));  // inf / NaN with payload
  return bits_float(sign | float_bits(expand_small_float(h & 0x7FFF, 10, 5, 15)));
}

// Unsigned 11/10-bit floats (spec: negative and -inf -> 0, NaN -> NaN, +inf -> inf,
// finite values too large -> the largest finite value).
inline uint32_t float_to_ufloat(float f, int mbits) {
  const uint32_t u = float_bits(f);
  const uint32_t inf = 0x1Fu << mbits;
  if ((u & 0x7FFFFFFF) > 0x7F800000) return inf | (1u << (mbits - 1));  // NaN
  if (u == 0x7F800000) return inf;
  if (u >> 31) return 0;                                                 // negative, -0, -inf
  uint32_t r = round_small_float(u, mbits, 5, 15);
  return r >= inf ? inf - 1 : r;
}
inline float ufloat_to_float(uint32_t v, int mbits) { return expand_small_float(v, mbits, 5, 15); }

// Shared exponent E5B9G9R9 (spec "Shared Exponent Floating-Point Conversions", N=9, B=15, Emax=31).
// The spec's reals are computed exactly here: every step is a power-of-two scaling
// or a floor of a value exactly representable in double.
inline uint32_t encode_rgb9e5(float r, float g, float b) {
  const double max_val = 65408.0;  // (2^9 - 1) / 2^9 * 2^(31 - 15)
  auto clampc = [&](float x) -> double {
    if (!(x > 0.0f)) return 0.0;  // negative, zero and NaN
    return double(x) > max_val ? max_val : double(x);
  };
  const double rc = clampc(r), gc = clampc(g), bc = clampc(b);
  double maxc = rc > gc ? rc : gc;
  maxc = maxc > bc ? maxc : bc;
  // exp' = max(-B - 1, floor(log2(maxc))) + 1 + B
  int fl = -16;
  if (maxc > 0.0) {
    uint64_t bits; std::memcpy(&bits, &maxc, 8);
    fl = int((bits >> 52) & 0x7FF) - 1023;  // maxc is a float value, so normal as a double
    if (fl < -16) fl = -16;
  }
  int exps = fl + 1 + 15;
  auto scaled = [](double x, int e) {  // floor(x / 2^(e - 15 - 9) + 0.5)
    int k = e - 24;
    double s = x;
    for (; k > 0; --k) s *= 0.5;
    for (; k < 0; ++k) s *= 2.0;
    double fl2 = double(uint64_t(s + 0.5));
    return uint32_t(fl2);
  };
  if (scaled(maxc, exps) == 512) exps++;
  const uint32_t rs = scaled(rc, exps), gs = scaled(gc, exps), bs = scaled(bc, exps);
  return (uint32_t(exps) << 27) | (bs << 18) | (gs << 9) | rs;
}

inline void decode_rgb9e5(uint32_t v, float out[3]) {
  const int e = int(v >> 27) - 15 - 9;
  const float scale = bits_float(uint32_t(127 + e) << 23);  // 2^e, e in [-24, 7]: normal
  out[0] = float(v & 0x1FF) * scale;
  out[1] = float((v >> 9) & 0x1FF) * scale;
  out[2] = float((v >> 18) & 0x1FF) * scale;
}

}  // namespace mosaic::raster
