// JIT code generation: the transcendental functions, inlined as vector code
// by instantiating compiler/lane_math.h over LLVM values of the SIMD width.
// The interpreter instantiates the same templates over float, so both run
// the same IEEE operations in the same order (no fast-math flags, nothing
// fused) and give the same bits; the caller (Codegen::pure) makes NaN results
// canonical as ir_eval.h does.
#include <llvm/IR/Intrinsics.h>

#include "compiler/jit/jit_codegen.h"
#include "compiler/lane_math.h"

namespace mosaic::jit {
using namespace ir;

namespace {

// Lane types: one LLVM vector each (F: <W x float>, I: <W x i32>, M: <W x i1>),
// with the builder they emit into.
struct LaneF {
  Codegen* g = nullptr;
  llvm::Value* v = nullptr;
};
struct LaneI {
  Codegen* g;
  llvm::Value* v;
};
struct LaneM {
  Codegen* g;
  llvm::Value* v;
};

llvm::IRBuilder<>& B(Codegen* g) { return g->b; }
LaneF fc(Codegen* g, float c) { return {g, llvm::ConstantFP::get(g->vf32, c)}; }
LaneI ic(Codegen* g, int32_t c) { return {g, g->splat(uint32_t(c))}; }

LaneF operator+(LaneF a, LaneF b) { return {a.g, B(a.g).CreateFAdd(a.v, b.v)}; }
LaneF operator-(LaneF a, LaneF b) { return {a.g, B(a.g).CreateFSub(a.v, b.v)}; }
LaneF operator*(LaneF a, LaneF b) { return {a.g, B(a.g).CreateFMul(a.v, b.v)}; }
LaneF operator/(LaneF a, LaneF b) { return {a.g, B(a.g).CreateFDiv(a.v, b.v)}; }
LaneF operator-(LaneF a) { return {a.g, B(a.g).CreateFNeg(a.v)}; }
LaneF operator+(LaneF a, float c) { return a + fc(a.g, c); }
LaneF operator-(LaneF a, float c) { return a - fc(a.g, c); }
LaneF operator*(LaneF a, float c) { return a * fc(a.g, c); }
LaneF operator-(float c, LaneF a) { return fc(a.g, c) - a; }
LaneF operator/(float c, LaneF a) { return fc(a.g, c) / a; }
// Ordered compares, as C++'s < <= > >= == on floats.
LaneM operator<(LaneF a, float c) { return {a.g, B(a.g).CreateFCmpOLT(a.v, fc(a.g, c).v)}; }
LaneM operator<=(LaneF a, float c) { return {a.g, B(a.g).CreateFCmpOLE(a.v, fc(a.g, c).v)}; }
LaneM operator>(LaneF a, float c) { return {a.g, B(a.g).CreateFCmpOGT(a.v, fc(a.g, c).v)}; }
LaneM operator>=(LaneF a, float c) { return {a.g, B(a.g).CreateFCmpOGE(a.v, fc(a.g, c).v)}; }
LaneM operator==(LaneF a, float c) { return {a.g, B(a.g).CreateFCmpOEQ(a.v, fc(a.g, c).v)}; }
LaneM operator<(LaneF a, LaneF b) { return {a.g, B(a.g).CreateFCmpOLT(a.v, b.v)}; }
LaneM operator==(LaneF a, LaneF b) { return {a.g, B(a.g).CreateFCmpOEQ(a.v, b.v)}; }

LaneI operator+(LaneI a, LaneI b) { return {a.g, B(a.g).CreateAdd(a.v, b.v)}; }
LaneI operator+(LaneI a, int32_t c) { return a + ic(a.g, c); }
LaneI operator-(LaneI a, int32_t c) { return {a.g, B(a.g).CreateSub(a.v, ic(a.g, c).v)}; }
LaneI operator&(LaneI a, int32_t c) { return {a.g, B(a.g).CreateAnd(a.v, ic(a.g, c).v)}; }
LaneI operator|(LaneI a, LaneI b) { return {a.g, B(a.g).CreateOr(a.v, b.v)}; }
LaneI operator|(LaneI a, int32_t c) { return a | ic(a.g, c); }
LaneI operator>>(LaneI a, int32_t c) { return {a.g, B(a.g).CreateAShr(a.v, ic(a.g, c).v)}; }
LaneI operator<<(LaneI a, int32_t c) { return {a.g, B(a.g).CreateShl(a.v, ic(a.g, c).v)}; }
LaneM operator>(LaneI a, int32_t c) { return {a.g, B(a.g).CreateICmpSGT(a.v, ic(a.g, c).v)}; }
LaneM operator<(LaneI a, int32_t c) { return {a.g, B(a.g).CreateICmpSLT(a.v, ic(a.g, c).v)}; }
LaneM operator!=(LaneI a, int32_t c) { return {a.g, B(a.g).CreateICmpNE(a.v, ic(a.g, c).v)}; }

LaneM operator&(LaneM a, LaneM b) { return {a.g, B(a.g).CreateAnd(a.v, b.v)}; }
LaneM operator|(LaneM a, LaneM b) { return {a.g, B(a.g).CreateOr(a.v, b.v)}; }

// Selects in the integer domain: LLVM may fold a float select between NaNs.
LaneF select(LaneM m, LaneF a, LaneF b) {
  llvm::IRBuilder<>& bb = B(m.g);
  llvm::Value* r = bb.CreateSelect(m.v, bb.CreateBitCast(a.v, m.g->vi32), bb.CreateBitCast(b.v, m.g->vi32));
  return {m.g, bb.CreateBitCast(r, m.g->vf32)};
}
LaneI select(LaneM m, LaneI a, LaneI b) { return {m.g, B(m.g).CreateSelect(m.v, a.v, b.v)}; }
LaneI bits(LaneF x) { return {x.g, B(x.g).CreateBitCast(x.v, x.g->vi32)}; }
LaneF from_bits(LaneI i) { return {i.g, B(i.g).CreateBitCast(i.v, i.g->vf32)}; }
LaneI to_int(LaneF x) { return {x.g, B(x.g).CreateFPToSI(x.v, x.g->vi32)}; }
LaneF to_float(LaneI i) { return {i.g, B(i.g).CreateSIToFP(i.v, i.g->vf32)}; }
LaneF intrinsic(llvm::Intrinsic::ID id, LaneF x) {
  llvm::Function* f = llvm::Intrinsic::getDeclaration(&x.g->mod, id, {x.g->vf32});
  return {x.g, B(x.g).CreateCall(f, {x.v})};
}
LaneF floor(LaneF x) { return intrinsic(llvm::Intrinsic::floor, x); }  // math::floor is the IEEE floor
LaneF sqrt(LaneF x) { return intrinsic(llvm::Intrinsic::sqrt, x); }    // correctly rounded, as sqrtss
LaneF fconst(LaneF x, float c) { return fc(x.g, c); }
LaneI iconst(LaneF x, int32_t c) { return ic(x.g, c); }

}  // namespace

llvm::Value* Codegen::pure_math(const Inst& in) {
  namespace lm = math::lanes;
  auto F = [&](int k) { return LaneF{this, read_f(in.src[k])}; };
  LaneF r;
  switch (in.op) {
    case Op::kExp: r = lm::exp(F(0)); break;
    case Op::kExp2: r = lm::exp2(F(0)); break;
    case Op::kLog: r = lm::log(F(0)); break;
    case Op::kLog2: r = lm::log2(F(0)); break;
    case Op::kPow: r = lm::pow(F(0), F(1)); break;
    case Op::kSin: r = lm::sin(F(0)); break;
    case Op::kCos: r = lm::cos(F(0)); break;
    case Op::kTan: r = lm::tan(F(0)); break;
    case Op::kAsin: r = lm::asin(F(0)); break;
    case Op::kAcos: r = lm::acos(F(0)); break;
    case Op::kAtan: r = lm::atan(F(0)); break;
    case Op::kAtan2: r = lm::atan2(F(0), F(1)); break;
    case Op::kSinh: r = lm::sinh(F(0)); break;
    case Op::kCosh: r = lm::cosh(F(0)); break;
    case Op::kTanh: r = lm::tanh(F(0)); break;
    case Op::kAsinh: r = lm::asinh(F(0)); break;
    case Op::kAcosh: r = lm::acosh(F(0)); break;
    case Op::kAtanh: r = lm::atanh(F(0)); break;
    default: return nullptr;
  }
  return r.v;
}

}  // namespace mosaic::jit
