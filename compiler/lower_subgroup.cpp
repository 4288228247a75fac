// Lowering of OpGroupNonUniform* (subgroup operations) and the subgroup
// built-ins that are arithmetic on SubgroupLocalInvocationId. Cross-lane
// operations become Op::kSubgroup per scalar component (compiler/subgroup.h);
// a ballot is a uvec4 of which only word 0 can be non-zero (8 lanes), so the
// ballot-reading operations are per-lane bit arithmetic on word 0.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"
#include "compiler/spirv_tables.h"
#include "compiler/subgroup.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

namespace {

constexpr uint32_t kLaneBits = (1u << kSubgroupSize) - 1;  // the bits a ballot word can hold

Reg local_id(Ctx& c) {
  ir::Inst in;
  in.op = ir::Op::kBuiltin;
  in.imm = static_cast<uint32_t>(ir::Builtin::kSubgroupLocalInvocationId);
  in.dst = c.p.new_reg(Type::kI32);
  c.emit_inst(in);
  return in.dst;
}

Reg emit_subgroup(Ctx& c, SubgroupKind k, ir::Op op, Type t, Reg value, Reg lane = ir::kNoReg, uint32_t cluster = 0,
                  uint32_t flags = 0) {
  ir::Inst in;
  in.op = ir::Op::kSubgroup;
  in.type = t;
  in.dst = c.p.new_reg(t);
  in.src[0] = value;
  in.src[1] = lane;
  in.imm = subgroup_imm(k, op) | flags;
  in.imm2 = cluster;
  c.emit_inst(in);
  return in.dst;
}

// The scalar type of a value's components: width and whether it is a float.
struct ScalarOf {
  uint32_t width = 32;
  bool is_float = false;
};
ScalarOf scalar_of(const Ctx& c, uint32_t type) {
  const TypeInfo* t = &c.type(type);
  while (t->op == static_cast<uint16_t>(Op::OpTypeVector)) t = &c.type(t->elem);
  ScalarOf r;
  if (t->op == static_cast<uint16_t>(Op::OpTypeInt) || t->op == static_cast<uint16_t>(Op::OpTypeFloat)) r.width = t->width;
  r.is_float = t->op == static_cast<uint16_t>(Op::OpTypeFloat);
  return r;
}

// One component of a cross-lane arithmetic operation on any width
// (shaderSubgroupExtendedTypes and doubles): 64-bit values as two instructions
// on the (low, high) pair; 8/16-bit integers held zero-extended, signed
// min/max on their sign-extended values, results clamped into the type (only
// the identity of an empty exclusive scan lies outside it) and re-masked;
// float16 rounded at every step by the runtime.
std::vector<Reg> arith_component(Ctx& c, SubgroupKind k, ir::Op op, ScalarOf st, const Reg* v, uint32_t cluster) {
  if (st.width == 64) {
    Reg lo = emit_subgroup(c, k, op, Type::kI32, v[0], v[1], cluster, kSubgroupWide);
    Reg hi = emit_subgroup(c, k, op, Type::kI32, v[0], v[1], cluster, kSubgroupWide | kSubgroupHigh);
    return {lo, hi};
  }
  const Type t = st.is_float ? Type::kF32 : op == ir::Op::kLAnd || op == ir::Op::kLOr || op == ir::Op::kLNe ? Type::kBool : Type::kI32;
  if (st.width == 32 || t == Type::kBool) return {emit_subgroup(c, k, op, t, v[0], ir::kNoReg, cluster)};
  if (st.is_float) return {emit_subgroup(c, k, op, t, v[0], ir::kNoReg, cluster, kSubgroupHalf)};
  const bool is_signed = op == ir::Op::kSMin || op == ir::Op::kSMax;
  Reg x = is_signed ? sign_extend_from(c, v[0], st.width) : v[0];
  Reg r = emit_subgroup(c, k, op, Type::kI32, x, ir::kNoReg, cluster);
  if (is_signed) {
    const uint32_t max = (1u << (st.width - 1)) - 1, min = ~max;
    r = op == ir::Op::kSMin ? c.emit(ir::Op::kSMin, Type::kI32, r, c.konst(Type::kI32, max))
                            : c.emit(ir::Op::kSMax, Type::kI32, r, c.konst(Type::kI32, min));
  }
  return {zero_extend_to(c, r, st.width)};
}

// Word 0 of the mask `which` (SubgroupEq/Ge/Gt/Le/LtMask) for this lane.
Reg lane_mask(Ctx& c, spv::BuiltIn which) {
  Reg id = local_id(c);
  auto shl = [&](uint32_t v) { return c.emit(ir::Op::kShl, Type::kI32, c.konst(Type::kI32, v), id); };
  auto low = [&](Reg r) { return c.emit(ir::Op::kBitAnd, Type::kI32, r, c.konst(Type::kI32, kLaneBits)); };
  auto minus1 = [&](Reg r) { return c.emit(ir::Op::kISub, Type::kI32, r, c.konst(Type::kI32, 1)); };
  switch (which) {
    case spv::BuiltIn::SubgroupEqMask: return shl(1);
    case spv::BuiltIn::SubgroupGeMask: return low(shl(~0u));
    case spv::BuiltIn::SubgroupGtMask: return low(shl(~1u));
    case spv::BuiltIn::SubgroupLeMask: return minus1(shl(2));
    default: return minus1(shl(1));  // LtMask
  }
}

bool scope_ok(Ctx& c, const spirv::Instruction& in) {
  uint32_t scope = 0;
  if (!c.const_u32(c.m.operand(in, 2), scope) || scope != static_cast<uint32_t>(spv::Scope::Subgroup)) {
    c.unsupported(std::string("group operation with a scope other than Subgroup (") + spirv::opcode_name(in.opcode) + ")");
    return false;
  }
  return true;
}

ir::Op arith_op(Op op) {
  switch (op) {
    case Op::OpGroupNonUniformIAdd: return ir::Op::kIAdd;
    case Op::OpGroupNonUniformFAdd: return ir::Op::kFAdd;
    case Op::OpGroupNonUniformIMul: return ir::Op::kIMul;
    case Op::OpGroupNonUniformFMul: return ir::Op::kFMul;
    case Op::OpGroupNonUniformSMin: return ir::Op::kSMin;
    case Op::OpGroupNonUniformUMin: return ir::Op::kUMin;
    case Op::OpGroupNonUniformFMin: return ir::Op::kFMin;
    case Op::OpGroupNonUniformSMax: return ir::Op::kSMax;
    case Op::OpGroupNonUniformUMax: return ir::Op::kUMax;
    case Op::OpGroupNonUniformFMax: return ir::Op::kFMax;
    case Op::OpGroupNonUniformBitwiseAnd: return ir::Op::kBitAnd;
    case Op::OpGroupNonUniformBitwiseOr: return ir::Op::kBitOr;
    case Op::OpGroupNonUniformBitwiseXor: return ir::Op::kBitXor;
    case Op::OpGroupNonUniformLogicalAnd: return ir::Op::kLAnd;
    case Op::OpGroupNonUniformLogicalOr: return ir::Op::kLOr;
    case Op::OpGroupNonUniformLogicalXor: return ir::Op::kLNe;
    default: return ir::Op::kCount_;
  }
}

// Operations of one value operand (operand 3) and an optional scalar lane
// operand (operand 4), applied per component.
bool lane_kind(Op op, SubgroupKind& k) {
  switch (op) {
    case Op::OpGroupNonUniformBroadcast: k = SubgroupKind::kBroadcast; return true;
    case Op::OpGroupNonUniformBroadcastFirst: k = SubgroupKind::kBroadcastFirst; return true;
    case Op::OpGroupNonUniformShuffle: k = SubgroupKind::kShuffle; return true;
    case Op::OpGroupNonUniformShuffleXor: k = SubgroupKind::kShuffleXor; return true;
    case Op::OpGroupNonUniformShuffleUp: k = SubgroupKind::kShuffleUp; return true;
    case Op::OpGroupNonUniformShuffleDown: k = SubgroupKind::kShuffleDown; return true;
    case Op::OpGroupNonUniformQuadBroadcast: k = SubgroupKind::kQuadBroadcast; return true;
    case Op::OpGroupNonUniformQuadSwap: k = SubgroupKind::kQuadSwap; return true;
    default: return false;
  }
}

void lower_arith(Ctx& c, const spirv::Instruction& in, ir::Op op) {
  const uint32_t group_op = c.m.operand(in, 3);
  SubgroupKind k;
  uint32_t cluster = 0;
  switch (static_cast<spv::GroupOperation>(group_op)) {
    case spv::GroupOperation::Reduce: k = SubgroupKind::kReduce; break;
    case spv::GroupOperation::InclusiveScan: k = SubgroupKind::kInclusiveScan; break;
    case spv::GroupOperation::ExclusiveScan: k = SubgroupKind::kExclusiveScan; break;
    case spv::GroupOperation::ClusteredReduce:
      k = SubgroupKind::kClusteredReduce;
      if (c.m.operand_count(in) < 6 || !c.const_u32(c.m.operand(in, 5), cluster) || cluster == 0 ||
          (cluster & (cluster - 1))) {
        c.fail(StatusCode::kInvalidSpirv, "ClusterSize must be a constant power of two");
        return;
      }
      if (cluster > kSubgroupSize) cluster = kSubgroupSize;
      break;
    default: c.unsupported("group operation " + std::to_string(group_op)); return;
  }
  std::vector<Type> rt = flat_types(c, in.result_type);
  const std::vector<Reg>& v = c.val(c.m.operand(in, 4));
  if (c.failed() || v.size() != rt.size()) return c.fail(StatusCode::kInvalidSpirv, "group operation operand");
  const ScalarOf st = scalar_of(c, in.result_type);
  const size_t words = st.width == 64 ? 2 : 1;
  std::vector<Reg> out;
  for (size_t i = 0; i + words <= v.size(); i += words)
    for (Reg r : arith_component(c, k, op, st, &v[i], cluster)) out.push_back(r);
  c.vals[in.result_id] = std::move(out);
}

// OpGroupNonUniformBallot* on a ballot's uvec4 (operand 3 or 4).
void lower_ballot_read(Ctx& c, const spirv::Instruction& in, Op op) {
  const std::vector<Reg>& v = c.val(c.m.operand(in, op == Op::OpGroupNonUniformBallotBitCount ? 4 : 3));
  if (c.failed() || v.size() != 4) return c.fail(StatusCode::kInvalidSpirv, "ballot operand is not a uvec4");
  auto k = [&](uint32_t x) { return c.konst(Type::kI32, x); };
  const Reg low = c.emit(ir::Op::kBitAnd, Type::kI32, v[0], k(kLaneBits));
  Reg r = ir::kNoReg;
  switch (op) {
    case Op::OpGroupNonUniformInverseBallot: {
      Reg bit = c.emit(ir::Op::kBitAnd, Type::kI32, c.emit(ir::Op::kShrL, Type::kI32, v[0], local_id(c)), k(1));
      r = c.emit(ir::Op::kINe, Type::kBool, bit, k(0));
      break;
    }
    case Op::OpGroupNonUniformBallotBitExtract: {
      const Reg index = c.scalar(c.m.operand(in, 4));
      const Reg word_index = c.emit(ir::Op::kShrL, Type::kI32, index, k(5));
      Reg word = v[0];
      for (uint32_t w = 1; w < 4; ++w)
        word = c.emit(ir::Op::kSelect, Type::kI32, c.emit(ir::Op::kIEq, Type::kBool, word_index, k(w)), v[w], word);
      Reg shifted = c.emit(ir::Op::kShrL, Type::kI32, word, c.emit(ir::Op::kBitAnd, Type::kI32, index, k(31)));
      r = c.emit(ir::Op::kINe, Type::kBool, c.emit(ir::Op::kBitAnd, Type::kI32, shifted, k(1)), k(0));
      break;
    }
    case Op::OpGroupNonUniformBallotBitCount: {
      const auto go = static_cast<spv::GroupOperation>(c.m.operand(in, 3));
      Reg bits = low;
      if (go == spv::GroupOperation::InclusiveScan)
        bits = c.emit(ir::Op::kBitAnd, Type::kI32, v[0], lane_mask(c, spv::BuiltIn::SubgroupLeMask));
      else if (go == spv::GroupOperation::ExclusiveScan)
        bits = c.emit(ir::Op::kBitAnd, Type::kI32, v[0], lane_mask(c, spv::BuiltIn::SubgroupLtMask));
      else if (go != spv::GroupOperation::Reduce)
        return c.unsupported("ballot bit count group operation " + std::to_string(uint32_t(go)));
      r = c.emit(ir::Op::kBitCount, Type::kI32, bits);
      break;
    }
    case Op::OpGroupNonUniformBallotFindLSB: r = c.emit(ir::Op::kFindILsb, Type::kI32, low); break;
    default: r = c.emit(ir::Op::kFindUMsb, Type::kI32, low); break;  // FindMSB
  }
  c.vals[in.result_id] = {r};
}

}  // namespace

