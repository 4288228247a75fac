// Mosaic's own float math (DESIGN §2): the same bits on every machine, for
// the interpreter, constant folding and (through calls) the JIT. Only IEEE
// basic operations (+ - * / sqrt, exactly rounded) and bit manipulation are
// used; nothing here calls libm's transcendental functions. Accuracy targets
// the Vulkan spec's table (exp/exp2: 3+2|x| ULP, log/log2: 3 ULP or 2^-21
// absolute in [0.5,2], sin/cos: 2^-11 absolute in [-pi,pi], atan family 4096 ULP).
#pragma once
#include <cstdint>
#include <cstring>

namespace mosaic::math {

inline float as_float(uint32_t u) { float f; std::memcpy(&f, &u, 4); return f; }
inline uint32_t as_bits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }
inline bool is_nan(float x) { return (as_bits(x) & 0x7fffffffu) > 0x7f800000u; }
inline bool is_inf(float x) { return (as_bits(x) & 0x7fffffffu) == 0x7f800000u; }

float trunc(float x);
float floor(float x);
float ceil(float x);
float round_even(float x);
float round_away(float x);  // GLSL round(): halves away from zero
float fract(float x);
float sqrt(float x);
float inverse_sqrt(float x);
float exp(float x);
float exp2(float x);
float log(float x);
float log2(float x);
float pow(float x, float y);
float sin(float x);
float cos(float x);
float tan(float x);
float asin(float x);
float acos(float x);
float atan(float x);
float atan2(float y, float x);
float sinh(float x);
float cosh(float x);
float tanh(float x);
float asinh(float x);
float acosh(float x);
float atanh(float x);
float ldexp(float x, int32_t e);
float frexp_mantissa(float x);
int32_t frexp_exponent(float x);
float fmod_glsl(float x, float y);  // OpFMod: sign of y
float frem(float x, float y);       // OpFRem: sign of x
uint16_t float_to_half(float f);    // round to nearest even
float half_to_float(uint16_t h);

}  // namespace mosaic::math
