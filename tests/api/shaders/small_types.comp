#version 450
// 8/16-bit integers, float16 and 8/16-bit storage through the loader
// (tests/api/shader_features_test.cpp SmallTypesAndStorage).
#extension GL_EXT_shader_16bit_storage : require
#extension GL_EXT_shader_8bit_storage : require
#extension GL_EXT_shader_explicit_arithmetic_types_int16 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int8 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
layout(local_size_x = 16) in;
layout(std430, set = 0, binding = 0) buffer S {
  int16_t s[16];
  float16_t h[16];
  uint8_t b[32];
} buf;
layout(std140, set = 0, binding = 1) uniform U {
  int8_t k;
  uint16_t m;
} u;
layout(push_constant) uniform P {
  int16_t add;
  uint8_t shift;
} pc;

void main() {
  uint i = gl_LocalInvocationID.x;
  buf.s[i] = buf.s[i] * int16_t(u.k) + pc.add;  // wraps at 16 bits
  buf.h[i] = buf.h[i] * buf.h[i];                // rounded to half
  buf.b[2u * i + 1u] = uint8_t(u.m >> pc.shift) + uint8_t(i);
}