int32_t derived_builtin(int32_t spv_builtin) {
  switch (static_cast<spv::BuiltIn>(spv_builtin)) {
    case spv::BuiltIn::SubgroupSize: case spv::BuiltIn::NumSubgroups: case spv::BuiltIn::SubgroupId:
    case spv::BuiltIn::SubgroupEqMask: case spv::BuiltIn::SubgroupGeMask: case spv::BuiltIn::SubgroupGtMask:
    case spv::BuiltIn::SubgroupLeMask: case spv::BuiltIn::SubgroupLtMask:
      return kDerivedBuiltin + spv_builtin;
    default: return -1;
  }
}

Reg load_derived_builtin(Ctx& c, int32_t code, uint32_t component) {
  const auto b = static_cast<spv::BuiltIn>(code - kDerivedBuiltin);
  switch (b) {
    case spv::BuiltIn::SubgroupSize: return c.konst(Type::kI32, kSubgroupSize);
    case spv::BuiltIn::NumSubgroups: {
      const uint64_t n = uint64_t(c.p.local_size[0]) * c.p.local_size[1] * c.p.local_size[2];
      return c.konst(Type::kI32, static_cast<uint32_t>((n + kSubgroupSize - 1) / kSubgroupSize));
    }
    case spv::BuiltIn::SubgroupId: {
      // SIMD groups hold whole subgroups in invocation order.
      ir::Inst in;
      in.op = ir::Op::kBuiltin;
      in.imm = static_cast<uint32_t>(ir::Builtin::kLocalInvocationIndex);
      in.dst = c.p.new_reg(Type::kI32);
      c.emit_inst(in);
      return c.emit(ir::Op::kShrL, Type::kI32, in.dst, c.konst(Type::kI32, 3));
    }
    default: return component == 0 ? lane_mask(c, b) : c.konst(Type::kI32, 0);
  }
}

