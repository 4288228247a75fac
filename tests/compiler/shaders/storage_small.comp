#version 450
// 8- and 16-bit storage (storageBuffer16BitAccess, uniformAndStorageBuffer16BitAccess,
// storagePushConstant16 and the 8-bit ones): std430 structs of 8/16-bit
// members, std140 uniforms, push constants, byte- and halfword-exact stores
// next to bytes nobody writes, and bounds checks on buffers of odd sizes.
// Checked byte by byte in tests/compiler/storage_small_test.cpp.
#extension GL_EXT_shader_16bit_storage : require
#extension GL_EXT_shader_8bit_storage : require
#extension GL_EXT_shader_explicit_arithmetic_types_int16 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int8 : require
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
layout(local_size_x = 8) in;
struct Item {
  uint8_t c;
  int8_t d;
  uint16_t h;
  i16vec2 v;
  u8vec3 w;
  float16_t f;
  f16vec3 fv;
  uint tail;
};
layout(std430, set = 0, binding = 0) readonly buffer In { Item items[]; } inp;
layout(std430, set = 0, binding = 1) writeonly buffer Out { Item items[]; } outp;
layout(std430, set = 0, binding = 2) buffer Bytes { uint8_t b[]; } bytes;
layout(std430, set = 0, binding = 3) buffer Halves { uint16_t h[]; } halves;
layout(std140, set = 0, binding = 4) uniform U {
  uint16_t u16;
  int8_t s8;
  uint8_t u8;
  i16vec3 v3;
  int16_t arr[3];
} u;
layout(std430, set = 0, binding = 5) buffer Odd16 { uint16_t x[]; } odd16;  // 3 bytes
layout(std430, set = 0, binding = 6) buffer Odd8 { uint8_t y[]; } odd8;     // 3 bytes
layout(std430, set = 0, binding = 7) writeonly buffer R { uint r[]; } res;
layout(push_constant) uniform P {
  uint8_t pa;
  int8_t pb;
  int16_t pc;
  uint16_t pd[2];
} pc;

void main() {
  uint g = gl_GlobalInvocationID.x;
  Item x = inp.items[g];
  outp.items[g].c = x.c + pc.pa;
  outp.items[g].d = x.d - int8_t(3);
  outp.items[g].h = x.h * uint16_t(3);
  outp.items[g].v = x.v.yx + i16vec2(pc.pc);
  outp.items[g].w = x.w.zyx + u8vec3(1);
  outp.items[g].f = -x.f;
  outp.items[g].fv = x.fv.zxy;
  outp.items[g].tail = x.tail + 1u;
  bytes.b[2u * g + 1u] = uint8_t(g * 7u + 1u);
  halves.h[2u * g] = uint16_t(g * 1000u + 3u);
  uint o = g * 8u;
  res.r[o + 0] = uint(u.u16) | (uint(u.u8) << 16) | (uint(uint8_t(u.s8)) << 24);
  res.r[o + 1] = uint(int(u.v3.x));
  res.r[o + 2] = uint(uint16_t(u.v3.y)) | (uint(uint16_t(u.v3.z)) << 16);
  res.r[o + 3] = uint(int(u.arr[g % 3u]));
  res.r[o + 4] = uint(pc.pa) | (uint(uint8_t(pc.pb)) << 8) | (uint(uint16_t(pc.pc)) << 16);
  res.r[o + 5] = uint(pc.pd[g & 1u]);
  res.r[o + 6] = uint(odd16.x[1u + (g & 1u)]) | (uint(odd8.y[1u]) << 16) | (uint(odd8.y[3u + (g & 1u)]) << 24);
  res.r[o + 7] = floatBitsToUint(float(x.f));
  if (g == 0u) {
    odd16.x[0] = uint16_t(0x6677);  // bytes 0..1
    odd16.x[1] = uint16_t(0xbeef);  // bytes 2..3: not all in the buffer, dropped
    odd8.y[2] = uint8_t(0x44);
    odd8.y[3] = uint8_t(0x55);      // past the end, dropped
  }
}
