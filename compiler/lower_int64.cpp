// Lowering of 64-bit integer instructions (shaderInt64). A 64-bit value is two
// 32-bit registers (low, high), so every backend runs it unchanged: add/sub
// carry through UAddCarry/USubBorrow, multiplies use UMulHi, shifts and
// compares are word-wise with selects. Division, remainder and the float
// conversions are pure ops that give one half of the 64-bit result
// (ir_eval.h: the C++ operation itself, so correctly rounded and defined for
// every input).
#include <spirv/unified1/GLSL.std.450.h>

#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"
#include "compiler/spirv_tables.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

namespace {

struct W64 {
  Reg lo, hi;
};

struct I64 {
  Ctx& c;
  Reg op(ir::Op o, Reg a, Reg b = ir::kNoReg, Reg d = ir::kNoReg) { return c.emit(o, Type::kI32, a, b, d); }
  Reg cmp(ir::Op o, Reg a, Reg b) { return c.emit(o, Type::kBool, a, b); }
  Reg k(uint32_t v) { return c.konst(Type::kI32, v); }
  W64 half_op(ir::Op lo, ir::Op hi, W64 a, W64 b) {
    return {c.emit(lo, Type::kI32, a.lo, a.hi, b.lo, b.hi), c.emit(hi, Type::kI32, a.lo, a.hi, b.lo, b.hi)};
  }
  W64 add(W64 a, W64 b) {
    Reg carry = op(ir::Op::kUAddCarry, a.lo, b.lo);
    return {op(ir::Op::kIAdd, a.lo, b.lo), op(ir::Op::kIAdd, op(ir::Op::kIAdd, a.hi, b.hi), carry)};
  }
  W64 sub(W64 a, W64 b) {
    Reg borrow = op(ir::Op::kUSubBorrow, a.lo, b.lo);
    return {op(ir::Op::kISub, a.lo, b.lo), op(ir::Op::kISub, op(ir::Op::kISub, a.hi, b.hi), borrow)};
  }
  W64 mul(W64 a, W64 b) {
    Reg hi = op(ir::Op::kIAdd, op(ir::Op::kUMulHi, a.lo, b.lo),
                op(ir::Op::kIAdd, op(ir::Op::kIMul, a.lo, b.hi), op(ir::Op::kIMul, a.hi, b.lo)));
    return {op(ir::Op::kIMul, a.lo, b.lo), hi};
  }
  W64 neg(W64 a) { return sub({k(0), k(0)}, a); }
  W64 select(Reg cond, W64 a, W64 b) {
    return {op(ir::Op::kSelect, cond, a.lo, b.lo), op(ir::Op::kSelect, cond, a.hi, b.hi)};
  }
  // The IR's 32-bit shifts give 0 (ShrA: the sign) for amounts >= 32, which
  // makes the cross-word terms vanish at s == 0 and s >= 64 without extra cases.
  W64 shl(W64 a, Reg s) {
    Reg small = cmp(ir::Op::kULt, s, k(32));
    Reg hi_small = op(ir::Op::kBitOr, op(ir::Op::kShl, a.hi, s), op(ir::Op::kShrL, a.lo, op(ir::Op::kISub, k(32), s)));
    Reg hi_big = op(ir::Op::kShl, a.lo, op(ir::Op::kISub, s, k(32)));
    return {op(ir::Op::kShl, a.lo, s), op(ir::Op::kSelect, small, hi_small, hi_big)};
  }
  W64 shr(W64 a, Reg s, bool arithmetic) {
    Reg small = cmp(ir::Op::kULt, s, k(32));
    Reg lo_small = op(ir::Op::kBitOr, op(ir::Op::kShrL, a.lo, s), op(ir::Op::kShl, a.hi, op(ir::Op::kISub, k(32), s)));
    ir::Op hi_shift = arithmetic ? ir::Op::kShrA : ir::Op::kShrL;
    Reg lo_big = op(hi_shift, a.hi, op(ir::Op::kISub, s, k(32)));
    return {op(ir::Op::kSelect, small, lo_small, lo_big), op(hi_shift, a.hi, s)};
  }
  // Signed or unsigned order: the high words decide unless they are equal.
  Reg compare(Op o, W64 a, W64 b) {
    if (o == Op::OpIEqual) return c.emit(ir::Op::kLAnd, Type::kBool, cmp(ir::Op::kIEq, a.lo, b.lo), cmp(ir::Op::kIEq, a.hi, b.hi));
    if (o == Op::OpINotEqual) return c.emit(ir::Op::kLOr, Type::kBool, cmp(ir::Op::kINe, a.lo, b.lo), cmp(ir::Op::kINe, a.hi, b.hi));
    bool is_signed = o == Op::OpSLessThan || o == Op::OpSLessThanEqual || o == Op::OpSGreaterThan || o == Op::OpSGreaterThanEqual;
    bool less = o == Op::OpSLessThan || o == Op::OpSLessThanEqual || o == Op::OpULessThan || o == Op::OpULessThanEqual;
    bool or_equal = o == Op::OpSLessThanEqual || o == Op::OpSGreaterThanEqual || o == Op::OpULessThanEqual ||
                    o == Op::OpUGreaterThanEqual;
    ir::Op hi_op = less ? (is_signed ? ir::Op::kSLt : ir::Op::kULt) : (is_signed ? ir::Op::kSGt : ir::Op::kUGt);
    ir::Op lo_op = less ? (or_equal ? ir::Op::kULe : ir::Op::kULt) : (or_equal ? ir::Op::kUGe : ir::Op::kUGt);
    Reg lo_decides = c.emit(ir::Op::kLAnd, Type::kBool, cmp(ir::Op::kIEq, a.hi, b.hi), cmp(lo_op, a.lo, b.lo));
    return c.emit(ir::Op::kLOr, Type::kBool, cmp(hi_op, a.hi, b.hi), lo_decides);
  }
  W64 min_max(bool is_signed, bool max, W64 a, W64 b) {
    Op o = is_signed ? Op::OpSLessThan : Op::OpULessThan;
    Reg b_first = max ? compare(o, a, b) : compare(o, b, a);
    return select(b_first, b, a);
  }
};

bool is_compare(Op op) {
  switch (op) {
    case Op::OpIEqual: case Op::OpINotEqual: case Op::OpSLessThan: case Op::OpSLessThanEqual: case Op::OpSGreaterThan:
    case Op::OpSGreaterThanEqual: case Op::OpULessThan: case Op::OpULessThanEqual: case Op::OpUGreaterThan:
    case Op::OpUGreaterThanEqual: return true;
    default: return false;
  }
}

uint32_t type_of(const Ctx& c, uint32_t id) {
  const spirv::Instruction* d = c.m.def_of(id);
  return d ? d->result_type : 0;
}

// Element i of a flattened value whose elements are `wide` (two words) or not.
W64 elem(const std::vector<Reg>& v, size_t i, bool wide) {
  if (v.empty()) return {ir::kNoReg, ir::kNoReg};
  size_t n = wide ? v.size() / 2 : v.size();
  if (n == 0) return {v[0], v[0]};  // a 32-bit value where 64 bits are expected (invalid SPIR-V)
  if (n == 1) i = 0;  // scalar operands of vector ops (shift amounts) broadcast
  if (i >= n) i = n - 1;  // mismatched sizes (invalid SPIR-V): stay in bounds
  if (wide) return {v[2 * i], v[2 * i + 1]};
  return {v[i], ir::kNoReg};
}

}  // namespace

