// Lowering of double-precision instructions (shaderFloat64). A double is two
// 32-bit registers (low, high word), flattened like a 64-bit integer's
// (lower_int64.cpp), so memory, composites, phis and bitcasts need nothing
// new. Arithmetic, compares and conversions are pure ops on the words that
// give one half of the result each (ir_eval_f64.h, the C++ double operation);
// negate and abs are bit operations on the high word. Clamp, mix, step,
// smoothstep and fma expand into those ops in the order the 32-bit ones use
// (ir_eval.h), fma unfused as the 32-bit one (the spec's precision for fma is
// that of OpFMul followed by OpFAdd).
#include <spirv/unified1/GLSL.std.450.h>

#include <cstring>
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"
#include "compiler/spirv_tables.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

// --- FArith: float arithmetic of either width --------------------------------

FVal FArith::bin(ir::Op f32, ir::Op lo, ir::Op hi, FVal a, FVal b) {
  if (!wide) return {c.emit(f32, Type::kF32, a.lo, b.lo), ir::kNoReg};
  return {c.emit(lo, Type::kI32, a.lo, a.hi, b.lo, b.hi), c.emit(hi, Type::kI32, a.lo, a.hi, b.lo, b.hi)};
}
FVal FArith::un(ir::Op f32, ir::Op lo, ir::Op hi, FVal a) {
  if (!wide) return {c.emit(f32, Type::kF32, a.lo), ir::kNoReg};
  return {c.emit(lo, Type::kI32, a.lo, a.hi), c.emit(hi, Type::kI32, a.lo, a.hi)};
}
FVal FArith::neg(FVal a) {
  if (!wide) return {c.emit(ir::Op::kFNegate, Type::kF32, a.lo), ir::kNoReg};
  return {a.lo, c.emit(ir::Op::kBitXor, Type::kI32, a.hi, c.konst(Type::kI32, 0x80000000u))};
}
FVal FArith::abs(FVal a) {
  if (!wide) return {c.emit(ir::Op::kFAbs, Type::kF32, a.lo), ir::kNoReg};
  return {a.lo, c.emit(ir::Op::kBitAnd, Type::kI32, a.hi, c.konst(Type::kI32, 0x7fffffffu))};
}
Reg FArith::lt(FVal a, FVal b) {
  if (!wide) return c.emit(ir::Op::kFOrdLt, Type::kBool, a.lo, b.lo);
  return c.emit(ir::Op::kDOrdLt, Type::kBool, a.lo, a.hi, b.lo, b.hi);
}
FVal FArith::select(Reg cond, FVal a, FVal b) {
  if (!wide) return {c.emit(ir::Op::kSelect, Type::kF32, cond, a.lo, b.lo), ir::kNoReg};
  return {c.emit(ir::Op::kSelect, Type::kI32, cond, a.lo, b.lo), c.emit(ir::Op::kSelect, Type::kI32, cond, a.hi, b.hi)};
}
FVal FArith::k(double v) {
  if (!wide) {
    float f = static_cast<float>(v);
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    return {c.konst(Type::kF32, bits), ir::kNoReg};
  }
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  return {c.konst(Type::kI32, static_cast<uint32_t>(bits)), c.konst(Type::kI32, static_cast<uint32_t>(bits >> 32))};
}
FVal FArith::dot(const std::vector<FVal>& a, const std::vector<FVal>& b) {
  FVal r = mul(a[0], b[0]);
  for (size_t i = 1; i < a.size() && i < b.size(); ++i) r = add(r, mul(a[i], b[i]));
  return r;
}
std::vector<FVal> FArith::split(const std::vector<Reg>& words) const {
  std::vector<FVal> out;
  if (!wide) {
    for (Reg r : words) out.push_back({r, ir::kNoReg});
    return out;
  }
  for (size_t i = 0; i + 1 < words.size(); i += 2) out.push_back({words[i], words[i + 1]});
  return out;
}
std::vector<Reg> FArith::join(const std::vector<FVal>& v) {
  std::vector<Reg> out;
  for (const FVal& x : v) {
    out.push_back(x.lo);
    if (x.hi != ir::kNoReg) out.push_back(x.hi);
  }
  return out;
}

