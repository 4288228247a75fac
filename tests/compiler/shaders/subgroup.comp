#version 450
// Every subgroup operation under a divergence pattern chosen by the push
// constant (0 all lanes, 1 odd local indices, 2 data-dependent, 3 the first 5
// lanes of each subgroup); the local size (spec constant 0) need not be a
// multiple of 8.
// Each invocation writes kOut words; inactive ones write nothing.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_KHR_shader_subgroup_shuffle_relative : require
#extension GL_KHR_shader_subgroup_clustered : require
#extension GL_KHR_shader_subgroup_quad : require
layout(local_size_x_id = 0) in;
layout(push_constant) uniform P { uint mode; } pc;
const uint kOut = 80u;
layout(std430, set = 0, binding = 0) readonly buffer A { uint a[]; };
layout(std430, set = 0, binding = 1) writeonly buffer O { uint o[]; };

uint base;
uint k = 0u;
void put(uint v) { o[base + k] = v; k++; }
void putf(float v) { put(floatBitsToUint(v)); }
void putb(bool v) { put(v ? 1u : 0u); }

void main() {
  uint gid = gl_GlobalInvocationID.x;
  uint lid = gl_LocalInvocationIndex;
  uint x = a[gid];
  uint m = pc.mode;
  bool on = m == 0u ? true : m == 1u ? (lid & 1u) == 1u : m == 2u ? x % 3u != 0u : (lid & 7u) < 5u;
  base = gid * kOut;
  if (!on) return;
  int s = int(x) - 50;
  float fv = float(x % 17u) - 4.0;
  float fm = float(x % 3u) + 0.5;
  bool p = x > 40u;
  uint id = gl_SubgroupInvocationID;
  putb(subgroupElect());                         // 0
  putb(subgroupAll(x > 10u));
  putb(subgroupAny(x > 90u));
  putb(subgroupAllEqual(x / 64u));
  put(subgroupBroadcast(x, 3u));
  put(subgroupBroadcastFirst(x));                // 5
  uvec4 ballot = subgroupBallot(x % 2u == 0u);
  put(ballot.x); put(ballot.y); put(ballot.z); put(ballot.w);
  putb(subgroupInverseBallot(uvec4(0x5au, 0u, 0u, 0u)));  // 10
  putb(subgroupBallotBitExtract(ballot, id ^ 1u));
  put(subgroupBallotBitCount(ballot));
  put(subgroupBallotInclusiveBitCount(ballot));
  put(subgroupBallotExclusiveBitCount(ballot));
  put(subgroupBallotFindLSB(ballot));            // 15
  put(subgroupBallotFindMSB(ballot));
  put(subgroupShuffle(x, (id + 3u) & 7u));
  put(subgroupShuffleXor(x, 1u));
  put(subgroupShuffleUp(x, 2u));
  put(subgroupShuffleDown(x, 1u));               // 20
  put(subgroupAdd(x));
  put(subgroupMul(x % 3u + 1u));
  put(uint(subgroupMin(s)));
  put(subgroupMin(x));
  put(uint(subgroupMax(s)));                     // 25
  put(subgroupMax(x));
  put(subgroupAnd(x | 0x100u));
  put(subgroupOr(x));
  put(subgroupXor(x));
  putb(subgroupAnd(p));                          // 30
  putb(subgroupOr(p));
  putb(subgroupXor(p));
  putf(subgroupAdd(fv));
  putf(subgroupMul(fm));
  putf(subgroupMin(fv));                         // 35
  putf(subgroupMax(fv));
  put(subgroupInclusiveAdd(x));
  put(subgroupExclusiveAdd(x));
  put(uint(subgroupInclusiveMin(s)));
  put(subgroupExclusiveMax(x));                  // 40
  putf(subgroupExclusiveMin(fv));
  putf(subgroupInclusiveMul(fm));
  putb(subgroupExclusiveXor(p));
  put(subgroupClusteredAdd(x, 2u));
  put(subgroupClusteredAdd(x, 4u));              // 45
  put(uint(subgroupClusteredMax(s, 4u)));
  put(subgroupClusteredOr(x, 8u));
  put(subgroupClusteredAdd(x, 1u));
  put(subgroupQuadBroadcast(x, 2u));
  put(subgroupQuadSwapHorizontal(x));            // 50
  put(subgroupQuadSwapVertical(x));
  put(subgroupQuadSwapDiagonal(x));
  put(gl_SubgroupSize);
  put(id);
  put(gl_SubgroupEqMask.x);                      // 55
  put(gl_SubgroupGeMask.x);
  put(gl_SubgroupGtMask.x);
  put(gl_SubgroupLeMask.x);
  put(gl_SubgroupLtMask.x);
  put(gl_SubgroupEqMask.y | gl_SubgroupGeMask.w); // 60
  put(gl_SubgroupID);
  put(gl_NumSubgroups);
  uvec4 v4 = subgroupAdd(uvec4(x, x * 2u, x + 1u, 7u));
  put(v4.x); put(v4.y); put(v4.z); put(v4.w);    // 63..66
  vec2 f2 = subgroupShuffleXor(vec2(fv, fv * 2.0), 2u);
  putf(f2.x); putf(f2.y);                        // 67, 68
  putb(subgroupAllEqual(ivec2(s / 100, 3)));
  put(subgroupBroadcast(x, a[0] & 7u));          // 70: dynamically uniform id (SPIR-V 1.5)
  putb(subgroupAllEqual(fv));
  ivec3 i3 = subgroupInclusiveAdd(ivec3(s, -s, 1));
  put(uint(i3.x)); put(uint(i3.y)); put(uint(i3.z));  // 72..74
  bvec2 b2 = subgroupQuadSwapHorizontal(bvec2(p, !p));
  putb(b2.x); putb(b2.y);                        // 75, 76
  put(subgroupExclusiveAnd(x));
  put(subgroupShuffle(x, id));
  put(k);                                        // 79: all kOut words were written
}
