// Integer dot products (shaderIntegerDotProduct): OpSDot, OpUDot, OpSUDot and
// their accumulate-saturate forms, on vectors of 32-bit integers or on 4x8-bit
// packed vectors, lowered to the existing 32-bit IR ops. The plain forms wrap
// to the result width (the spec's "low-order N bits"), so 32-bit wrapping
// arithmetic is exact. The saturating forms need the exact sum first: it is
// carried in three 32-bit limbs (96 bits hold four 64-bit products plus the
// accumulator) and clamped to the result range at the end.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"

namespace mosaic::lower {
namespace {

using spv::Op;
using ir::Type;

// A 96-bit two's complement integer, least significant limb first.
struct Wide {
  Reg w[3];
};

Reg k32(Ctx& c, uint32_t v) { return c.konst(Type::kI32, v); }
Reg op2(Ctx& c, ir::Op op, Reg a, Reg b) { return c.emit(op, Type::kI32, a, b); }
Reg test(Ctx& c, ir::Op op, Reg a, Reg b) { return c.emit(op, Type::kBool, a, b); }
Reg select(Ctx& c, Reg cond, Reg a, Reg b) { return c.emit(ir::Op::kSelect, Type::kI32, cond, a, b); }

Wide widen(Ctx& c, Reg v, bool is_signed) {
  Reg hi = is_signed ? op2(c, ir::Op::kShrA, v, k32(c, 31)) : k32(c, 0);
  return {{v, hi, hi}};
}

Wide add(Ctx& c, const Wide& a, const Wide& b) {
  Wide r;
  r.w[0] = op2(c, ir::Op::kIAdd, a.w[0], b.w[0]);
  Reg carry0 = op2(c, ir::Op::kUAddCarry, a.w[0], b.w[0]);
  Reg s1 = op2(c, ir::Op::kIAdd, a.w[1], b.w[1]);
  Reg carry1 = op2(c, ir::Op::kUAddCarry, a.w[1], b.w[1]);
  r.w[1] = op2(c, ir::Op::kIAdd, s1, carry0);
  carry1 = op2(c, ir::Op::kIAdd, carry1, op2(c, ir::Op::kUAddCarry, s1, carry0));
  r.w[2] = op2(c, ir::Op::kIAdd, op2(c, ir::Op::kIAdd, a.w[2], b.w[2]), carry1);
  return r;
}

// The exact 64-bit product of a (signed if a_signed) and b (signed if b_signed), widened.
Wide product(Ctx& c, Reg a, bool a_signed, Reg b, bool b_signed) {
  Reg lo = op2(c, ir::Op::kIMul, a, b);
  Reg hi;
  if (a_signed && b_signed) {
    hi = op2(c, ir::Op::kSMulHi, a, b);
  } else {
    hi = op2(c, ir::Op::kUMulHi, a, b);
    // A negative signed operand is 2^32 less than its unsigned reading.
    if (a_signed) hi = op2(c, ir::Op::kISub, hi, select(c, test(c, ir::Op::kSLt, a, k32(c, 0)), b, k32(c, 0)));
    if (b_signed) hi = op2(c, ir::Op::kISub, hi, select(c, test(c, ir::Op::kSLt, b, k32(c, 0)), a, k32(c, 0)));
  }
  Reg top = (a_signed || b_signed) ? op2(c, ir::Op::kShrA, hi, k32(c, 31)) : k32(c, 0);
  return {{lo, hi, top}};
}

// The components of a dot product operand: its vector components, or the four
// bytes of a packed 4x8-bit value (sign- or zero-extended).
std::vector<Reg> components(Ctx& c, uint32_t id, bool packed, bool is_signed) {
  if (!packed) return c.val(id);
  Reg v = c.scalar(id);
  std::vector<Reg> out;
  for (uint32_t i = 0; i < 4; ++i)
    out.push_back(c.emit(is_signed ? ir::Op::kBfSExtract : ir::Op::kBfUExtract, Type::kI32, v, k32(c, 8 * i), k32(c, 8)));
  return out;
}

}  // namespace

bool lower_dot_inst(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  bool acc = false, a_signed = true, b_signed = true;
  switch (op) {
    case Op::OpSDot: break;
    case Op::OpUDot: a_signed = b_signed = false; break;
    case Op::OpSUDot: b_signed = false; break;
    case Op::OpSDotAccSat: acc = true; break;
    case Op::OpUDotAccSat: acc = true, a_signed = b_signed = false; break;
    case Op::OpSUDotAccSat: acc = true, b_signed = false; break;
    default: return false;
  }
  const bool result_signed = a_signed;  // SUDot's result is signed
  const uint32_t first_optional = acc ? 5 : 4;
  const bool packed = c.m.operand_count(in) > first_optional;
  if (packed && c.m.operand(in, first_optional) != static_cast<uint32_t>(spv::PackedVectorFormat::PackedVectorFormat4x8Bit)) {
    c.fail(StatusCode::kInvalidSpirv, "unknown packed vector format");
    return true;
  }
  const TypeInfo& rt = c.type(in.result_type);
  if (rt.width != 32) {
    c.unsupported("integer dot product with a result narrower or wider than 32 bits");
    return true;
  }
  std::vector<Reg> a = components(c, c.m.operand(in, 2), packed, a_signed);
  std::vector<Reg> b = components(c, c.m.operand(in, 3), packed, b_signed);
  if (c.failed()) return true;
  if (a.size() != b.size() || a.empty()) {
    c.fail(StatusCode::kInvalidSpirv, "integer dot product of vectors of different sizes");
    return true;
  }
  Reg result;
  if (!acc) {
    result = op2(c, ir::Op::kIMul, a[0], b[0]);
    for (size_t i = 1; i < a.size(); ++i) result = op2(c, ir::Op::kIAdd, result, op2(c, ir::Op::kIMul, a[i], b[i]));
  } else {
    Wide sum = widen(c, c.scalar(c.m.operand(in, 4)), result_signed);
    for (size_t i = 0; i < a.size(); ++i) sum = add(c, sum, product(c, a[i], a_signed, b[i], b_signed));
    Reg fits, high;
    if (result_signed) {
      Reg sign = op2(c, ir::Op::kShrA, sum.w[0], k32(c, 31));
      fits = test(c, ir::Op::kLAnd, test(c, ir::Op::kIEq, sum.w[1], sign), test(c, ir::Op::kIEq, sum.w[2], sign));
      Reg negative = test(c, ir::Op::kSLt, sum.w[2], k32(c, 0));
      high = select(c, negative, k32(c, 0x80000000u), k32(c, 0x7fffffffu));
    } else {
      fits = test(c, ir::Op::kIEq, op2(c, ir::Op::kBitOr, sum.w[1], sum.w[2]), k32(c, 0));
      high = k32(c, 0xffffffffu);
    }
    result = select(c, fits, sum.w[0], high);
  }
  c.vals[in.result_id] = {result};
  return true;
}

}  // namespace mosaic::lower