// --- doubles ---------------------------------------------------------------

bool is_double(const Ctx& c, uint32_t type) {
  const TypeInfo& t = c.type(type);
  auto op = static_cast<Op>(t.op);
  if (op == Op::OpTypeFloat) return t.width == 64;
  if (op == Op::OpTypeVector || op == Op::OpTypeMatrix) return is_double(c, t.elem);
  return false;
}

namespace {

uint32_t type_of(const Ctx& c, uint32_t id) {
  const spirv::Instruction* d = c.m.def_of(id);
  return d ? d->result_type : 0;
}

// Ordered/unordered compares: the double op for each SPIR-V opcode.
ir::Op compare_op(Op op) {
  switch (op) {
    case Op::OpFOrdEqual: return ir::Op::kDOrdEq;
    case Op::OpFOrdNotEqual: return ir::Op::kDOrdNe;
    case Op::OpFOrdLessThan: return ir::Op::kDOrdLt;
    case Op::OpFOrdLessThanEqual: return ir::Op::kDOrdLe;
    case Op::OpFOrdGreaterThan: return ir::Op::kDOrdGt;
    case Op::OpFOrdGreaterThanEqual: return ir::Op::kDOrdGe;
    case Op::OpFUnordEqual: return ir::Op::kDUnordEq;
    case Op::OpFUnordNotEqual: return ir::Op::kDUnordNe;
    case Op::OpFUnordLessThan: return ir::Op::kDUnordLt;
    case Op::OpFUnordLessThanEqual: return ir::Op::kDUnordLe;
    case Op::OpFUnordGreaterThan: return ir::Op::kDUnordGt;
    case Op::OpFUnordGreaterThanEqual: return ir::Op::kDUnordGe;
    case Op::OpIsNan: return ir::Op::kDIsNan;
    case Op::OpIsInf: return ir::Op::kDIsInf;
    default: return ir::Op::kCount_;
  }
}

// Unary GLSL.std.450 functions that are one double op: its Lo form (Hi follows it).
ir::Op glsl_unary(uint32_t f) {
  switch (f) {
    case GLSLstd450Floor: return ir::Op::kDFloorLo;
    case GLSLstd450Ceil: return ir::Op::kDCeilLo;
    case GLSLstd450Trunc: return ir::Op::kDTruncLo;
    case GLSLstd450Round: return ir::Op::kDRoundLo;
    case GLSLstd450RoundEven: return ir::Op::kDRoundEvenLo;
    case GLSLstd450Fract: return ir::Op::kDFractLo;
    case GLSLstd450Sqrt: return ir::Op::kDSqrtLo;
    case GLSLstd450InverseSqrt: return ir::Op::kDInverseSqrtLo;
    case GLSLstd450FSign: return ir::Op::kDSignLo;
    default: return ir::Op::kCount_;
  }
}
ir::Op hi_of(ir::Op lo) { return static_cast<ir::Op>(static_cast<uint16_t>(lo) + 1); }

struct Lowerer {
  Ctx& c;
  const spirv::Instruction& in;
  FArith d{c, true};

  const std::vector<Reg>& arg(uint32_t k) { return c.val(c.m.operand(in, k)); }
  bool arg_double(uint32_t k) { return is_double(c, type_of(c, c.m.operand(in, k))); }
  // Element i of a double operand; a scalar broadcasts.
  FVal el(const std::vector<Reg>& v, size_t i) {
    size_t n = v.size() / 2;
    if (n == 0) return {c.konst(Type::kI32, 0), c.konst(Type::kI32, 0)};  // invalid SPIR-V: stay defined
    if (i >= n) i = n == 1 ? 0 : n - 1;
    return {v[2 * i], v[2 * i + 1]};
  }
  // Element i of a 32-bit operand (a scalar broadcasts).
  Reg el32(const std::vector<Reg>& v, size_t i) {
    if (v.empty()) return c.konst(Type::kI32, 0);
    return v[i < v.size() ? i : (v.size() == 1 ? 0 : v.size() - 1)];
  }
  FVal unary(ir::Op lo, FVal x) { return {c.emit(lo, Type::kI32, x.lo, x.hi), c.emit(hi_of(lo), Type::kI32, x.lo, x.hi)}; }
  // Element count of the result (doubles: words / 2).
  size_t elements() { return flat_types(c, in.result_type).size() / (is_double(c, in.result_type) ? 2 : 1); }
  void done(std::vector<Reg> out) { c.vals[in.result_id] = std::move(out); }

