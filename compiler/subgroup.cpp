#include "compiler/subgroup.h"

#include "compiler/ir_eval.h"

namespace mosaic {
using ir::Op;

const char* subgroup_kind_name(SubgroupKind k) {
  static const char* const kNames[] = {"elect",        "all",          "any",         "all_equal",     "broadcast",
                                       "broadcast_first", "ballot",    "shuffle",     "shuffle_xor",   "shuffle_up",
                                       "shuffle_down", "quad_broadcast", "quad_swap", "reduce",        "inclusive_scan",
                                       "exclusive_scan", "clustered_reduce"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == size_t(SubgroupKind::kCount_));
  return k < SubgroupKind::kCount_ ? kNames[size_t(k)] : "?";
}

bool subgroup_identity(Op op, uint32_t& out) {
  switch (op) {
    case Op::kIAdd: case Op::kUMax: case Op::kBitOr: case Op::kBitXor: case Op::kLOr: case Op::kLNe: out = 0; return true;
    case Op::kIMul: case Op::kLAnd: out = 1; return true;
    case Op::kFAdd: out = 0; return true;            // +0.0
    case Op::kFMul: out = 0x3f800000u; return true;  // 1.0
    case Op::kFMin: out = 0x7f800000u; return true;  // +inf
    case Op::kFMax: out = 0xff800000u; return true;  // -inf
    case Op::kSMin: out = 0x7fffffffu; return true;
    case Op::kSMax: out = 0x80000000u; return true;
    case Op::kUMin: case Op::kBitAnd: out = ~0u; return true;
    default: return false;
  }
}

namespace {

// 64-bit identities and combining steps (kSubgroupWide): integers wrap like
// lower_int64.cpp, doubles are the D* pure ops of ir_eval (same rounding and NaNs).
bool identity64(Op op, uint64_t& out) {
  switch (op) {
    case Op::kIAdd: case Op::kUMax: case Op::kBitOr: case Op::kBitXor: case Op::kFAdd: out = 0; return true;
    case Op::kIMul: out = 1; return true;
    case Op::kFMul: out = 0x3ff0000000000000ull; return true;  // 1.0
    case Op::kFMin: out = 0x7ff0000000000000ull; return true;  // +inf
    case Op::kFMax: out = 0xfff0000000000000ull; return true;  // -inf
    case Op::kSMin: out = 0x7fffffffffffffffull; return true;
    case Op::kSMax: out = 0x8000000000000000ull; return true;
    case Op::kUMin: case Op::kBitAnd: out = ~0ull; return true;
    default: return false;
  }
}

uint64_t double_op(Op lo, Op hi, uint64_t x, uint64_t y) {
  const uint32_t a0 = uint32_t(x), a1 = uint32_t(x >> 32), b0 = uint32_t(y), b1 = uint32_t(y >> 32);
  return ir::eval::pure(lo, a0, a1, b0, b1) | uint64_t(ir::eval::pure(hi, a0, a1, b0, b1)) << 32;
}

uint64_t combine64(Op op, uint64_t x, uint64_t y) {
  switch (op) {
    case Op::kIAdd: return x + y;
    case Op::kIMul: return x * y;
    case Op::kSMin: return int64_t(y) < int64_t(x) ? y : x;
    case Op::kSMax: return int64_t(x) < int64_t(y) ? y : x;
    case Op::kUMin: return y < x ? y : x;
    case Op::kUMax: return x < y ? y : x;
    case Op::kBitAnd: return x & y;
    case Op::kBitOr: return x | y;
    case Op::kBitXor: return x ^ y;
    case Op::kFAdd: return double_op(Op::kDAddLo, Op::kDAddHi, x, y);
    case Op::kFMul: return double_op(Op::kDMulLo, Op::kDMulHi, x, y);
    case Op::kFMin: return double_op(Op::kDMinLo, Op::kDMinHi, x, y);
    case Op::kFMax: return double_op(Op::kDMaxLo, Op::kDMaxHi, x, y);
    case Op::kIEq: return x == y;
    case Op::kFOrdEq: return ir::eval::pure(Op::kDOrdEq, uint32_t(x), uint32_t(x >> 32), uint32_t(y), uint32_t(y >> 32));
    default: return 0;
  }
}

// One subgroup: lanes [0, n) of the arrays, `act` its active lanes. T is the
// value (uint32_t, or uint64_t for kSubgroupWide), `combine` one step of `op`.
template <typename T, typename Combine>
void apply_values(SubgroupKind kind, uint32_t cluster, uint32_t n, uint32_t act, T* d, const T* a, const uint32_t* b,
                  T identity, Combine combine) {
  auto active = [&](uint32_t l) { return l < n && ((act >> l) & 1u); };
  auto lane_of = [&](uint32_t src) { return active(src) ? a[src] : T(0); };
  const uint32_t first = static_cast<uint32_t>(__builtin_ctz(act));
  // Folds lanes [lo, hi) in lane order, starting from the first active one so
  // that float results are exactly the sequential sums the spec describes.
  auto fold = [&](uint32_t lo, uint32_t hi) {
    bool any = false;
    T acc = identity;
    for (uint32_t l = lo; l < hi; ++l) {
      if (!active(l)) continue;
      acc = any ? combine(acc, a[l]) : a[l];
      any = true;
    }
    return acc;
  };
  T all = 1, any = 0, ballot = 0, equal = 1;
  for (uint32_t l = 0; l < n; ++l) {
    if (!active(l)) continue;
    all &= a[l] != 0;
    any |= a[l] != 0;
    if (a[l]) ballot |= T(1) << l;
    if (kind == SubgroupKind::kAllEqual && !combine(a[first], a[l])) equal = 0;
  }
  const T reduced = kind == SubgroupKind::kReduce ? fold(0, n) : T(0);
  for (uint32_t l = 0; l < n; ++l) {
    if (!active(l)) continue;
    T r = 0;
    switch (kind) {
      case SubgroupKind::kElect: r = l == first; break;
      case SubgroupKind::kAll: r = all; break;
      case SubgroupKind::kAny: r = any; break;
      case SubgroupKind::kAllEqual: r = equal; break;
      case SubgroupKind::kBroadcast: case SubgroupKind::kShuffle: r = lane_of(b[l]); break;
      case SubgroupKind::kBroadcastFirst: r = a[first]; break;
      case SubgroupKind::kBallot: r = ballot; break;
      case SubgroupKind::kShuffleXor: r = lane_of(l ^ b[l]); break;
      case SubgroupKind::kShuffleUp: r = b[l] <= l ? lane_of(l - b[l]) : T(0); break;
      case SubgroupKind::kShuffleDown: r = b[l] < kSubgroupSize ? lane_of(l + b[l]) : T(0); break;
      case SubgroupKind::kQuadBroadcast: r = b[l] < 4 ? lane_of((l & ~3u) | b[l]) : T(0); break;
      case SubgroupKind::kQuadSwap: r = b[l] < 3 ? lane_of(l ^ (b[l] + 1)) : T(0); break;
      case SubgroupKind::kReduce: r = reduced; break;
      case SubgroupKind::kInclusiveScan: r = fold(0, l + 1); break;
      case SubgroupKind::kExclusiveScan: r = fold(0, l); break;
      case SubgroupKind::kClusteredReduce: {
        const uint32_t lo = l & ~(cluster - 1);
        r = fold(lo, lo + cluster);
        break;
      }
      default: break;
    }
    d[l] = r;
  }
}

void apply_one(uint32_t imm, uint32_t cluster, uint32_t n, uint32_t act, uint32_t* d, const uint32_t* a,
               const uint32_t* b) {
  const SubgroupKind kind = subgroup_kind(imm);
  const Op op = subgroup_op(imm);
  if (imm & kSubgroupWide) {
    // The (low, high) pairs of src0/src1 as 64-bit values; the lane operand is unused by these kinds.
    uint64_t wa[kSubgroupSize], wd[kSubgroupSize] = {}, id = 0;
    for (uint32_t l = 0; l < n; ++l) wa[l] = a[l] | uint64_t(b[l]) << 32;
    identity64(op, id);
    static const uint32_t kNoLane[kSubgroupSize] = {};
    apply_values<uint64_t>(kind, cluster, n, act, wd, wa, kNoLane, id,
                           [op](uint64_t x, uint64_t y) { return combine64(op, x, y); });
    for (uint32_t l = 0; l < n; ++l)
      if ((act >> l) & 1u) d[l] = kind == SubgroupKind::kAllEqual || !(imm & kSubgroupHigh) ? uint32_t(wd[l]) : uint32_t(wd[l] >> 32);
    return;
  }
  uint32_t identity = 0;
  subgroup_identity(op, identity);
  if (imm & kSubgroupHalf)
    apply_values<uint32_t>(kind, cluster, n, act, d, a, b, identity, [op](uint32_t x, uint32_t y) {
      return ir::eval::pure(Op::kRoundF16, ir::eval::pure(op, x, y, 0, 0), 0, 0, 0);
    });
  else
    apply_values<uint32_t>(kind, cluster, n, act, d, a, b, identity,
                           [op](uint32_t x, uint32_t y) { return ir::eval::pure(op, x, y, 0, 0); });
}

}  // namespace

void subgroup_apply(uint32_t imm, uint32_t imm2, uint32_t lane_count, uint32_t mask, uint32_t* d, const uint32_t* a,
                    const uint32_t* b) {
  const SubgroupKind kind = subgroup_kind(imm);
  if (kind >= SubgroupKind::kCount_) return;
  // Cluster sizes are powers of two (the lowering checks); clamp to the subgroup.
  uint32_t cluster = imm2 == 0 || imm2 > kSubgroupSize ? kSubgroupSize : imm2;
  if (cluster & (cluster - 1)) cluster = kSubgroupSize;
  for (uint32_t base = 0; base < lane_count; base += kSubgroupSize) {
    const uint32_t n = lane_count - base < kSubgroupSize ? lane_count - base : kSubgroupSize;
    const uint32_t act = (mask >> base) & ((1u << n) - 1);
    if (act) apply_one(imm, cluster, n, act, d + base, a + base, b + base);
  }
}

}  // namespace mosaic
