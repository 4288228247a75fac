// Lowering of component-wise arithmetic, logic, comparisons, conversions,
// composite construction/extraction and barriers. Vectors are flattened:
// a vec4 add becomes four scalar IAdd/FAdd instructions, each over W lanes.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

namespace {

// Component-wise op: result component i = op(a[i], b[i], ...). Operands
// with a single component are broadcast (OpVectorTimesScalar-like uses).
void componentwise(Ctx& c, const spirv::Instruction& in, ir::Op op, uint32_t first, uint32_t n) {
  std::vector<ir::Type> rt = flat_types(c, in.result_type);
  std::vector<const std::vector<Reg>*> srcs;
  for (uint32_t i = 0; i < n; ++i) srcs.push_back(&c.val(c.m.operand(in, first + i)));
  if (c.failed()) return;
  std::vector<Reg> out;
  for (size_t k = 0; k < rt.size(); ++k) {
    Reg r[4] = {ir::kNoReg, ir::kNoReg, ir::kNoReg, ir::kNoReg};
    for (uint32_t i = 0; i < n; ++i) {
      const auto& s = *srcs[i];
      if (s.empty()) { c.fail(StatusCode::kInvalidSpirv, "empty operand"); return; }
      r[i] = s.size() == 1 ? s[0] : s[k < s.size() ? k : s.size() - 1];
    }
    out.push_back(c.emit(op, rt[k], r[0], r[1], r[2], r[3]));
  }
  c.vals[in.result_id] = std::move(out);
}

ir::Op simple_op(Op op) {
  switch (op) {
    case Op::OpIAdd: return ir::Op::kIAdd;
    case Op::OpISub: return ir::Op::kISub;
    case Op::OpIMul: return ir::Op::kIMul;
    case Op::OpSDiv: return ir::Op::kSDiv;
    case Op::OpUDiv: return ir::Op::kUDiv;
    case Op::OpSRem: return ir::Op::kSRem;
    case Op::OpSMod: return ir::Op::kSMod;
    case Op::OpUMod: return ir::Op::kUMod;
    case Op::OpSNegate: return ir::Op::kSNegate;
    case Op::OpNot: return ir::Op::kNot;
    case Op::OpBitwiseAnd: return ir::Op::kBitAnd;
    case Op::OpBitwiseOr: return ir::Op::kBitOr;
    case Op::OpBitwiseXor: return ir::Op::kBitXor;
    case Op::OpShiftLeftLogical: return ir::Op::kShl;
    case Op::OpShiftRightLogical: return ir::Op::kShrL;
    case Op::OpShiftRightArithmetic: return ir::Op::kShrA;
    case Op::OpBitReverse: return ir::Op::kBitReverse;
    case Op::OpBitCount: return ir::Op::kBitCount;
    case Op::OpBitFieldInsert: return ir::Op::kBfInsert;
    case Op::OpBitFieldSExtract: return ir::Op::kBfSExtract;
    case Op::OpBitFieldUExtract: return ir::Op::kBfUExtract;
    case Op::OpIEqual: return ir::Op::kIEq;
    case Op::OpINotEqual: return ir::Op::kINe;
    case Op::OpSLessThan: return ir::Op::kSLt;
    case Op::OpSLessThanEqual: return ir::Op::kSLe;
    case Op::OpSGreaterThan: return ir::Op::kSGt;
    case Op::OpSGreaterThanEqual: return ir::Op::kSGe;
    case Op::OpULessThan: return ir::Op::kULt;
    case Op::OpULessThanEqual: return ir::Op::kULe;
    case Op::OpUGreaterThan: return ir::Op::kUGt;
    case Op::OpUGreaterThanEqual: return ir::Op::kUGe;
    case Op::OpFAdd: return ir::Op::kFAdd;
    case Op::OpFSub: return ir::Op::kFSub;
    case Op::OpFMul: return ir::Op::kFMul;
    case Op::OpFDiv: return ir::Op::kFDiv;
    case Op::OpFRem: return ir::Op::kFRem;
    case Op::OpFMod: return ir::Op::kFMod;
    case Op::OpFNegate: return ir::Op::kFNegate;
    case Op::OpFOrdEqual: return ir::Op::kFOrdEq;
    case Op::OpFOrdNotEqual: return ir::Op::kFOrdNe;
    case Op::OpFOrdLessThan: return ir::Op::kFOrdLt;
    case Op::OpFOrdLessThanEqual: return ir::Op::kFOrdLe;
    case Op::OpFOrdGreaterThan: return ir::Op::kFOrdGt;
    case Op::OpFOrdGreaterThanEqual: return ir::Op::kFOrdGe;
    case Op::OpFUnordEqual: return ir::Op::kFUnordEq;
    case Op::OpFUnordNotEqual: return ir::Op::kFUnordNe;
    case Op::OpFUnordLessThan: return ir::Op::kFUnordLt;
    case Op::OpFUnordLessThanEqual: return ir::Op::kFUnordLe;
    case Op::OpFUnordGreaterThan: return ir::Op::kFUnordGt;
    case Op::OpFUnordGreaterThanEqual: return ir::Op::kFUnordGe;
    case Op::OpIsNan: return ir::Op::kIsNan;
    case Op::OpIsInf: return ir::Op::kIsInf;
    case Op::OpConvertFToS: return ir::Op::kFToS;
    case Op::OpConvertFToU: return ir::Op::kFToU;
    case Op::OpConvertSToF: return ir::Op::kSToF;
    case Op::OpConvertUToF: return ir::Op::kUToF;
    case Op::OpQuantizeToF16: return ir::Op::kQuantizeF16;
    case Op::OpLogicalNot: return ir::Op::kLNot;
    case Op::OpLogicalAnd: return ir::Op::kLAnd;
    case Op::OpLogicalOr: return ir::Op::kLOr;
    case Op::OpLogicalEqual: return ir::Op::kLEq;
    case Op::OpLogicalNotEqual: return ir::Op::kLNe;
    case Op::OpSelect: return ir::Op::kSelect;
    case Op::OpVectorTimesScalar: return ir::Op::kFMul;
    case Op::OpMatrixTimesScalar: return ir::Op::kFMul;
    default: return ir::Op::kCount_;
  }
}

// Flattened component index of a composite-extract path.
bool flat_index(Ctx& c, uint32_t type, const spirv::Instruction& in, uint32_t first, uint32_t& offset, uint32_t& rtype) {
  offset = 0;
  for (uint32_t i = first; i < c.m.operand_count(in); ++i) {
    uint32_t k = c.m.operand(in, i);
    const TypeInfo& t = c.type(type);
    auto op = static_cast<Op>(t.op);
    if (op == Op::OpTypeStruct) {
      if (k >= t.members.size()) return false;
      for (uint32_t j = 0; j < k; ++j) offset += c.type(t.members[j]).components;
      type = t.members[k];
    } else if (op == Op::OpTypeVector || op == Op::OpTypeMatrix || op == Op::OpTypeArray) {
      if (k >= t.count) return false;
      offset += k * c.type(t.elem).components;
      type = t.elem;
    } else {
      return false;
    }
  }
  rtype = type;
  return true;
}

// Two results packed as a struct {lo, hi} per component (OpIAddCarry & co).
void extended(Ctx& c, const spirv::Instruction& in, ir::Op lo, ir::Op hi) {
  const auto& a = c.val(c.m.operand(in, 2));
  const auto& b = c.val(c.m.operand(in, 3));
  if (c.failed() || a.size() != b.size()) return;
  std::vector<Reg> out(a.size() * 2);
  for (size_t i = 0; i < a.size(); ++i) {
    out[i] = c.emit(lo, Type::kI32, a[i], b[i]);
    out[a.size() + i] = c.emit(hi, Type::kI32, a[i], b[i]);
  }
  c.vals[in.result_id] = std::move(out);
}

}  // namespace