  bool store_to(uint32_t ptr_id, const std::vector<Reg>& v) {
    auto it = c.ptrs.find(ptr_id);
    if (it == c.ptrs.end()) { c.unsupported("modf/frexp output pointer"); return false; }
    store_ptr(c, it->second, v);
    return true;
  }

  bool glsl(uint32_t f) {
    const size_t n = elements();
    std::vector<FVal> out;
    auto operand = [&](uint32_t k, size_t i) { return el(arg(4 + k), i); };
    switch (f) {
      case GLSLstd450FAbs:
        for (size_t i = 0; i < n; ++i) out.push_back(d.abs(operand(0, i)));
        break;
      case GLSLstd450FMin: case GLSLstd450NMin:
        for (size_t i = 0; i < n; ++i) out.push_back(d.min(operand(0, i), operand(1, i)));
        break;
      case GLSLstd450FMax: case GLSLstd450NMax:
        for (size_t i = 0; i < n; ++i) out.push_back(d.max(operand(0, i), operand(1, i)));
        break;
      case GLSLstd450FClamp: case GLSLstd450NClamp:  // min(max(x, lo), hi), as ir_eval.h's FClamp
        for (size_t i = 0; i < n; ++i) out.push_back(d.min(d.max(operand(0, i), operand(1, i)), operand(2, i)));
        break;
      case GLSLstd450FMix:  // x * (1 - a) + y * a
        for (size_t i = 0; i < n; ++i) {
          FVal a = operand(2, i);
          out.push_back(d.add(d.mul(operand(0, i), d.sub(d.k(1.0), a)), d.mul(operand(1, i), a)));
        }
        break;
      case GLSLstd450Step:  // x < edge ? 0 : 1
        for (size_t i = 0; i < n; ++i) out.push_back(d.select(d.lt(operand(1, i), operand(0, i)), d.k(0.0), d.k(1.0)));
        break;
      case GLSLstd450SmoothStep:  // t = clamp((x - e0) / (e1 - e0), 0, 1); t * t * (3 - 2 t)
        for (size_t i = 0; i < n; ++i) {
          FVal e0 = operand(0, i);
          FVal t = d.div(d.sub(operand(2, i), e0), d.sub(operand(1, i), e0));
          t = d.min(d.max(t, d.k(0.0)), d.k(1.0));
          out.push_back(d.mul(d.mul(t, t), d.sub(d.k(3.0), d.mul(d.k(2.0), t))));
        }
        break;
      case GLSLstd450Fma:
        for (size_t i = 0; i < n; ++i) out.push_back(d.add(d.mul(operand(0, i), operand(1, i)), operand(2, i)));
        break;
      case GLSLstd450Ldexp:
        for (size_t i = 0; i < n; ++i) {
          FVal x = operand(0, i);
          Reg e = el32(arg(5), i);
          out.push_back({c.emit(ir::Op::kDLdexpLo, Type::kI32, x.lo, x.hi, e), c.emit(ir::Op::kDLdexpHi, Type::kI32, x.lo, x.hi, e)});
        }
        break;
      case GLSLstd450Frexp: case GLSLstd450FrexpStruct: case GLSLstd450Modf: case GLSLstd450ModfStruct: {
        const bool frexp = f == GLSLstd450Frexp || f == GLSLstd450FrexpStruct;
        const size_t m = arg(4).size() / 2;
        std::vector<FVal> first;
        std::vector<Reg> second;  // frexp: the exponents; modf: the whole parts
        for (size_t i = 0; i < m; ++i) {
          FVal x = operand(0, i);
          if (frexp) {
            first.push_back(unary(ir::Op::kDFrexpMantLo, x));
            second.push_back(c.emit(ir::Op::kDFrexpExp, Type::kI32, x.lo, x.hi));
          } else {
            FVal w = d.trunc(x);  // as the 32-bit modf: fraction x - trunc(x)
            first.push_back(d.sub(x, w));
            second.push_back(w.lo);
            second.push_back(w.hi);
          }
        }
        std::vector<Reg> r = FArith::join(first);
        if (f == GLSLstd450Frexp || f == GLSLstd450Modf) {
          if (!store_to(c.m.operand(in, 5), second)) return true;
        } else {
          r.insert(r.end(), second.begin(), second.end());
        }
        done(std::move(r));
        return true;
      }
      case GLSLstd450PackDouble2x32:
      case GLSLstd450UnpackDouble2x32: {  // the words are the value, low word first
        std::vector<Reg> v = arg(4);
        if (v.size() != 2) { c.fail(StatusCode::kInvalidSpirv, "PackDouble2x32 operand"); return true; }
        done(std::move(v));
        return true;
      }
      default: {
        ir::Op u = glsl_unary(f);
        if (u == ir::Op::kCount_) return false;  // geometric and matrix functions: lower_glsl.cpp
        for (size_t i = 0; i < n; ++i) out.push_back(unary(u, operand(0, i)));
        break;
      }
    }
    done(FArith::join(out));
    return true;
  }

