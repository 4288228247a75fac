// JIT code generation: the double-precision pure ops (MOSAIC_IR_F64_OPS).
// An operand pair (lo, hi) becomes one <W x double>; the *Lo and *Hi
// instructions of one double operation compute the same LLVM value, which
// CSE merges, and keep their half. Only ops whose LLVM form is exactly the
// ir_eval_f64.h result are inlined (IEEE + - * / sqrt, compares, rounding
// intrinsics, conversions with their saturation as selects); NaN results are
// made canonical in the integer domain as the interpreter's. The rest
// (fmod, frexp, ldexp) returns nullptr and takes mosaic_jit_pure.
#include <llvm/IR/Intrinsics.h>

#include <cmath>

#include "compiler/jit/jit_codegen.h"

namespace mosaic::jit {
using namespace ir;

namespace {

enum class Half : uint8_t { kLo, kHi, kNone };

}  // namespace

llvm::Value* Codegen::pure_f64(const Inst& in) {
  llvm::VectorType* vf64 = llvm::FixedVectorType::get(b.getDoubleTy(), W);
  auto dsplat = [&](double v) { return llvm::ConstantFP::get(vf64, v); };
  auto lsplat = [&](uint64_t v) { return llvm::ConstantInt::get(vi64, v); };
  // Operand words k, k+1 as doubles.
  auto D = [&](int k) {
    llvm::Value* lo = b.CreateZExt(read(in.src[k]), vi64);
    llvm::Value* hi = b.CreateShl(b.CreateZExt(read(in.src[k + 1]), vi64), lsplat(32));
    return b.CreateBitCast(b.CreateOr(lo, hi), vf64);
  };
  auto word = [&](llvm::Value* bits64, Half h) {
    if (h == Half::kHi) bits64 = b.CreateLShr(bits64, lsplat(32));
    return b.CreateTrunc(bits64, vi32);
  };
  // A double result's half, NaN canonical (ir_eval_f64.h DB).
  auto half = [&](llvm::Value* d, Half h) {
    llvm::Value* bits = b.CreateBitCast(d, vi64);
    llvm::Value* nan = b.CreateICmpUGT(b.CreateAnd(bits, lsplat(0x7fffffffffffffffull)), lsplat(0x7ff0000000000000ull));
    return word(b.CreateSelect(nan, lsplat(0x7ff8000000000000ull), bits), h);
  };
  auto intr = [&](llvm::Intrinsic::ID id, llvm::Value* v) {
    return b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, id, {v->getType()}), {v});
  };
  auto sel = [&](llvm::Value* c, llvm::Value* x, llvm::Value* y) { return b.CreateSelect(c, x, y); };
  auto B = [&](llvm::Value* c) { return b.CreateZExt(c, vi32); };
  // Lo / Hi forms are adjacent in the op list, Lo first.
  auto h_of = [&](Op lo) { return in.op == lo ? Half::kLo : Half::kHi; };
  auto is = [&](Op lo) { return in.op == lo || in.op == static_cast<Op>(static_cast<uint16_t>(lo) + 1); };

  if (is(Op::kDAddLo)) return half(b.CreateFAdd(D(0), D(2)), h_of(Op::kDAddLo));
  if (is(Op::kDSubLo)) return half(b.CreateFSub(D(0), D(2)), h_of(Op::kDSubLo));
  if (is(Op::kDMulLo)) return half(b.CreateFMul(D(0), D(2)), h_of(Op::kDMulLo));
  if (is(Op::kDDivLo)) return half(b.CreateFDiv(D(0), D(2)), h_of(Op::kDDivLo));
  if (is(Op::kDMinLo)) {  // y < x ? y : x
    llvm::Value *x = D(0), *y = D(2);
    return half(sel(b.CreateFCmpOLT(y, x), y, x), h_of(Op::kDMinLo));
  }
  if (is(Op::kDMaxLo)) {  // x < y ? y : x
    llvm::Value *x = D(0), *y = D(2);
    return half(sel(b.CreateFCmpOLT(x, y), y, x), h_of(Op::kDMaxLo));
  }
  if (is(Op::kDFloorLo)) return half(intr(llvm::Intrinsic::floor, D(0)), h_of(Op::kDFloorLo));
  if (is(Op::kDCeilLo)) return half(intr(llvm::Intrinsic::ceil, D(0)), h_of(Op::kDCeilLo));
  if (is(Op::kDTruncLo)) return half(intr(llvm::Intrinsic::trunc, D(0)), h_of(Op::kDTruncLo));
  if (is(Op::kDRoundLo)) return half(intr(llvm::Intrinsic::round, D(0)), h_of(Op::kDRoundLo));
  if (is(Op::kDRoundEvenLo)) return half(intr(llvm::Intrinsic::roundeven, D(0)), h_of(Op::kDRoundEvenLo));
  if (is(Op::kDFractLo)) {
    llvm::Value* x = D(0);
    return half(b.CreateFSub(x, intr(llvm::Intrinsic::floor, x)), h_of(Op::kDFractLo));
  }
  if (is(Op::kDSqrtLo)) return half(intr(llvm::Intrinsic::sqrt, D(0)), h_of(Op::kDSqrtLo));
  if (is(Op::kDInverseSqrtLo))
    return half(b.CreateFDiv(dsplat(1.0), intr(llvm::Intrinsic::sqrt, D(0))), h_of(Op::kDInverseSqrtLo));
  if (is(Op::kDSignLo)) {
    llvm::Value* x = D(0);
    llvm::Value* r = sel(b.CreateFCmpOGT(x, dsplat(0.0)), dsplat(1.0), sel(b.CreateFCmpOLT(x, dsplat(0.0)), dsplat(-1.0), x));
    return half(r, h_of(Op::kDSignLo));
  }
  if (is(Op::kFToDLo)) return half(b.CreateFPExt(read_f(in.src[0]), vf64), h_of(Op::kFToDLo));
  if (is(Op::kSToDLo)) return half(b.CreateSIToFP(read(in.src[0]), vf64), h_of(Op::kSToDLo));
  if (is(Op::kUToDLo)) return half(b.CreateUIToFP(read(in.src[0]), vf64), h_of(Op::kUToDLo));
  auto w64 = [&]() {  // operand words 0, 1 as one 64-bit integer
    return b.CreateOr(b.CreateZExt(read(in.src[0]), vi64), b.CreateShl(b.CreateZExt(read(in.src[1]), vi64), lsplat(32)));
  };
  if (is(Op::kS64ToDLo)) return half(b.CreateSIToFP(w64(), vf64), h_of(Op::kS64ToDLo));
  if (is(Op::kU64ToDLo)) return half(b.CreateUIToFP(w64(), vf64), h_of(Op::kU64ToDLo));
  // Out-of-range fpto[su]i is poison, but select never propagates its unchosen operand.
  if (is(Op::kDToS64Lo)) {
    llvm::Value* d = D(0);
    llvm::Value* v = b.CreateFPToSI(d, vi64);
    v = sel(b.CreateFCmpOLE(d, dsplat(-9223372036854775808.0)), lsplat(1ull << 63), v);
    v = sel(b.CreateFCmpOGE(d, dsplat(9223372036854775808.0)), lsplat((1ull << 63) - 1), v);
    return word(sel(b.CreateFCmpUNO(d, d), lsplat(0), v), h_of(Op::kDToS64Lo));
  }
  if (is(Op::kDToU64Lo)) {
    llvm::Value* d = D(0);
    llvm::Value* v = sel(b.CreateFCmpOGE(d, dsplat(18446744073709551616.0)), lsplat(~0ull), b.CreateFPToUI(d, vi64));
    return word(sel(b.CreateFCmpOGT(d, dsplat(0.0)), v, lsplat(0)), h_of(Op::kDToU64Lo));
  }
  switch (in.op) {
    case Op::kDOrdEq: return B(b.CreateFCmpOEQ(D(0), D(2)));
    case Op::kDOrdNe: return B(b.CreateFCmpONE(D(0), D(2)));
    case Op::kDOrdLt: return B(b.CreateFCmpOLT(D(0), D(2)));
    case Op::kDOrdLe: return B(b.CreateFCmpOLE(D(0), D(2)));
    case Op::kDOrdGt: return B(b.CreateFCmpOGT(D(0), D(2)));
    case Op::kDOrdGe: return B(b.CreateFCmpOGE(D(0), D(2)));
    case Op::kDUnordEq: return B(b.CreateFCmpUEQ(D(0), D(2)));
    case Op::kDUnordNe: return B(b.CreateFCmpUNE(D(0), D(2)));
    case Op::kDUnordLt: return B(b.CreateFCmpULT(D(0), D(2)));
    case Op::kDUnordLe: return B(b.CreateFCmpULE(D(0), D(2)));
    case Op::kDUnordGt: return B(b.CreateFCmpUGT(D(0), D(2)));
    case Op::kDUnordGe: return B(b.CreateFCmpUGE(D(0), D(2)));
    case Op::kDIsNan: {
      llvm::Value* d = D(0);
      return B(b.CreateFCmpUNO(d, d));
    }
    case Op::kDIsInf: return B(b.CreateFCmpOEQ(intr(llvm::Intrinsic::fabs, D(0)), dsplat(HUGE_VAL)));
    case Op::kDToF: {  // round to nearest even; NaN canonical as ir_eval.h's canonical_nan
      llvm::Value* bits = b.CreateBitCast(b.CreateFPTrunc(D(0), vf32), vi32);
      return sel(b.CreateICmpUGT(b.CreateAnd(bits, splat(0x7fffffffu)), splat(0x7f800000u)), splat(0x7fc00000u), bits);
    }
    case Op::kDToS: {
      llvm::Value* d = D(0);
      llvm::Value* v = b.CreateFPToSI(d, vi32);
      v = sel(b.CreateFCmpOLE(d, dsplat(-2147483648.0)), splat(0x80000000u), v);
      v = sel(b.CreateFCmpOGE(d, dsplat(2147483647.0)), splat(0x7fffffffu), v);
      return sel(b.CreateFCmpUNO(d, d), splat(0), v);
    }
    case Op::kDToU: {
      llvm::Value* d = D(0);
      llvm::Value* v = sel(b.CreateFCmpOGE(d, dsplat(4294967295.0)), splat(0xffffffffu), b.CreateFPToUI(d, vi32));
      return sel(b.CreateFCmpOGT(d, dsplat(0.0)), v, splat(0));
    }
    default: return nullptr;  // DRem, DMod, DFrexp*, DLdexp: ir_eval_f64.h per lane
  }
}

}  // namespace mosaic::jit