bool lower_subgroup_inst(Ctx& c, const spirv::Instruction& in) {
  const auto op = static_cast<Op>(in.opcode);
  if (op < Op::OpGroupNonUniformElect || op > Op::OpGroupNonUniformQuadSwap) {
    if (op == Op::OpGroupNonUniformRotateKHR || op == Op::OpGroupNonUniformPartitionNV) {
      c.unsupported(std::string("instruction ") + spirv::opcode_name(in.opcode));
      return true;
    }
    return false;
  }
  if (!scope_ok(c, in)) return true;
  std::vector<Type> rt = flat_types(c, in.result_type);
  SubgroupKind k;
  if (const ir::Op a = arith_op(op); a != ir::Op::kCount_) {
    lower_arith(c, in, a);
  } else if (lane_kind(op, k)) {
    const std::vector<Reg>& v = c.val(c.m.operand(in, 3));
    const bool has_lane = c.m.operand_count(in) > 4;
    const Reg lane = has_lane ? c.scalar(c.m.operand(in, 4)) : ir::kNoReg;
    if (c.failed() || v.size() != rt.size()) return c.fail(StatusCode::kInvalidSpirv, "group operation operand"), true;
    std::vector<Reg> out;
    for (size_t i = 0; i < v.size(); ++i) out.push_back(emit_subgroup(c, k, ir::Op::kCopy, rt[i], v[i], lane));
    c.vals[in.result_id] = std::move(out);
  } else {
    switch (op) {
      case Op::OpGroupNonUniformElect:
        c.vals[in.result_id] = {emit_subgroup(c, SubgroupKind::kElect, ir::Op::kCopy, Type::kBool, ir::kNoReg)};
        break;
      case Op::OpGroupNonUniformAll: case Op::OpGroupNonUniformAny: {
        const SubgroupKind vk = op == Op::OpGroupNonUniformAll ? SubgroupKind::kAll : SubgroupKind::kAny;
        c.vals[in.result_id] = {emit_subgroup(c, vk, ir::Op::kCopy, Type::kBool, c.scalar(c.m.operand(in, 3)))};
        break;
      }
      case Op::OpGroupNonUniformAllEqual: {
        const uint32_t value = c.m.operand(in, 3);
        const std::vector<Reg>& v = c.val(value);
        const spirv::Instruction* def = c.m.def_of(value);
        const ScalarOf st = def ? scalar_of(c, def->result_type) : ScalarOf{};
        const bool wide = st.width == 64;
        Reg r = ir::kNoReg;
        for (size_t i = 0; i + (wide ? 2 : 1) <= v.size(); i += wide ? 2 : 1) {
          const ir::Op eq = st.is_float ? ir::Op::kFOrdEq : ir::Op::kIEq;
          Reg e = wide ? emit_subgroup(c, SubgroupKind::kAllEqual, eq, Type::kBool, v[i], v[i + 1], 0, kSubgroupWide)
                       : emit_subgroup(c, SubgroupKind::kAllEqual, eq, Type::kBool, v[i]);
          r = r == ir::kNoReg ? e : c.emit(ir::Op::kLAnd, Type::kBool, r, e);
        }
        if (r == ir::kNoReg) return c.fail(StatusCode::kInvalidSpirv, "group operation operand"), true;
        c.vals[in.result_id] = {r};
        break;
      }
      case Op::OpGroupNonUniformBallot: {
        const Reg z = c.konst(Type::kI32, 0);
        Reg w = emit_subgroup(c, SubgroupKind::kBallot, ir::Op::kCopy, Type::kI32, c.scalar(c.m.operand(in, 3)));
        c.vals[in.result_id] = {w, z, z, z};
        break;
      }
      case Op::OpGroupNonUniformInverseBallot: case Op::OpGroupNonUniformBallotBitExtract:
      case Op::OpGroupNonUniformBallotBitCount: case Op::OpGroupNonUniformBallotFindLSB:
      case Op::OpGroupNonUniformBallotFindMSB:
        lower_ballot_read(c, in, op);
        break;
      default: c.unsupported(std::string("instruction ") + spirv::opcode_name(in.opcode)); break;
    }
  }
  return true;
}

}  // namespace mosaic::lower
