// JIT code generation: pure operations. The ones below are inlined as vector
// code whose result is provably the one ir_eval.h defines (IEEE + - * / sqrt
// and roundings, compares, integer ops with their defined out-of-range cases
// as selects); transcendentals are the interpreter's own templates
// (jit_codegen_math.cpp); every other op calls ir_eval.h itself per lane
// through mosaic_jit_pure, so it has the interpreter's bits by construction.
#include <llvm/IR/Intrinsics.h>

#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

llvm::Value* Codegen::pure(const Inst& in) {
  auto I = [&](int k) { return read(in.src[k]); };
  auto F = [&](int k) { return read_f(in.src[k]); };
  auto B = [&](llvm::Value* c) { return b.CreateZExt(c, vi32); };  // bool result: 0/1
  auto T = [&](int k) { return b.CreateICmpNE(I(k), splat(0)); };  // bool operand
  auto fsplat = [&](float v) { return llvm::ConstantFP::get(vf32, v); };
  auto intr = [&](llvm::Intrinsic::ID id, llvm::Value* v) {
    return b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, id, {v->getType()}), {v});
  };
  auto fmin = [&](llvm::Value* x, llvm::Value* y) { return b.CreateSelect(b.CreateFCmpOLT(y, x), y, x); };
  auto fmax = [&](llvm::Value* x, llvm::Value* y) { return b.CreateSelect(b.CreateFCmpOLT(x, y), y, x); };
  auto sel = [&](llvm::Value* c, llvm::Value* x, llvm::Value* y) { return b.CreateSelect(c, x, y); };
  // The select in the integer domain: LLVM may fold a float select between
  // NaNs away. The test is one unordered compare (x != x), not a mask and an
  // integer compare: this follows every float op whose result some later
  // result could show the payload of (nan_payloads.cpp).
  const bool any_nan = in.dst != kNoReg && in.dst < nan_free.size() && nan_free[in.dst];
  auto canonical_nan = [&](llvm::Value* f) {
    if (any_nan) return b.CreateBitCast(f, vi32);
    return sel(b.CreateFCmpUNO(f, f), splat(0x7fc00000u), b.CreateBitCast(f, vi32));
  };
  auto smin = [&](llvm::Value* x, llvm::Value* y) { return sel(b.CreateICmpSLT(y, x), y, x); };
  auto smax = [&](llvm::Value* x, llvm::Value* y) { return sel(b.CreateICmpSLT(x, y), y, x); };
  auto umin = [&](llvm::Value* x, llvm::Value* y) { return sel(b.CreateICmpULT(y, x), y, x); };
  auto umax = [&](llvm::Value* x, llvm::Value* y) { return sel(b.CreateICmpULT(x, y), y, x); };
  auto wide_mul_hi = [&](bool is_signed) {
    llvm::Value* x = is_signed ? b.CreateSExt(I(0), vi64) : b.CreateZExt(I(0), vi64);
    llvm::Value* y = is_signed ? b.CreateSExt(I(1), vi64) : b.CreateZExt(I(1), vi64);
    return b.CreateTrunc(b.CreateLShr(b.CreateMul(x, y), llvm::ConstantInt::get(vi64, 32)), vi32);
  };
  switch (in.op) {
    case Op::kCopy: return I(0);
    case Op::kSelect: return sel(T(0), I(1), I(2));
    case Op::kIAdd: return b.CreateAdd(I(0), I(1));
    case Op::kISub: return b.CreateSub(I(0), I(1));
    case Op::kIMul: return b.CreateMul(I(0), I(1));
    case Op::kSDiv:
    case Op::kSRem:
    case Op::kSMod: {
      llvm::Value* a = I(0), *d = I(1);
      llvm::Value* by_zero = b.CreateICmpEQ(d, splat(0));
      llvm::Value* ovf = b.CreateAnd(b.CreateICmpEQ(a, splat(0x80000000u)), b.CreateICmpEQ(d, splat(0xffffffffu)));
      llvm::Value* safe = sel(b.CreateOr(by_zero, ovf), splat(1), d);  // a / 1 == a: the defined overflow result
      if (in.op == Op::kSDiv) return sel(by_zero, splat(0), b.CreateSDiv(a, safe));
      llvm::Value* r = b.CreateSRem(a, safe);
      if (in.op == Op::kSRem) return r;
      llvm::Value* fix = b.CreateAnd(b.CreateICmpNE(r, splat(0)), b.CreateICmpSLT(b.CreateXor(r, d), splat(0)));
      return sel(fix, b.CreateAdd(r, d), r);
    }
    case Op::kUDiv:
    case Op::kUMod: {
      llvm::Value* by_zero = b.CreateICmpEQ(I(1), splat(0));
      llvm::Value* safe = sel(by_zero, splat(1), I(1));
      if (in.op == Op::kUMod) return b.CreateURem(I(0), safe);  // x % 1 == 0
      return sel(by_zero, splat(0), b.CreateUDiv(I(0), safe));
    }
    case Op::kSNegate: return b.CreateSub(splat(0), I(0));
    case Op::kNot: return b.CreateNot(I(0));
    case Op::kBitAnd: return b.CreateAnd(I(0), I(1));
    case Op::kBitOr: return b.CreateOr(I(0), I(1));
    case Op::kBitXor: return b.CreateXor(I(0), I(1));
    case Op::kShl:
    case Op::kShrL: {
      llvm::Value* in_range = b.CreateICmpULT(I(1), splat(32));
      llvm::Value* amount = sel(in_range, I(1), splat(0));
      llvm::Value* v = in.op == Op::kShl ? b.CreateShl(I(0), amount) : b.CreateLShr(I(0), amount);
      return sel(in_range, v, splat(0));
    }
    case Op::kShrA: return b.CreateAShr(I(0), umin(I(1), splat(31)));
    case Op::kUMulHi: return wide_mul_hi(false);
    case Op::kSMulHi: return wide_mul_hi(true);
    case Op::kUAddCarry: return B(b.CreateICmpULT(b.CreateAdd(I(0), I(1)), I(0)));
    case Op::kUSubBorrow: return B(b.CreateICmpULT(I(0), I(1)));
    case Op::kBitReverse: return intr(llvm::Intrinsic::bitreverse, I(0));
    case Op::kBitCount: return intr(llvm::Intrinsic::ctpop, I(0));
    case Op::kIEq: return B(b.CreateICmpEQ(I(0), I(1)));
    case Op::kINe: return B(b.CreateICmpNE(I(0), I(1)));
    case Op::kSLt: return B(b.CreateICmpSLT(I(0), I(1)));
    case Op::kSLe: return B(b.CreateICmpSLE(I(0), I(1)));
    case Op::kSGt: return B(b.CreateICmpSGT(I(0), I(1)));
    case Op::kSGe: return B(b.CreateICmpSGE(I(0), I(1)));
    case Op::kULt: return B(b.CreateICmpULT(I(0), I(1)));
    case Op::kULe: return B(b.CreateICmpULE(I(0), I(1)));
    case Op::kUGt: return B(b.CreateICmpUGT(I(0), I(1)));
    case Op::kUGe: return B(b.CreateICmpUGE(I(0), I(1)));
    case Op::kSAbs: return sel(b.CreateICmpSLT(I(0), splat(0)), b.CreateSub(splat(0), I(0)), I(0));
    case Op::kSSign:
      return sel(b.CreateICmpSGT(I(0), splat(0)), splat(1), sel(b.CreateICmpSLT(I(0), splat(0)), splat(~0u), splat(0)));
    case Op::kSMin: return smin(I(0), I(1));
    case Op::kSMax: return smax(I(0), I(1));
    case Op::kUMin: return umin(I(0), I(1));
    case Op::kUMax: return umax(I(0), I(1));
    case Op::kSClamp: return smin(smax(I(0), I(1)), I(2));
    case Op::kUClamp: return umin(umax(I(0), I(1)), I(2));
    // NaN results canonical, as ir_eval.h's.
    case Op::kFAdd: return canonical_nan(b.CreateFAdd(F(0), F(1)));
    case Op::kFSub: return canonical_nan(b.CreateFSub(F(0), F(1)));
    case Op::kFMul: return canonical_nan(b.CreateFMul(F(0), F(1)));
    case Op::kFDiv: return canonical_nan(b.CreateFDiv(F(0), F(1)));
    case Op::kFNegate: return b.CreateXor(I(0), splat(0x80000000u));
    case Op::kFAbs: return b.CreateAnd(I(0), splat(0x7fffffffu));
    case Op::kFOrdEq: return B(b.CreateFCmpOEQ(F(0), F(1)));
    case Op::kFOrdNe: return B(b.CreateFCmpONE(F(0), F(1)));
    case Op::kFOrdLt: return B(b.CreateFCmpOLT(F(0), F(1)));
    case Op::kFOrdLe: return B(b.CreateFCmpOLE(F(0), F(1)));
    case Op::kFOrdGt: return B(b.CreateFCmpOGT(F(0), F(1)));
    case Op::kFOrdGe: return B(b.CreateFCmpOGE(F(0), F(1)));
    case Op::kFUnordEq: return B(b.CreateFCmpUEQ(F(0), F(1)));
    case Op::kFUnordNe: return B(b.CreateFCmpUNE(F(0), F(1)));
    case Op::kFUnordLt: return B(b.CreateFCmpULT(F(0), F(1)));
    case Op::kFUnordLe: return B(b.CreateFCmpULE(F(0), F(1)));
    case Op::kFUnordGt: return B(b.CreateFCmpUGT(F(0), F(1)));
    case Op::kFUnordGe: return B(b.CreateFCmpUGE(F(0), F(1)));
    case Op::kIsNan: return B(b.CreateICmpUGT(b.CreateAnd(I(0), splat(0x7fffffffu)), splat(0x7f800000u)));
    case Op::kIsInf: return B(b.CreateICmpEQ(b.CreateAnd(I(0), splat(0x7fffffffu)), splat(0x7f800000u)));
    case Op::kFToS: {
      // Out-of-range fptosi is poison, but select never propagates its unchosen operand.
      llvm::Value* f = F(0);
      llvm::Value* v = b.CreateFPToSI(f, vi32);
      v = sel(b.CreateFCmpOLE(f, fsplat(-2147483648.0f)), splat(0x80000000u), v);
      v = sel(b.CreateFCmpOGE(f, fsplat(2147483647.0f)), splat(0x7fffffffu), v);
      return sel(b.CreateFCmpUNO(f, f), splat(0), v);
    }
    case Op::kFToU: {
      llvm::Value* f = F(0);
      llvm::Value* v = sel(b.CreateFCmpOGE(f, fsplat(4294967295.0f)), splat(0xffffffffu), b.CreateFPToUI(f, vi32));
      return sel(b.CreateFCmpOGT(f, fsplat(0.0f)), v, splat(0));
    }
    case Op::kSToF: return b.CreateSIToFP(I(0), vf32);
    case Op::kUToF: return b.CreateUIToFP(I(0), vf32);
    case Op::kLNot: return B(b.CreateNot(T(0)));
    case Op::kLAnd: return B(b.CreateAnd(T(0), T(1)));
    case Op::kLOr: return B(b.CreateOr(T(0), T(1)));
    case Op::kLEq: return B(b.CreateICmpEQ(T(0), T(1)));
    case Op::kLNe: return B(b.CreateICmpNE(T(0), T(1)));
    case Op::kFSign: {
      llvm::Value* x = F(0);
      return sel(b.CreateFCmpOGT(x, fsplat(0.0f)), fsplat(1.0f), sel(b.CreateFCmpOLT(x, fsplat(0.0f)), fsplat(-1.0f), x));
    }
    case Op::kFMin: return fmin(F(0), F(1));
    case Op::kFMax: return fmax(F(0), F(1));
    case Op::kFClamp: return fmin(fmax(F(0), F(1)), F(2));
    case Op::kFMix:
      return canonical_nan(b.CreateFAdd(b.CreateFMul(F(0), b.CreateFSub(fsplat(1.0f), F(2))), b.CreateFMul(F(1), F(2))));
    case Op::kStep: return sel(b.CreateFCmpOLT(F(1), F(0)), fsplat(0.0f), fsplat(1.0f));
    case Op::kFma: return canonical_nan(b.CreateFAdd(b.CreateFMul(F(0), F(1)), F(2)));  // never fused, as ir_eval.h
    // Exact operations (ir_eval.h: math::floor etc. are the IEEE roundings),
    // with the canonical NaN: LLVM's intrinsics give the same bits otherwise.
    case Op::kFloor: return canonical_nan(intr(llvm::Intrinsic::floor, F(0)));
    case Op::kCeil: return canonical_nan(intr(llvm::Intrinsic::ceil, F(0)));
    case Op::kTrunc: return canonical_nan(intr(llvm::Intrinsic::trunc, F(0)));
    case Op::kRoundEven: return canonical_nan(intr(llvm::Intrinsic::roundeven, F(0)));
    case Op::kRound: {  // halves away from zero, as math::round_away: trunc, then a step of copysign(1, x)
      llvm::Value* x = F(0);
      llvm::Value* t = intr(llvm::Intrinsic::trunc, x);
      llvm::Value* d = intr(llvm::Intrinsic::fabs, b.CreateFSub(x, t));
      llvm::Value* one = b.CreateBitCast(b.CreateOr(b.CreateAnd(I(0), splat(0x80000000u)), splat(0x3f800000u)), vf32);
      return canonical_nan(sel(b.CreateFCmpOGE(d, fsplat(0.5f)), b.CreateFAdd(t, one), t));
    }
    case Op::kFract: return canonical_nan(b.CreateFSub(F(0), intr(llvm::Intrinsic::floor, F(0))));
    case Op::kSqrt: return canonical_nan(intr(llvm::Intrinsic::sqrt, F(0)));
    case Op::kInverseSqrt: return canonical_nan(b.CreateFDiv(fsplat(1.0f), intr(llvm::Intrinsic::sqrt, F(0))));
    default: break;
  }
  if (llvm::Value* v = pure_f64(in)) return v;
  if (llvm::Value* v = pure_math(in)) return canonical_nan(v);
  // Everything else: ir_eval.h per lane, in the runtime.
  for (int k = 0; k < 4; ++k) b.CreateStore(I(k), scratch_slot(uint32_t(k) + 1));
  thunk("mosaic_jit_pure", b.getVoidTy(),
        {b.getInt32(uint32_t(in.op)), b.getInt32(W), scratch_slot(0), scratch_slot(1), scratch_slot(2), scratch_slot(3),
         scratch_slot(4)});
  return b.CreateLoad(vi32, scratch_slot(0));
}

}  // namespace mosaic::jit