  // Conversions to and from doubles.
  bool convert(Op op) {
    const bool to_double = is_double(c, in.result_type);
    const bool src_wide = is_wide(c, c.type(type_of(c, c.m.operand(in, 2))).op == static_cast<uint16_t>(Op::OpTypeVector)
                                          ? c.type(type_of(c, c.m.operand(in, 2))).elem
                                          : type_of(c, c.m.operand(in, 2)));
    const bool dst_wide = is_wide(c, c.type(in.result_type).op == static_cast<uint16_t>(Op::OpTypeVector)
                                         ? c.type(in.result_type).elem
                                         : in.result_type);
    const std::vector<Reg>& v = arg(2);
    const size_t n = v.size() / (src_wide ? 2 : 1);
    std::vector<Reg> out;
    for (size_t i = 0; i < n; ++i) {
      Reg a = v[src_wide ? 2 * i : i], b = src_wide ? v[2 * i + 1] : ir::kNoReg;
      auto pair = [&](ir::Op lo) {
        out.push_back(c.emit(lo, Type::kI32, a, b));
        out.push_back(c.emit(hi_of(lo), Type::kI32, a, b));
      };
      switch (op) {
        case Op::OpFConvert:
          if (to_double) pair(ir::Op::kFToDLo);
          else out.push_back(c.emit(ir::Op::kDToF, Type::kF32, a, b));
          break;
        case Op::OpConvertSToF:
          if (!to_double) return false;  // int64 -> float: lower_int64.cpp
          pair(src_wide ? ir::Op::kS64ToDLo : ir::Op::kSToDLo);
          break;
        case Op::OpConvertUToF:
          if (!to_double) return false;
          pair(src_wide ? ir::Op::kU64ToDLo : ir::Op::kUToDLo);
          break;
        case Op::OpConvertFToS:
          if (!src_wide) return false;  // float -> int64: lower_int64.cpp
          if (dst_wide) pair(ir::Op::kDToS64Lo);
          else out.push_back(c.emit(ir::Op::kDToS, Type::kI32, a, b));
          break;
        case Op::OpConvertFToU:
          if (!src_wide) return false;
          if (dst_wide) pair(ir::Op::kDToU64Lo);
          else out.push_back(c.emit(ir::Op::kDToU, Type::kI32, a, b));
          break;
        default: return false;
      }
    }
    done(std::move(out));
    return true;
  }

