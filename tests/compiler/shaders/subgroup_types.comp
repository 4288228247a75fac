#version 450
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_clustered : require
#extension GL_EXT_shader_explicit_arithmetic_types : require
#extension GL_EXT_shader_subgroup_extended_types_int64 : require
#extension GL_EXT_shader_subgroup_extended_types_int16 : require
#extension GL_EXT_shader_subgroup_extended_types_int8 : require
#extension GL_EXT_shader_subgroup_extended_types_float16 : require
// Subgroup operations on 64-, 16- and 8-bit integers, float16 and doubles
// (shaderSubgroupExtendedTypes, shaderFloat64): each invocation writes 32
// words; push constant `mode` 1 leaves only the odd invocations active.
layout(local_size_x_id = 0) in;
layout(set = 0, binding = 0) readonly buffer In { uint a[]; };
layout(set = 0, binding = 1) buffer Out { uint o[]; };
layout(push_constant) uniform P { uint mode; };
void put64(uint base, uint64_t v) { o[base] = uint(v); o[base + 1] = uint(v >> 32); }
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (mode == 1u && (gl_LocalInvocationID.x & 1u) == 0u) return;
  uint x = a[i], b = i * 32u;
  int64_t v = int64_t(x) * 0x100000001l - 3000000000l;
  uint64_t u = uint64_t(x) << 40 | uint64_t(x);
  put64(b + 0, uint64_t(subgroupAdd(v)));
  put64(b + 2, uint64_t(subgroupMin(v)));
  put64(b + 4, uint64_t(subgroupMax(v)));
  put64(b + 6, uint64_t(subgroupInclusiveAdd(v)));
  put64(b + 8, uint64_t(subgroupExclusiveMin(v)));
  put64(b + 10, subgroupExclusiveMin(u));
  put64(b + 12, uint64_t(subgroupMul(int64_t(x % 5u + 1u) << 20)));
  put64(b + 14, uint64_t(subgroupClusteredAdd(v, 4u)));
  put64(b + 16, uint64_t(subgroupShuffleXor(v, 1u)));
  o[b + 18] = subgroupAllEqual(u >> 41) ? 1u : 0u;
  int16_t s = int16_t(int(x) * 700 - 30000);
  o[b + 19] = uint(int(subgroupAdd(s)));
  o[b + 20] = uint(int(subgroupMin(s)));
  o[b + 21] = uint(int(subgroupExclusiveMax(s)));
  uint8_t c = uint8_t(x * 37u);
  o[b + 22] = uint(subgroupAdd(c));
  o[b + 23] = uint(subgroupExclusiveMin(c));
  o[b + 24] = uint(int(subgroupExclusiveMin(int8_t(c))));
  float16_t h = float16_t(x) * float16_t(0.375);
  o[b + 25] = floatBitsToUint(float(subgroupAdd(h)));
  o[b + 26] = floatBitsToUint(float(subgroupInclusiveMul(float16_t(1.0) + float16_t(x % 7u) * float16_t(0.125))));
  o[b + 27] = floatBitsToUint(float(subgroupMax(h)));
  double d = double(x) * 0.1lf + 1e-10lf;
  put64(b + 28, doubleBitsToUint64(subgroupAdd(d)));
  put64(b + 30, doubleBitsToUint64(subgroupExclusiveAdd(d) + subgroupBroadcastFirst(d)));
}
