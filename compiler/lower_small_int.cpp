// Lowering of 8- and 16-bit integer instructions (shaderInt8 / shaderInt16).
// An 8/16-bit integer is a 32-bit register holding its value zero-extended,
// whatever its signedness (SPIR-V signedness is not semantic: int16 and
// uint16 share OpIAdd and may be bitcast into each other for free). So every
// IR op and both backends stay 32-bit and unchanged: ops that can carry
// beyond the width (add, sub, mul, shl, not, negate...) are masked back to it,
// ops that read the sign (signed divide, compares, arithmetic shift, SConvert,
// SAbs...) sign-extend their operands first; the rest (and/or/xor, unsigned
// divide and compares, select, composites) work on the zero-extended form as
// they are and go to lower_arith.cpp. Bitcasts between types of other
// component widths (i16vec2 <-> uint, f16vec2 <-> uint, u8vec4 <-> uint...)
// repack the bits here. Vulkan limits the bit instructions (BitCount,
// BitReverse, BitField*, FindILsb/SMsb/UMsb) to 32 bits (VUID-StandaloneSpirv-Base-04781).
#include <spirv/unified1/GLSL.std.450.h>

#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"
#include "compiler/spirv_tables.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

Reg zero_extend_to(Ctx& c, Reg v, uint32_t bits) {
  return c.emit(ir::Op::kBitAnd, Type::kI32, v, c.konst(Type::kI32, (1u << bits) - 1));
}
Reg sign_extend_from(Ctx& c, Reg v, uint32_t bits) {
  Reg s = c.konst(Type::kI32, 32 - bits);
  return c.emit(ir::Op::kShrA, Type::kI32, c.emit(ir::Op::kShl, Type::kI32, v, s), s);
}

namespace {

uint32_t type_of(const Ctx& c, uint32_t id) {
  const spirv::Instruction* d = c.m.def_of(id);
  return d ? d->result_type : 0;
}
bool is_small_int(const Ctx& c, uint32_t type) {
  Narrow n = narrow_of(c, type);
  return n == Narrow::kI8 || n == Narrow::kI16;
}
// Bits of a value's integer components: 8, 16 or 32 (64-bit values are 32-bit words here).
uint32_t int_bits(const Ctx& c, uint32_t type) {
  Narrow n = narrow_of(c, type);
  return n == Narrow::kI8 ? 8 : n == Narrow::kI16 ? 16 : 32;
}

// How an op treats 8/16-bit values: which operands it sign-extends (bit i:
// operand i) and whether its result is masked to the result's width.
struct Rule {
  ir::Op op;
  uint32_t sext;
  bool mask;
};

bool rule_of(Op op, Rule& r) {
  switch (op) {
    case Op::OpIAdd: r = {ir::Op::kIAdd, 0, true}; return true;
    case Op::OpISub: r = {ir::Op::kISub, 0, true}; return true;
    case Op::OpIMul: r = {ir::Op::kIMul, 0, true}; return true;
    case Op::OpSNegate: r = {ir::Op::kSNegate, 0, true}; return true;
    case Op::OpNot: r = {ir::Op::kNot, 0, true}; return true;
    case Op::OpShiftLeftLogical: r = {ir::Op::kShl, 0, true}; return true;
    case Op::OpShiftRightArithmetic: r = {ir::Op::kShrA, 1, true}; return true;
    case Op::OpSDiv: r = {ir::Op::kSDiv, 3, true}; return true;
    case Op::OpSRem: r = {ir::Op::kSRem, 3, true}; return true;
    case Op::OpSMod: r = {ir::Op::kSMod, 3, true}; return true;
    case Op::OpSLessThan: r = {ir::Op::kSLt, 3, false}; return true;
    case Op::OpSLessThanEqual: r = {ir::Op::kSLe, 3, false}; return true;
    case Op::OpSGreaterThan: r = {ir::Op::kSGt, 3, false}; return true;
    case Op::OpSGreaterThanEqual: r = {ir::Op::kSGe, 3, false}; return true;
    case Op::OpSConvert: r = {ir::Op::kCopy, 1, true}; return true;
    case Op::OpUConvert: r = {ir::Op::kCopy, 0, true}; return true;
    case Op::OpConvertSToF: r = {ir::Op::kSToF, 1, false}; return true;
    case Op::OpConvertFToS: r = {ir::Op::kFToS, 0, true}; return true;
    case Op::OpConvertFToU: r = {ir::Op::kFToU, 0, true}; return true;
    default: return false;
  }
}

bool glsl_rule_of(GLSLstd450 f, Rule& r) {
  switch (f) {
    case GLSLstd450SAbs: r = {ir::Op::kSAbs, 1, true}; return true;
    case GLSLstd450SSign: r = {ir::Op::kSSign, 1, true}; return true;
    case GLSLstd450SMin: r = {ir::Op::kSMin, 3, true}; return true;
    case GLSLstd450SMax: r = {ir::Op::kSMax, 3, true}; return true;
    case GLSLstd450SClamp: r = {ir::Op::kSClamp, 7, true}; return true;
    case GLSLstd450UMin: r = {ir::Op::kUMin, 0, false}; return true;
    case GLSLstd450UMax: r = {ir::Op::kUMax, 0, false}; return true;
    case GLSLstd450UClamp: r = {ir::Op::kUClamp, 0, false}; return true;
    default: return false;
  }
}

// Component-wise application of a rule to operands first..first+n-1 (scalar
// operands broadcast, as in lower_arith.cpp).
void apply(Ctx& c, const spirv::Instruction& in, const Rule& r, uint32_t first, uint32_t n) {
  std::vector<ir::Type> rt = flat_types(c, in.result_type);
  const uint32_t rbits = in.result_type && c.type(in.result_type).scalar == Type::kI32 ? int_bits(c, in.result_type) : 32;
  std::vector<std::vector<Reg>> srcs(n);
  std::vector<uint32_t> sbits(n);
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t id = c.m.operand(in, first + i);
    srcs[i] = c.val(id);
    sbits[i] = int_bits(c, type_of(c, id));
    if (srcs[i].empty() && !c.failed()) c.fail(StatusCode::kInvalidSpirv, "empty operand");
  }
  if (c.failed()) return;
  std::vector<Reg> out;
  for (size_t k = 0; k < rt.size(); ++k) {
    Reg a[4] = {ir::kNoReg, ir::kNoReg, ir::kNoReg, ir::kNoReg};
    for (uint32_t i = 0; i < n; ++i) {
      const std::vector<Reg>& s = srcs[i];
      a[i] = s.size() == 1 ? s[0] : s[k < s.size() ? k : s.size() - 1];
      if (((r.sext >> i) & 1u) && sbits[i] < 32) a[i] = sign_extend_from(c, a[i], sbits[i]);
    }
    Reg v = c.emit(r.op, rt[k], a[0], a[1], a[2], a[3]);
    if (r.mask && rt[k] == Type::kI32 && rbits < 32) v = zero_extend_to(c, v, rbits);
    out.push_back(v);
  }
  c.vals[in.result_id] = std::move(out);
  if (narrow_of(c, in.result_type) == Narrow::kF16) round_half_components(c, in.result_id, in.result_type);
}

