// Which registers' NaN payloads no result can observe (passes.h:
// unobserved_nan_payloads).
//
// ir_eval.h gives arithmetic NaN results the canonical quiet NaN, since the
// payload of a NaN result is open in IEEE 754 and in LLVM IR. The JIT pays a
// compare and a select for that after every float op; it can skip them where
// the register's readers cannot tell one NaN from another. A reader of x is
// fine when, for any two NaNs in x, its result is the same or both are NaNs:
//  - ops that give a NaN (made canonical) for a NaN operand, or a result that
//    depends only on whether x is a NaN (compares, IsNan, conversions to
//    integers, which give 0): kAgnostic below;
//  - ops that pass x through unchanged or with its sign changed (Copy,
//    Select's values, FNegate, FAbs, FMin/FMax/FClamp, FSign), provided their
//    own result is such a register too: kPassThrough.
// Anything else (stores, integer and bit ops on the bits, ops evaluated per
// lane in the runtime, cross-lane and image operands, construct conditions)
// sees the payload. The rule is applied backwards to a fixed point, so a phi
// whose value is stored keeps canonical NaNs in every copy that feeds it.
#include <vector>

#include "compiler/passes.h"

namespace mosaic::ir {

namespace {

enum class Use : uint8_t { kObserves, kAgnostic, kPassThrough };

Use use_of(Op op, int operand) {
  switch (op) {
    case Op::kFAdd: case Op::kFSub: case Op::kFMul: case Op::kFDiv: case Op::kFMix: case Op::kFma:
    case Op::kSqrt: case Op::kInverseSqrt: case Op::kFloor: case Op::kCeil: case Op::kTrunc: case Op::kRound:
    case Op::kRoundEven: case Op::kFract:
    case Op::kExp: case Op::kExp2: case Op::kLog: case Op::kLog2: case Op::kPow:
    case Op::kSin: case Op::kCos: case Op::kTan: case Op::kAsin: case Op::kAcos: case Op::kAtan: case Op::kAtan2:
    case Op::kSinh: case Op::kCosh: case Op::kTanh: case Op::kAsinh: case Op::kAcosh: case Op::kAtanh:
    case Op::kFOrdEq: case Op::kFOrdNe: case Op::kFOrdLt: case Op::kFOrdLe: case Op::kFOrdGt: case Op::kFOrdGe:
    case Op::kFUnordEq: case Op::kFUnordNe: case Op::kFUnordLt: case Op::kFUnordLe: case Op::kFUnordGt:
    case Op::kFUnordGe: case Op::kIsNan: case Op::kIsInf: case Op::kFToS: case Op::kFToU: case Op::kStep:
      return Use::kAgnostic;
    case Op::kSelect: return operand == 0 ? Use::kObserves : Use::kPassThrough;
    case Op::kCopy: case Op::kFNegate: case Op::kFAbs: case Op::kFMin: case Op::kFMax: case Op::kFClamp:
    case Op::kFSign:
      return Use::kPassThrough;
    default: return Use::kObserves;
  }
}

}  // namespace

std::vector<uint8_t> unobserved_nan_payloads(const Program& p) {
  std::vector<uint8_t> free(p.regs.size(), 1);
  auto observe = [&](Reg r) {
    if (r != kNoReg && r < free.size()) free[r] = 0;
  };
  for (size_t r = 0; r < p.regs.size(); ++r)
    if (p.regs[r].is_const) free[r] = 0;
  for (const Node& n : p.nodes) observe(n.cond);
  for (const ImageInst& ii : p.images) {
    ii.for_each_src(observe);
    for (Reg x : ii.result) observe(x);
  }
  for (const Atomic64& a : p.atomics64)
    for (int k = 0; k < 2; ++k) {
      observe(a.value[k]);
      observe(a.cmp[k]);
      observe(a.result[k]);
    }
  for (const Inst& in : p.insts) {
    if (!is_pure(in.op)) {
      for (Reg x : in.src) observe(x);
      observe(in.dst);  // written by memory or the runtime: its bits are what they are
      continue;
    }
    for (int k = 0; k < 4; ++k)
      if (use_of(in.op, k) == Use::kObserves) observe(in.src[k]);
  }
  // A pass-through reader makes its operand as observed as its own result.
  bool changed = true;
  while (changed) {
    changed = false;
    for (const Inst& in : p.insts) {
      if (!is_pure(in.op) || in.dst == kNoReg || free[in.dst]) continue;
      for (int k = 0; k < 4; ++k) {
        const Reg x = in.src[k];
        if (x == kNoReg || x >= free.size() || !free[x] || use_of(in.op, k) != Use::kPassThrough) continue;
        free[x] = 0;
        changed = true;
      }
    }
  }
  return free;
}

}  // namespace mosaic::ir