  bool run() {
    auto op = static_cast<Op>(in.opcode);
    switch (op) {
      case Op::OpFConvert: case Op::OpConvertSToF: case Op::OpConvertUToF: case Op::OpConvertFToS: case Op::OpConvertFToU:
        return convert(op);
      case Op::OpExtInst:
        if (c.m.operand(in, 2) != c.glsl_set) return false;
        return glsl(c.m.operand(in, 3)) || lower_glsl_inst(c, in);
      case Op::OpDot: case Op::OpMatrixTimesVector: case Op::OpVectorTimesMatrix: case Op::OpMatrixTimesMatrix:
      case Op::OpOuterProduct: case Op::OpTranspose:
        return lower_matrix_inst(c, in);
      case Op::OpSelect: {  // any double composite: a scalar condition picks every word
        const std::vector<Reg>& cond = arg(2);
        const std::vector<Reg>& a = arg(3);
        const std::vector<Reg>& b = arg(4);
        if (a.size() != b.size() || cond.empty()) { c.fail(StatusCode::kInvalidSpirv, "OpSelect operands"); return true; }
        std::vector<Reg> out;
        for (size_t w = 0; w < a.size(); ++w)
          out.push_back(c.emit(ir::Op::kSelect, Type::kI32, cond.size() == 1 ? cond[0] : el32(cond, w / 2), a[w], b[w]));
        done(std::move(out));
        return true;
      }
      default: break;
    }
    std::vector<FVal> out;
    ir::Op cmp = compare_op(op);
    if (cmp != ir::Op::kCount_) {
      const size_t n = arg(2).size() / 2;
      std::vector<Reg> r;
      const bool unary = op == Op::OpIsNan || op == Op::OpIsInf;
      for (size_t i = 0; i < n; ++i) {
        FVal x = el(arg(2), i), y = unary ? FVal{} : el(arg(3), i);
        r.push_back(c.emit(cmp, Type::kBool, x.lo, x.hi, y.lo, y.hi));
      }
      done(std::move(r));
      return true;
    }
    switch (op) {
      case Op::OpFAdd: case Op::OpFSub: case Op::OpFMul: case Op::OpFDiv: case Op::OpFRem: case Op::OpFMod:
      case Op::OpVectorTimesScalar: case Op::OpMatrixTimesScalar: {
        const size_t n = arg(2).size() / 2;
        ir::Op lo = op == Op::OpFAdd ? ir::Op::kDAddLo : op == Op::OpFSub ? ir::Op::kDSubLo
                  : op == Op::OpFDiv ? ir::Op::kDDivLo : op == Op::OpFRem ? ir::Op::kDRemLo
                  : op == Op::OpFMod ? ir::Op::kDModLo : ir::Op::kDMulLo;
        for (size_t i = 0; i < n; ++i) out.push_back(d.bin(ir::Op::kCount_, lo, hi_of(lo), el(arg(2), i), el(arg(3), i)));
        break;
      }
      case Op::OpFNegate:
        for (size_t i = 0, n = arg(2).size() / 2; i < n; ++i) out.push_back(d.neg(el(arg(2), i)));
        break;
      default: return false;  // generic word-wise instructions (memory, composites, bitcasts...)
    }
    done(FArith::join(out));
    return true;
  }
};

bool mentions_double(const Ctx& c, const spirv::Instruction& in) {
  if (!in.result_type) return false;
  if (is_double(c, in.result_type)) return true;
  bool any = false;
  spirv::for_each_id(c.m.inst_words(in), [&](uint32_t w) {
    if (w > 2 && is_double(c, type_of(c, c.m.words[in.offset + w]))) any = true;
  });
  return any;
}

}  // namespace

bool lower_float64_inst(Ctx& c, const spirv::Instruction& in) {
  if (static_cast<spv::Op>(in.opcode) >= spv::Op::OpGroupNonUniformElect && static_cast<spv::Op>(in.opcode) <= spv::Op::OpGroupNonUniformQuadSwap)
    return false;  // subgroup operations on these types: lower_subgroup.cpp
  if (!mentions_double(c, in)) return false;
  Lowerer l{c, in};
  return l.run();
}

}  // namespace mosaic::lower