// A value's bits as little-endian pieces (register, width): halves become
// their 16 bits, floats their bits; 64-bit values are already two words.
struct Piece {
  Reg bits;
  uint32_t width;
};
std::vector<Piece> pieces_of(Ctx& c, uint32_t type, const std::vector<Reg>& v) {
  std::vector<Narrow> kinds = flat_narrow(c, type);
  std::vector<Piece> out;
  for (size_t i = 0; i < v.size() && i < kinds.size(); ++i) {
    Reg r = v[i];
    if (kinds[i] == Narrow::kF16) r = c.emit(ir::Op::kPackHalf2x16, Type::kI32, r, c.konst(Type::kF32, 0));
    else if (c.p.regs[r].type != Type::kI32) r = c.emit(ir::Op::kCopy, Type::kI32, r);
    out.push_back({r, narrow_bits(kinds[i])});
  }
  return out;
}

void bitcast(Ctx& c, const spirv::Instruction& in) {
  uint32_t src = c.m.operand(in, 2);
  std::vector<Piece> from = pieces_of(c, type_of(c, src), c.val(src));
  std::vector<Narrow> to = flat_narrow(c, in.result_type);
  std::vector<ir::Type> to_types = flat_types(c, in.result_type);
  uint32_t total = 0, want = 0;
  for (const Piece& p : from) total += p.width;
  for (Narrow n : to) want += narrow_bits(n);
  if (c.failed()) return;
  if (total != want || to.size() != to_types.size()) { c.fail(StatusCode::kInvalidSpirv, "bitcast between types of different sizes"); return; }
  std::vector<Reg> out;
  uint32_t at = 0;  // bit offset of the output component
  size_t first = 0;
  uint32_t first_at = 0;  // bit offset of from[first]
  for (size_t k = 0; k < to.size(); ++k) {
    const uint32_t w = narrow_bits(to[k]);
    while (first_at + from[first].width <= at) first_at += from[first++].width;
    Reg r;
    if (from[first].width >= w) {  // inside one piece: shift down, keep w bits
      r = from[first].bits;
      if (at > first_at) r = c.emit(ir::Op::kShrL, Type::kI32, r, c.konst(Type::kI32, at - first_at));
      if (w < from[first].width) r = zero_extend_to(c, r, w);
    } else {  // several whole pieces: or them together
      r = c.konst(Type::kI32, 0);
      uint32_t pos = first_at;
      for (size_t j = first; pos < at + w; pos += from[j++].width) {
        Reg part = from[j].bits;
        if (pos > at) part = c.emit(ir::Op::kShl, Type::kI32, part, c.konst(Type::kI32, pos - at));
        r = c.emit(ir::Op::kBitOr, Type::kI32, r, part);
      }
    }
    if (to[k] == Narrow::kF16) r = c.emit(ir::Op::kUnpackHalf2x16, Type::kF32, r, c.konst(Type::kI32, 0));
    else if (to_types[k] != Type::kI32) r = c.emit(ir::Op::kCopy, to_types[k], r);
    out.push_back(r);
    at += w;
  }
  c.vals[in.result_id] = std::move(out);
}

