// Lowering of float16 results (shaderFloat16). A float16 is a float32
// register holding a half-representable value, so the float32 lowering of
// every instruction applies unchanged and a rounding to half (RoundF16: to
// nearest even, overflow to infinity, half denormals kept) follows the ops
// that can leave the half grid. float32 has more than 2 * 11 + 2 significand
// bits, so + - * / and sqrt computed in float32 and then rounded are the
// correctly rounded half results; other built-ins are the float32 result,
// rounded. Ops that are exact on half values (negate, abs, compares,
// select, composites, loads, conversions to wider types) need no rounding.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

void round_half_components(Ctx& c, uint32_t result_id, uint32_t result_type) {
  std::vector<Narrow> kinds = flat_narrow(c, result_type);
  std::vector<Reg>& v = c.vals[result_id];
  for (size_t i = 0; i < v.size() && i < kinds.size(); ++i)
    if (kinds[i] == Narrow::kF16) v[i] = c.emit(ir::Op::kRoundF16, Type::kF32, v[i]);
}

namespace {

bool has_half(const Ctx& c, uint32_t type) {
  for (Narrow n : flat_narrow(c, type))
    if (n == Narrow::kF16) return true;
  return false;
}

// Instructions whose float32 result may fall between halves.
bool rounds(Op op) {
  switch (op) {
    case Op::OpFAdd: case Op::OpFSub: case Op::OpFMul: case Op::OpFDiv: case Op::OpFRem: case Op::OpFMod:
    case Op::OpVectorTimesScalar: case Op::OpMatrixTimesScalar: case Op::OpConvertSToF: case Op::OpConvertUToF:
    case Op::OpDot: case Op::OpMatrixTimesVector: case Op::OpVectorTimesMatrix: case Op::OpMatrixTimesMatrix:
    case Op::OpOuterProduct: case Op::OpExtInst:
    case Op::OpDPdx: case Op::OpDPdy: case Op::OpFwidth: case Op::OpDPdxFine: case Op::OpDPdyFine:
    case Op::OpFwidthFine: case Op::OpDPdxCoarse: case Op::OpDPdyCoarse: case Op::OpFwidthCoarse:
      return true;
    default: return false;
  }
}

}  // namespace

bool lower_float16_inst(Ctx& c, const spirv::Instruction& in) {
  if (static_cast<spv::Op>(in.opcode) >= spv::Op::OpGroupNonUniformElect && static_cast<spv::Op>(in.opcode) <= spv::Op::OpGroupNonUniformQuadSwap)
    return false;  // subgroup operations on these types: lower_subgroup.cpp
  if (!in.result_type || !has_half(c, in.result_type)) return false;
  auto op = static_cast<Op>(in.opcode);
  if (op == Op::OpFConvert) {  // from float32 (float64 is not supported): round; from half: as it is
    c.vals[in.result_id] = c.val(c.m.operand(in, 2));
    round_half_components(c, in.result_id, in.result_type);
    return true;
  }
  if (!rounds(op)) return false;
  if (!(lower_arith_inst(c, in) || lower_glsl_inst(c, in) || lower_matrix_inst(c, in))) return false;
  if (!c.failed()) round_half_components(c, in.result_id, in.result_type);
  return true;
}

}  // namespace mosaic::lower