void add64_signed32(Ctx& c, Reg lo, Reg hi, Reg add, Reg& out_lo, Reg& out_hi) {
  I64 e{c};
  W64 r = e.add({lo, hi}, {add, e.op(ir::Op::kShrA, add, e.k(31))});
  out_lo = r.lo;
  out_hi = r.hi;
}

bool lower_int64_inst(Ctx& c, const spirv::Instruction& in) {
  if (static_cast<spv::Op>(in.opcode) >= spv::Op::OpGroupNonUniformElect && static_cast<spv::Op>(in.opcode) <= spv::Op::OpGroupNonUniformQuadSwap)
    return false;  // subgroup operations on these types: lower_subgroup.cpp
  auto op = static_cast<Op>(in.opcode);
  const bool wide_result = in.result_type && has_wide(c, in.result_type) && !is_physical_pointer(c, in.result_type);
  // Id operands only (words 1 and 2 are the result type and id): literals are not values.
  bool wide_operand = false;
  if (in.result_type)
    spirv::for_each_id(c.m.inst_words(in), [&](uint32_t w) {
      uint32_t t = w > 2 ? type_of(c, c.m.words[in.offset + w]) : 0;
      if (t && has_wide(c, t) && !is_physical_pointer(c, t)) wide_operand = true;
    });
  if (!wide_result && !wide_operand) return false;
  switch (op) {  // kinds that work on flattened words unchanged
    case Op::OpCopyObject: case Op::OpCopyLogical: case Op::OpBitcast: case Op::OpCompositeConstruct:
    case Op::OpCompositeExtract: case Op::OpCompositeInsert: case Op::OpUndef: case Op::OpLoad: case Op::OpStore:
    case Op::OpAccessChain: case Op::OpInBoundsAccessChain: case Op::OpPtrAccessChain: case Op::OpConvertUToPtr:
    case Op::OpConvertPtrToU: case Op::OpVariable: case Op::OpPhi:
    // 64-bit atomics: lower_memory.cpp (Atomic64)
    case Op::OpAtomicLoad: case Op::OpAtomicExchange: case Op::OpAtomicCompareExchange: case Op::OpAtomicIIncrement:
    case Op::OpAtomicIDecrement: case Op::OpAtomicIAdd: case Op::OpAtomicISub: case Op::OpAtomicSMin: case Op::OpAtomicUMin:
    case Op::OpAtomicSMax: case Op::OpAtomicUMax: case Op::OpAtomicAnd: case Op::OpAtomicOr: case Op::OpAtomicXor:
      return false;
    default: break;
  }
  I64 e{c};
  auto arg = [&](uint32_t k) -> const std::vector<Reg>& { return c.val(c.m.operand(in, k)); };
  auto arg_wide = [&](uint32_t k) { return has_wide(c, type_of(c, c.m.operand(in, k))); };
  const TypeInfo& rt = c.type(in.result_type);
  const uint32_t n = rt.op == static_cast<uint16_t>(Op::OpTypeVector) ? rt.count : 1;  // elements
  std::vector<Reg> out;
  auto put = [&](W64 v) { out.push_back(v.lo); if (wide_result) out.push_back(v.hi); };
  // Low word of a shift amount or of an index (32- or 64-bit).
  auto low = [&](uint32_t k, size_t i) { return elem(arg(k), i, arg_wide(k)).lo; };

  if (op == Op::OpExtInst) {
    if (c.m.operand(in, 2) != c.glsl_set) return false;
    auto f = static_cast<GLSLstd450>(c.m.operand(in, 3));
    for (size_t i = 0; i < n && !c.failed(); ++i) {
      W64 a = elem(arg(4), i, true);
      switch (f) {
        case GLSLstd450SAbs: {
          Reg negative = e.cmp(ir::Op::kSLt, a.hi, e.k(0));
          put(e.select(negative, e.neg(a), a));
          break;
        }
        case GLSLstd450SSign: {
          Reg negative = e.cmp(ir::Op::kSLt, a.hi, e.k(0));
          Reg zero = e.compare(Op::OpIEqual, a, {e.k(0), e.k(0)});
          W64 r = e.select(zero, {e.k(0), e.k(0)}, {e.k(1), e.k(0)});
          put(e.select(negative, {e.k(~0u), e.k(~0u)}, r));
          break;
        }
        case GLSLstd450SMin: case GLSLstd450SMax: case GLSLstd450UMin: case GLSLstd450UMax: {
          bool is_signed = f == GLSLstd450SMin || f == GLSLstd450SMax;
          put(e.min_max(is_signed, f == GLSLstd450SMax || f == GLSLstd450UMax, a, elem(arg(5), i, true)));
          break;
        }
        case GLSLstd450SClamp: case GLSLstd450UClamp: {
          bool is_signed = f == GLSLstd450SClamp;
          W64 lo_bound = e.min_max(is_signed, true, a, elem(arg(5), i, true));
          put(e.min_max(is_signed, false, lo_bound, elem(arg(6), i, true)));
          break;
        }
        default: c.unsupported("GLSL.std.450 instruction " + std::to_string(static_cast<int>(f)) + " on 64-bit integers"); return true;
      }
    }
    c.vals[in.result_id] = std::move(out);
    return true;
  }

  for (size_t i = 0; i < n && !c.failed(); ++i) {
    switch (op) {
      case Op::OpIAdd: put(e.add(elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpISub: put(e.sub(elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpIMul: put(e.mul(elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpSNegate: put(e.neg(elem(arg(2), i, true))); break;
      case Op::OpNot: {
        W64 a = elem(arg(2), i, true);
        put({e.op(ir::Op::kNot, a.lo), e.op(ir::Op::kNot, a.hi)});
        break;
      }
      case Op::OpBitwiseAnd: case Op::OpBitwiseOr: case Op::OpBitwiseXor: {
        ir::Op o = op == Op::OpBitwiseAnd ? ir::Op::kBitAnd : op == Op::OpBitwiseOr ? ir::Op::kBitOr : ir::Op::kBitXor;
        W64 a = elem(arg(2), i, true), b = elem(arg(3), i, true);
        put({e.op(o, a.lo, b.lo), e.op(o, a.hi, b.hi)});
        break;
      }
      case Op::OpShiftLeftLogical: case Op::OpShiftRightLogical: case Op::OpShiftRightArithmetic: {
        Reg s = low(3, i);
        if (!wide_result) {  // 32-bit base, 64-bit amount
          ir::Op o = op == Op::OpShiftLeftLogical ? ir::Op::kShl : op == Op::OpShiftRightLogical ? ir::Op::kShrL : ir::Op::kShrA;
          const uint32_t bits = narrow_bits(narrow_of(c, in.result_type));  // an 8/16-bit base: sign in, width out
          Reg base = elem(arg(2), i, false).lo;
          if (bits < 32 && o == ir::Op::kShrA) base = sign_extend_from(c, base, bits);
          Reg r = e.op(o, base, s);
          out.push_back(bits < 32 ? zero_extend_to(c, r, bits) : r);
          break;
        }
        W64 a = elem(arg(2), i, true);
        put(op == Op::OpShiftLeftLogical ? e.shl(a, s) : e.shr(a, s, op == Op::OpShiftRightArithmetic));
        break;
      }
      case Op::OpUDiv: put(e.half_op(ir::Op::kUDiv64Lo, ir::Op::kUDiv64Hi, elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpSDiv: put(e.half_op(ir::Op::kSDiv64Lo, ir::Op::kSDiv64Hi, elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpUMod: put(e.half_op(ir::Op::kUMod64Lo, ir::Op::kUMod64Hi, elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpSRem: put(e.half_op(ir::Op::kSRem64Lo, ir::Op::kSRem64Hi, elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpSMod: put(e.half_op(ir::Op::kSMod64Lo, ir::Op::kSMod64Hi, elem(arg(2), i, true), elem(arg(3), i, true))); break;
      case Op::OpSelect: {
        const std::vector<Reg>& cond = arg(2);
        Reg cnd = cond.size() == 1 ? cond[0] : cond[i < cond.size() ? i : 0];
        put(e.select(cnd, elem(arg(3), i, true), elem(arg(4), i, true)));
        break;
      }
      case Op::OpUConvert: case Op::OpSConvert: {
        if (!wide_result) {  // 64 -> 32, 16 or 8: the low word, masked to 8/16 bits
          Reg lo = elem(arg(2), i, true).lo;
          uint32_t bits = narrow_bits(narrow_of(c, in.result_type));
          out.push_back(bits < 32 ? zero_extend_to(c, lo, bits) : lo);
          break;
        }
        if (arg_wide(2)) { put(elem(arg(2), i, true)); break; }
        Reg v = elem(arg(2), i, false).lo;
        uint32_t from_bits = narrow_bits(narrow_of(c, type_of(c, c.m.operand(in, 2))));
        if (from_bits < 32 && op == Op::OpSConvert) v = sign_extend_from(c, v, from_bits);  // 8/16 bits are zero-extended
        put({v, op == Op::OpSConvert ? e.op(ir::Op::kShrA, v, e.k(31)) : e.k(0)});
        break;
      }
      case Op::OpConvertUToF: case Op::OpConvertSToF: {
        // To float16: one more rounding, exact (|x| < 2^24 is exact in float, anything larger is past the half range).
        W64 a = elem(arg(2), i, true);
        Reg f = c.emit(op == Op::OpConvertUToF ? ir::Op::kU64ToF : ir::Op::kS64ToF, Type::kF32, a.lo, a.hi);
        out.push_back(narrow_of(c, in.result_type) == Narrow::kF16 ? c.emit(ir::Op::kRoundF16, Type::kF32, f) : f);
        break;
      }
      case Op::OpConvertFToU: case Op::OpConvertFToS: {
        Reg f = elem(arg(2), i, false).lo;
        bool u = op == Op::OpConvertFToU;
        put({e.op(u ? ir::Op::kFToU64Lo : ir::Op::kFToS64Lo, f), e.op(u ? ir::Op::kFToU64Hi : ir::Op::kFToS64Hi, f)});
        break;
      }
      case Op::OpVectorExtractDynamic:
      case Op::OpVectorInsertDynamic: {
        // 64-bit elements, or a 64-bit index into a 32-bit vector.
        const bool we = arg_wide(2);
        const uint32_t words = we ? 2 : 1;
        std::vector<Reg> v = arg(2);
        const bool insert = op == Op::OpVectorInsertDynamic;
        Reg idx = low(insert ? 4 : 3, 0);
        auto pick = [&](Reg cond, W64 a, W64 b) {
          return we ? e.select(cond, a, b)
                    : W64{c.emit(ir::Op::kSelect, c.p.regs[b.lo].type, cond, a.lo, b.lo), ir::kNoReg};
        };
        if (!insert) {
          W64 r = elem(v, 0, we);  // out-of-range indices give element 0, as for 32 bits
          for (uint32_t k = 1; k < v.size() / words; ++k) r = pick(e.cmp(ir::Op::kIEq, idx, e.k(k)), elem(v, k, we), r);
          out.push_back(r.lo);
          if (we) out.push_back(r.hi);
        } else {
          W64 comp = elem(arg(3), 0, we);
          for (uint32_t k = 0; k < v.size() / words; ++k) {
            W64 r = pick(e.cmp(ir::Op::kIEq, idx, e.k(k)), comp, elem(v, k, we));
            v[words * k] = r.lo;
            if (we) v[words * k + 1] = r.hi;
          }
          out = v;
        }
        i = n;
        break;
      }
      case Op::OpVectorShuffle: {
        const std::vector<Reg>& a = arg(2);
        const std::vector<Reg>& b = arg(3);
        for (uint32_t j = 4; j < c.m.operand_count(in); ++j) {
          uint32_t k = c.m.operand(in, j);
          if (k == 0xffffffffu) put({e.k(0), e.k(0)});
          else if (k < a.size() / 2) put(elem(a, k, true));
          else if (k - a.size() / 2 < b.size() / 2) put(elem(b, k - a.size() / 2, true));
          else { c.fail(StatusCode::kInvalidSpirv, "bad shuffle index"); return true; }
        }
        i = n;
        break;
      }
      default:
        if (is_compare(op)) {
          out.push_back(e.compare(op, elem(arg(2), i, true), elem(arg(3), i, true)));
          break;
        }
        c.unsupported(std::string("instruction ") + spirv::opcode_name(in.opcode) + " on 64-bit integers");
        return true;
    }
  }
  c.vals[in.result_id] = std::move(out);
  return true;
}

}  // namespace mosaic::lower