// OpIAddCarry & co on 8/16 bits: the 32-bit result holds both halves.
void extended(Ctx& c, const spirv::Instruction& in, Op op) {
  const std::vector<Reg> a = c.val(c.m.operand(in, 2)), b = c.val(c.m.operand(in, 3));
  const uint32_t bits = int_bits(c, type_of(c, c.m.operand(in, 2)));
  if (c.failed() || a.size() != b.size()) return;
  std::vector<Reg> out(a.size() * 2);
  auto k = [&](uint32_t v) { return c.konst(Type::kI32, v); };
  for (size_t i = 0; i < a.size(); ++i) {
    Reg lo, hi;
    if (op == Op::OpISubBorrow) {
      lo = zero_extend_to(c, c.emit(ir::Op::kISub, Type::kI32, a[i], b[i]), bits);
      hi = c.emit(ir::Op::kSelect, Type::kI32, c.emit(ir::Op::kULt, Type::kBool, a[i], b[i]), k(1), k(0));
    } else {
      const bool is_signed = op == Op::OpSMulExtended;
      Reg x = is_signed ? sign_extend_from(c, a[i], bits) : a[i];
      Reg y = is_signed ? sign_extend_from(c, b[i], bits) : b[i];
      Reg full = c.emit(op == Op::OpIAddCarry ? ir::Op::kIAdd : ir::Op::kIMul, Type::kI32, x, y);  // exact in 32 bits
      lo = zero_extend_to(c, full, bits);
      hi = zero_extend_to(c, c.emit(is_signed ? ir::Op::kShrA : ir::Op::kShrL, Type::kI32, full, k(bits)), bits);
    }
    out[i] = lo;
    out[a.size() + i] = hi;
  }
  c.vals[in.result_id] = std::move(out);
}

}  // namespace

bool lower_small_int_inst(Ctx& c, const spirv::Instruction& in) {
  if (static_cast<spv::Op>(in.opcode) >= spv::Op::OpGroupNonUniformElect && static_cast<spv::Op>(in.opcode) <= spv::Op::OpGroupNonUniformQuadSwap)
    return false;  // subgroup operations on these types: lower_subgroup.cpp
  if (!in.result_type) return false;
  auto op = static_cast<Op>(in.opcode);
  const bool small_result = is_small_int(c, in.result_type);
  bool small_operand = false, narrow_operand = false;
  spirv::for_each_id(c.m.inst_words(in), [&](uint32_t w) {
    uint32_t t = w > 2 ? type_of(c, c.m.words[in.offset + w]) : 0;
    if (t && is_small_int(c, t)) small_operand = true;
    if (t && narrow_of(c, t) != Narrow::kNone) narrow_operand = true;
  });
  if (op == Op::OpBitcast) {
    if (!narrow_operand && narrow_of(c, in.result_type) == Narrow::kNone) return false;
    if (c.ptrs.count(c.m.operand(in, 2))) return false;  // pointer bitcasts: lower_arith.cpp
    bitcast(c, in);
    return true;
  }
  if (!small_result && !small_operand) return false;
  if (op == Op::OpExtInst) {
    if (c.m.operand(in, 2) != c.glsl_set) return false;
    Rule r;
    if (!glsl_rule_of(static_cast<GLSLstd450>(c.m.operand(in, 3)), r)) {
      c.unsupported("GLSL.std.450 instruction " + std::to_string(c.m.operand(in, 3)) + " on 8/16-bit integers");
      return true;
    }
    apply(c, in, r, 4, c.m.operand_count(in) - 4);
    return true;
  }
  Rule r;
  if (rule_of(op, r)) {
    apply(c, in, r, 2, c.m.operand_count(in) - 2);
    return true;
  }
  switch (op) {
    case Op::OpIAddCarry: case Op::OpISubBorrow: case Op::OpUMulExtended: case Op::OpSMulExtended:
      extended(c, in, op);
      return true;
    case Op::OpSDot: case Op::OpUDot: case Op::OpSUDot: case Op::OpSDotAccSat: case Op::OpUDotAccSat: case Op::OpSUDotAccSat:
      c.unsupported("integer dot products on 8/16-bit vectors");
      return true;
    default: return false;  // works on the zero-extended form as it is
  }
}

}  // namespace mosaic::lower