bool lower_arith_inst(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  ir::Op simple = simple_op(op);
  if (simple != ir::Op::kCount_) {
    uint32_t n = c.m.operand_count(in) - 2;
    if (op == Op::OpSelect) {
      // A scalar condition selects whole composites.
      componentwise(c, in, simple, 2, 3);
      return true;
    }
    componentwise(c, in, simple, 2, n);
    return true;
  }
  switch (op) {
    case Op::OpCopyObject:
    case Op::OpCopyLogical:
    case Op::OpBitcast: {
      uint32_t src = c.m.operand(in, 2);
      auto pit = c.ptrs.find(src);
      // Physical pointers are values as well: the result (maybe another pointee
      // type, or uvec2 / uint64) is built from the address words.
      if (pit != c.ptrs.end() && pit->second.space != ir::Space::kPhysical) { c.ptrs[in.result_id] = pit->second; return true; }
      std::vector<Reg> v = c.val(src);
      if (op == Op::OpBitcast) {
        std::vector<ir::Type> rt = flat_types(c, in.result_type);
        if (rt.size() != v.size()) { c.unsupported("bitcast between different component counts"); return true; }
        for (size_t i = 0; i < v.size(); ++i)
          if (c.p.regs[v[i]].type != rt[i]) v[i] = c.emit(ir::Op::kCopy, rt[i], v[i]);
      }
      c.vals[in.result_id] = std::move(v);
      return true;
    }
    case Op::OpUConvert:
    case Op::OpSConvert:
    case Op::OpFConvert:
    {
      const TypeInfo& rt = c.type(in.result_type);
      uint32_t width = rt.op == static_cast<uint16_t>(Op::OpTypeVector) ? c.type(rt.elem).width : rt.width;
      if (width != 32) c.unsupported("conversion to a non-32-bit type");
    }
      c.vals[in.result_id] = c.val(c.m.operand(in, 2));
      return true;
    case Op::OpUndef:
      lower_constant(c, in);
      return true;
    case Op::OpCompositeConstruct: {
      std::vector<Reg> out;
      for (uint32_t i = 2; i < c.m.operand_count(in); ++i) {
        const auto& e = c.val(c.m.operand(in, i));
        out.insert(out.end(), e.begin(), e.end());
      }
      c.vals[in.result_id] = std::move(out);
      return true;
    }
    case Op::OpCompositeExtract: {
      uint32_t src = c.m.operand(in, 2);
      uint32_t off, rt;
      const auto& v = c.val(src);
      const spirv::Instruction* d = c.m.def_of(src);
      if (c.failed() || !d || !flat_index(c, d->result_type, in, 3, off, rt)) {
        c.fail(StatusCode::kInvalidSpirv, "bad OpCompositeExtract");
        return true;
      }
      uint32_t n = c.type(rt).components;
      if (off + n > v.size()) { c.fail(StatusCode::kInvalidSpirv, "bad OpCompositeExtract"); return true; }
      c.vals[in.result_id] = std::vector<Reg>(v.begin() + off, v.begin() + off + n);
      return true;
    }
    case Op::OpCompositeInsert: {
      std::vector<Reg> v = c.val(c.m.operand(in, 3));
      const auto& obj = c.val(c.m.operand(in, 2));
      uint32_t off, rt;
      if (c.failed() || !flat_index(c, in.result_type, in, 4, off, rt) || off + obj.size() > v.size()) {
        c.fail(StatusCode::kInvalidSpirv, "bad OpCompositeInsert");
        return true;
      }
      for (size_t i = 0; i < obj.size(); ++i) v[off + i] = obj[i];
      c.vals[in.result_id] = std::move(v);
      return true;
    }
    case Op::OpVectorShuffle: {
      const auto& a = c.val(c.m.operand(in, 2));
      const auto& b = c.val(c.m.operand(in, 3));
      if (c.failed()) return true;
      std::vector<Reg> out;
      for (uint32_t i = 4; i < c.m.operand_count(in); ++i) {
        uint32_t k = c.m.operand(in, i);
        if (k == 0xffffffffu) out.push_back(c.konst(c.p.regs[a[0]].type, 0));
        else if (k < a.size()) out.push_back(a[k]);
        else if (k - a.size() < b.size()) out.push_back(b[k - a.size()]);
        else { c.fail(StatusCode::kInvalidSpirv, "bad shuffle index"); return true; }
      }
      c.vals[in.result_id] = std::move(out);
      return true;
    }
    case Op::OpVectorExtractDynamic: {
      const auto& v = c.val(c.m.operand(in, 2));
      Reg idx = c.scalar(c.m.operand(in, 3));
      if (c.failed() || v.empty()) return true;
      Type t = c.p.regs[v[0]].type;
      Reg r = v[0];  // out-of-range indices give component 0 (undefined in SPIR-V)
      for (uint32_t k = 1; k < v.size(); ++k) {
        Reg hit = c.emit(ir::Op::kIEq, Type::kBool, idx, c.konst(Type::kI32, k));
        r = c.emit(ir::Op::kSelect, t, hit, v[k], r);
      }
      c.vals[in.result_id] = {r};
      return true;
    }
    case Op::OpVectorInsertDynamic: {
      std::vector<Reg> v = c.val(c.m.operand(in, 2));
      Reg comp = c.scalar(c.m.operand(in, 3));
      Reg idx = c.scalar(c.m.operand(in, 4));
      if (c.failed()) return true;
      for (uint32_t k = 0; k < v.size(); ++k) {
        Reg hit = c.emit(ir::Op::kIEq, Type::kBool, idx, c.konst(Type::kI32, k));
        v[k] = c.emit(ir::Op::kSelect, c.p.regs[v[k]].type, hit, comp, v[k]);
      }
      c.vals[in.result_id] = std::move(v);
      return true;
    }
    case Op::OpAny:
    case Op::OpAll: {
      const auto& v = c.val(c.m.operand(in, 2));
      if (c.failed() || v.empty()) return true;
      Reg r = v[0];
      for (size_t k = 1; k < v.size(); ++k)
        r = c.emit(op == Op::OpAny ? ir::Op::kLOr : ir::Op::kLAnd, Type::kBool, r, v[k]);
      c.vals[in.result_id] = {r};
      return true;
    }
    case Op::OpIAddCarry: extended(c, in, ir::Op::kIAdd, ir::Op::kUAddCarry); return true;
    case Op::OpISubBorrow: extended(c, in, ir::Op::kISub, ir::Op::kUSubBorrow); return true;
    case Op::OpUMulExtended: extended(c, in, ir::Op::kIMul, ir::Op::kUMulHi); return true;
    case Op::OpSMulExtended: extended(c, in, ir::Op::kIMul, ir::Op::kSMulHi); return true;
    case Op::OpControlBarrier: {
      // A subgroup's lanes run in lockstep in every backend: nothing to wait for.
      uint32_t scope = 0;
      if (c.const_u32(c.m.operand(in, 0), scope) && scope == static_cast<uint32_t>(spv::Scope::Subgroup)) return true;
      // Tessellation control: all invocations of a patch are the lanes of one
      // SIMD group (raster/tessellation_stage.cpp), which every backend runs in
      // lockstep, so each store before the barrier is done for every lane first.
      if (c.p.stage == abi::Stage::kTessellationControl) return true;
      ir::Inst b;
      b.op = ir::Op::kBarrier;
      c.emit_inst(b);
      c.p.uses_barrier = true;
      return true;
    }
    case Op::OpDPdx: case Op::OpDPdy: case Op::OpFwidth: case Op::OpDPdxFine: case Op::OpDPdyFine:
    case Op::OpFwidthFine: case Op::OpDPdxCoarse: case Op::OpDPdyCoarse: case Op::OpFwidthCoarse: {
      if (c.p.stage != abi::Stage::kFragment) { c.fail(StatusCode::kInvalidSpirv, "derivative outside a fragment shader"); return true; }
      bool fine = op == Op::OpDPdxFine || op == Op::OpDPdyFine || op == Op::OpFwidthFine;
      bool fwidth = op == Op::OpFwidth || op == Op::OpFwidthFine || op == Op::OpFwidthCoarse;
      bool dy = op == Op::OpDPdy || op == Op::OpDPdyFine || op == Op::OpDPdyCoarse;
      auto deriv = [&](Reg v, uint32_t axis) {
        ir::Inst d;
        d.op = ir::Op::kDeriv;
        d.type = Type::kF32;
        d.src[0] = v;
        d.imm = axis;
        d.imm2 = fine ? 1 : 0;
        d.dst = c.p.new_reg(Type::kF32);
        c.emit_inst(d);
        return d.dst;
      };
      std::vector<Reg> out;
      for (Reg v : c.val(c.m.operand(in, 2))) {
        if (!fwidth) { out.push_back(deriv(v, dy ? 1 : 0)); continue; }
        Reg ax = c.emit(ir::Op::kFAbs, Type::kF32, deriv(v, 0));
        Reg ay = c.emit(ir::Op::kFAbs, Type::kF32, deriv(v, 1));
        out.push_back(c.emit(ir::Op::kFAdd, Type::kF32, ax, ay));
      }
      c.vals[in.result_id] = std::move(out);
      return true;
    }
    case Op::OpMemoryBarrier:
      // The interpreter runs a workgroup in lockstep and memory is coherent.
      return true;
    default: return false;
  }
}

}  // namespace mosaic::lower
