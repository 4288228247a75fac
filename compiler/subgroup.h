// Subgroup operations (SPIR-V OpGroupNonUniform*) for one SIMD group, shared
// by every backend: the interpreter and the JIT hand over the lanes of the
// operands and the execution mask, and `subgroup_apply` computes the result
// of every active lane. A subgroup is an aligned run of kSubgroupSize lanes of
// one SIMD group (a 16-lane group holds two); no operation crosses subgroups.
//
// The IR instruction is Op::kSubgroup: src0 the value, src1 the lane operand
// (id, mask, delta, quad index or direction), imm = subgroup_imm(kind, op),
// imm2 the cluster size (kClusteredReduce). Ballot-derived operations
// (InverseBallot, BitExtract, BitCount, FindLSB/MSB) and the SubgroupXxMask
// built-ins are per-lane arithmetic on SubgroupLocalInvocationId, lowered to
// pure IR ops (lower_subgroup.cpp).
#pragma once
#include <cstdint>

#include "compiler/ir.h"

namespace mosaic {

constexpr uint32_t kSubgroupSize = 8;  // VkPhysicalDeviceSubgroupProperties::subgroupSize

enum class SubgroupKind : uint8_t {
  kElect,            // true in the lowest active lane
  kAll, kAny,        // of the bool src0 over the active lanes
  kAllEqual,         // src0 compares equal (with `op`: kIEq or kFOrdEq) to the first active lane's
  kBroadcast,        // src0 of lane src1
  kBroadcastFirst,   // src0 of the lowest active lane
  kBallot,           // bit i: lane i is active and src0 is true (word 0 of the uvec4)
  kShuffle,          // src0 of lane src1
  kShuffleXor,       // src0 of lane id ^ src1
  kShuffleUp,        // src0 of lane id - src1
  kShuffleDown,      // src0 of lane id + src1
  kQuadBroadcast,    // src0 of lane src1 of the quad
  kQuadSwap,         // src0 of the quad's lane id ^ (src1 + 1): 0 horizontal, 1 vertical, 2 diagonal
  kReduce,           // `op` over the active lanes
  kInclusiveScan,    // `op` over the active lanes up to and including this one
  kExclusiveScan,    // `op` over the active lanes before this one (identity when none)
  kClusteredReduce,  // `op` over the active lanes of the aligned cluster of imm2 lanes
  kCount_
};

// imm of an Op::kSubgroup instruction: the kind and, for the arithmetic kinds
// and kAllEqual, the pure binary ir::Op that combines two lanes.
// Flags of imm for the arithmetic kinds and kAllEqual on other widths
// (shaderSubgroupExtendedTypes, doubles):
//   kSubgroupWide: 64-bit values, src0 the low and src1 the high words; `op` is
//     the 32-bit op naming the operation (kIAdd, kSMin, kFAdd, kFOrdEq, ...:
//     kF* ops on doubles); the result is the low word, or the high word with
//     kSubgroupHigh (two instructions per value).
//   kSubgroupHalf: float16 values (held as float32): every combining step is
//     rounded to half, as a sequence of float16 operations would be.
constexpr uint32_t kSubgroupWide = 1u << 24, kSubgroupHigh = 1u << 25, kSubgroupHalf = 1u << 26;
inline uint32_t subgroup_imm(SubgroupKind k, ir::Op op = ir::Op::kCopy) {
  return uint32_t(k) | (uint32_t(op) << 8);
}
inline SubgroupKind subgroup_kind(uint32_t imm) { return SubgroupKind(imm & 0xffu); }
inline ir::Op subgroup_op(uint32_t imm) { return ir::Op((imm >> 8) & 0xffffu); }
const char* subgroup_kind_name(SubgroupKind k);

// The identity of a combining op (Vulkan spec, "Subgroup arithmetic"), or
// false when `op` is not one of the reduction operators.
bool subgroup_identity(ir::Op op, uint32_t& out);

// Computes d[l] for every lane l < lane_count (<= abi::kMaxSimdWidth) whose
// bit is set in `mask`; other lanes of d are left alone. Reads of inactive or
// nonexistent lanes (shuffles, broadcasts) give 0. `a` and `b` are the lanes
// of src0 and src1 (zeros when absent); d may not alias them.
void subgroup_apply(uint32_t imm, uint32_t imm2, uint32_t lane_count, uint32_t mask, uint32_t* d, const uint32_t* a,
                    const uint32_t* b);

}  // namespace mosaic
