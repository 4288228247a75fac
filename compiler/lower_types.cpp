// Lowering of types, decorations and constants; type layouts.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/glsl_math.h"
#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;

Reg Ctx::konst(ir::Type t, uint32_t bits) {
  uint64_t key = (uint64_t(static_cast<uint8_t>(t)) << 32) | bits;
  auto it = const_cache.find(key);
  if (it != const_cache.end()) return it->second;
  Reg r = p.new_reg(t);
  p.regs[r].is_const = true;
  p.regs[r].uniform = true;
  p.regs[r].value = bits;
  const_cache.emplace(key, r);
  return r;
}

Reg Ctx::emit(ir::Op op, ir::Type t, Reg a, Reg b, Reg cc, Reg d) {
  ir::Inst in;
  in.op = op;
  in.type = t;
  in.dst = p.new_reg(t);
  in.src[0] = a;
  in.src[1] = b;
  in.src[2] = cc;
  in.src[3] = d;
  emit_inst(in);
  return in.dst;
}

void Ctx::emit_inst(const ir::Inst& in) {
  p.insts.push_back(in);
  region().push_back(ir::Stmt{static_cast<uint32_t>(p.insts.size() - 1), 0});
}

uint32_t Ctx::new_node(ir::NodeKind k, size_t nregions) {
  ir::Node n;
  n.kind = k;
  n.regions.resize(nregions);
  p.nodes.push_back(std::move(n));
  uint32_t idx = static_cast<uint32_t>(p.nodes.size() - 1);
  region().push_back(ir::Stmt{idx, 1});
  return idx;
}

const std::vector<Reg>& Ctx::val(uint32_t id) {
  static const std::vector<Reg> empty;
  if (id < vals.size() && !vals[id].empty()) return vals[id];
  const TypeInfo& t = type(id);
  (void)t;
  fail(StatusCode::kUnsupported, "value %" + std::to_string(id) + " is not lowered (unsupported producer)");
  return empty;
}

bool Ctx::const_u32(uint32_t id, uint32_t& out) const {
  const spirv::Instruction* d = m.def_of(id);
  if (!d || d->opcode != static_cast<uint16_t>(Op::OpConstant) || m.operand_count(*d) < 3) return false;
  out = m.operand(*d, 2);
  return true;
}

void collect_decorations(Ctx& c) {
  for (const spirv::Instruction& in : c.m.insts) {
    auto op = static_cast<Op>(in.opcode);
    if (op == Op::OpDecorate) {
      uint32_t target = c.m.operand(in, 0);
      auto deco = static_cast<spv::Decoration>(c.m.operand(in, 1));
      uint32_t arg = c.m.operand_count(in) > 2 ? c.m.operand(in, 2) : 0;
      if (target >= c.types.size()) continue;
      switch (deco) {
        case spv::Decoration::BuiltIn: c.builtin_of[target] = static_cast<int32_t>(arg); break;
        case spv::Decoration::DescriptorSet: c.set_of[target] = arg; break;
        case spv::Decoration::Binding: c.binding_of[target] = arg; break;
        case spv::Decoration::SpecId: c.spec_id_of[target] = arg; break;
        case spv::Decoration::Location: c.location_of[target] = arg; break;
        case spv::Decoration::Component: c.component_of[target] = arg; break;
        case spv::Decoration::Index: c.index_of[target] = arg; break;
        case spv::Decoration::Flat: c.interp_of[target] |= 1; break;
        case spv::Decoration::Patch: c.patch_of[target] = true; break;
        case spv::Decoration::NoPerspective: c.interp_of[target] |= 2; break;
        case spv::Decoration::Centroid: c.interp_of[target] |= 4; break;
        case spv::Decoration::Sample: c.interp_of[target] |= 8; break;
        case spv::Decoration::ArrayStride: c.types[target].array_stride = arg; break;
        case spv::Decoration::Block: c.types[target].block = true; break;
        case spv::Decoration::BufferBlock: c.types[target].buffer_block = true; break;
        default: break;
      }
    } else if (op == Op::OpMemberDecorate) {
      uint32_t target = c.m.operand(in, 0);
      uint32_t member = c.m.operand(in, 1);
      auto deco = static_cast<spv::Decoration>(c.m.operand(in, 2));
      uint32_t arg = c.m.operand_count(in) > 3 ? c.m.operand(in, 3) : 0;
      if (target >= c.types.size() || member > 65535) continue;
      TypeInfo& t = c.types[target];
      if (t.member_offset.size() <= member) {
        t.member_offset.resize(member + 1, 0);
        t.member_matrix_stride.resize(member + 1, 0);
        t.member_row_major.resize(member + 1, 0);
        t.member_builtin.resize(member + 1, -1);
      }
      switch (deco) {
        case spv::Decoration::Offset: t.member_offset[member] = arg; break;
        case spv::Decoration::MatrixStride: t.member_matrix_stride[member] = arg; break;
        case spv::Decoration::RowMajor: t.member_row_major[member] = 1; break;
        case spv::Decoration::BuiltIn: t.member_builtin[member] = static_cast<int32_t>(arg); break;
        default: break;
      }
    }
  }
}

bool is_physical_pointer(const Ctx& c, uint32_t type) {
  const TypeInfo& t = c.type(type);
  return t.op == static_cast<uint16_t>(Op::OpTypePointer) &&
         t.storage == static_cast<uint32_t>(spv::StorageClass::PhysicalStorageBuffer);
}
bool is_wide(const Ctx& c, uint32_t type) {
  const TypeInfo& t = c.type(type);
  return ((t.op == static_cast<uint16_t>(Op::OpTypeInt) || t.op == static_cast<uint16_t>(Op::OpTypeFloat)) && t.width == 64) ||
         is_physical_pointer(c, type);
}
bool has_wide(const Ctx& c, uint32_t type) {
  const TypeInfo& t = c.type(type);
  return is_wide(c, type) || (t.op == static_cast<uint16_t>(Op::OpTypeVector) && is_wide(c, t.elem));
}

void lower_type(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  if (op == Op::OpTypeForwardPointer) {
    // Structs may hold the pointer before its OpTypePointer (buffer_reference
    // lists): what its size and layout need is known now.
    uint32_t id = c.m.operand(in, 0);
    if (id >= c.types.size()) return;
    c.types[id].op = static_cast<uint16_t>(Op::OpTypePointer);
    c.types[id].storage = c.m.operand(in, 1);
    c.types[id].components = is_physical_pointer(c, id) ? 2 : 0;
    return;
  }
  TypeInfo& t = c.types[in.result_id];
  t.op = in.opcode;
  auto operand = [&](uint32_t i) { return c.m.operand(in, i); };
  switch (op) {
    case Op::OpTypeVoid: break;
    case Op::OpTypeBool: t.scalar = ir::Type::kBool; t.components = 1; break;
    case Op::OpTypeInt:
      t.width = operand(1);
      t.is_signed = operand(2) != 0;
      t.scalar = ir::Type::kI32;
      t.components = t.width == 64 ? 2 : 1;
      break;
    case Op::OpTypeFloat:  // a double's two words are bits, not floats (lower_float64.cpp)
      t.width = operand(1);
      t.scalar = t.width == 64 ? ir::Type::kI32 : ir::Type::kF32;
      t.components = t.width == 64 ? 2 : 1;
      break;
    case Op::OpTypeVector:
    case Op::OpTypeMatrix: {
      t.elem = operand(1);
      t.count = operand(2);
      t.components = c.type(t.elem).components * t.count;
      t.scalar = c.type(t.elem).scalar;
      break;
    }
    case Op::OpTypeArray: {
      t.elem = operand(1);
      uint32_t n = 0;
      if (!c.const_u32(operand(2), n)) { c.unsupported("array length that is not a 32-bit constant"); return; }
      t.count = n;
      uint64_t comps = uint64_t(c.type(t.elem).components) * n;
      t.components = comps > (1u << 20) ? 0 : static_cast<uint32_t>(comps);
      break;
    }
    case Op::OpTypeRuntimeArray: t.elem = operand(1); t.count = 0; t.components = 0; break;
    case Op::OpTypeStruct: {
      uint64_t comps = 0;
      bool sized = true;
      for (uint32_t i = 1; i < c.m.operand_count(in); ++i) {
        t.members.push_back(operand(i));
        uint32_t mc = c.type(operand(i)).components;
        if (!mc) sized = false;
        comps += mc;
      }
      size_t n = t.members.size();
      t.member_offset.resize(n, 0);
      t.member_matrix_stride.resize(n, 0);
      t.member_row_major.resize(n, 0);
      t.member_builtin.resize(n, -1);
      t.components = sized && comps <= (1u << 20) ? static_cast<uint32_t>(comps) : 0;
      break;
    }
    case Op::OpTypePointer:
      t.storage = operand(1);
      t.elem = operand(2);
      if (t.storage == static_cast<uint32_t>(spv::StorageClass::PhysicalStorageBuffer)) t.components = 2;
      break;
    case Op::OpTypeImage:
      t.elem = operand(1);
      t.image_dim = operand(2);
      t.image_depth = operand(3) == 1;
      t.image_arrayed = operand(4) != 0;
      t.image_ms = operand(5) != 0;
      t.image_sampled = operand(6);
      break;
    case Op::OpTypeSampledImage: t.elem = operand(1); break;
    default: break;  // function, image, sampler...: opaque
  }
}

std::vector<ir::Type> flat_types(const Ctx& c, uint32_t type) {
  std::vector<ir::Type> out;
  const TypeInfo& t = c.type(type);
  auto op = static_cast<Op>(t.op);
  if (op == Op::OpTypeBool || op == Op::OpTypeInt || op == Op::OpTypeFloat) {
    out.push_back(t.scalar);
    if (is_wide(c, type)) out.push_back(t.scalar);
  } else if (is_physical_pointer(c, type)) {
    out = {ir::Type::kI32, ir::Type::kI32};
  } else if (op == Op::OpTypeVector || op == Op::OpTypeMatrix || op == Op::OpTypeArray) {
    std::vector<ir::Type> e = flat_types(c, t.elem);
    for (uint32_t i = 0; i < t.count; ++i) out.insert(out.end(), e.begin(), e.end());
  } else if (op == Op::OpTypeStruct) {
    for (uint32_t mt : t.members) {
      std::vector<ir::Type> e = flat_types(c, mt);
      out.insert(out.end(), e.begin(), e.end());
    }
  }
  return out;
}

ir::Type scalar_type(const Ctx& c, uint32_t type) { return c.type(type).scalar; }

Narrow narrow_of(const Ctx& c, uint32_t type) {
  const TypeInfo* t = &c.type(type);
  while (t->op == static_cast<uint16_t>(Op::OpTypeVector) || t->op == static_cast<uint16_t>(Op::OpTypeMatrix)) t = &c.type(t->elem);
  if (t->op == static_cast<uint16_t>(Op::OpTypeInt)) return t->width == 8 ? Narrow::kI8 : t->width == 16 ? Narrow::kI16 : Narrow::kNone;
  if (t->op == static_cast<uint16_t>(Op::OpTypeFloat) && t->width == 16) return Narrow::kF16;
  return Narrow::kNone;
}

std::vector<Narrow> flat_narrow(const Ctx& c, uint32_t type) {
  std::vector<Narrow> out;
  const TypeInfo& t = c.type(type);
  auto op = static_cast<Op>(t.op);
  if (op == Op::OpTypeVector || op == Op::OpTypeMatrix || op == Op::OpTypeArray) {
    std::vector<Narrow> e = flat_narrow(c, t.elem);
    for (uint32_t i = 0; i < t.count; ++i) out.insert(out.end(), e.begin(), e.end());
  } else if (op == Op::OpTypeStruct) {
    for (uint32_t mt : t.members) {
      std::vector<Narrow> e = flat_narrow(c, mt);
      out.insert(out.end(), e.begin(), e.end());
    }
  } else {
    out.assign(flat_types(c, type).size(), narrow_of(c, type));
  }
  return out;
}

uint32_t scalar_bytes(const Ctx& c, uint32_t type) {
  const TypeInfo* t = &c.type(type);
  while (t->op == static_cast<uint16_t>(Op::OpTypeVector) || t->op == static_cast<uint16_t>(Op::OpTypeMatrix)) t = &c.type(t->elem);
  if (t->op == static_cast<uint16_t>(Op::OpTypeInt) || t->op == static_cast<uint16_t>(Op::OpTypeFloat))
    return t->width / 8;
  return 4;
}

uint32_t natural_size(const Ctx& c, uint32_t type) { return c.type(type).components * 4u; }

uint32_t locations(const Ctx& c, uint32_t type) {
  const TypeInfo& t = c.type(type);
  switch (static_cast<Op>(t.op)) {
    case Op::OpTypeMatrix: return t.count * locations(c, t.elem);
    case Op::OpTypeArray: return t.count * locations(c, t.elem);
    case Op::OpTypeStruct: {
      uint32_t n = 0;
      for (uint32_t m : t.members) n += locations(c, m);
      return n;
    }
    case Op::OpTypeVector: return is_wide(c, t.elem) && t.count > 2 ? 2 : 1;  // a dvec3/dvec4 takes two
    default: return 1;
  }
}

uint32_t explicit_size(const Ctx& c, uint32_t type, uint32_t matrix_stride, bool row_major) {
  const TypeInfo& t = c.type(type);
  switch (static_cast<Op>(t.op)) {
    case Op::OpTypeBool:
    case Op::OpTypeInt:
    case Op::OpTypeFloat: return t.width == 64 ? 8 : t.width < 32 ? t.width / 8 : 4;
    case Op::OpTypePointer: return is_physical_pointer(c, type) ? 8 : 0;
    case Op::OpTypeVector: return explicit_size(c, t.elem, 0, false) * t.count;
    case Op::OpTypeMatrix: {
      uint32_t rows = c.type(t.elem).count, bytes = scalar_bytes(c, type);
      if (row_major) return matrix_stride * (rows - 1) + bytes * t.count;
      return matrix_stride * (t.count - 1) + bytes * rows;
    }
    case Op::OpTypeArray: return t.array_stride * t.count;
    case Op::OpTypeRuntimeArray: return 0;
    case Op::OpTypeStruct: {
      uint32_t end = 0;
      for (size_t i = 0; i < t.members.size(); ++i) {
        uint32_t e = t.member_offset[i] +
                     explicit_size(c, t.members[i], t.member_matrix_stride[i], t.member_row_major[i] != 0);
        if (e > end) end = e;
      }
      return end;
    }
    default: return 0;
  }
}

void lower_constant(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  const TypeInfo& t = c.type(in.result_type);
  std::vector<Reg>& out = c.vals[in.result_id];
  switch (op) {
    case Op::OpConstantTrue:
    case Op::OpSpecConstantTrue: out = {c.konst(ir::Type::kBool, 1)}; break;
    case Op::OpConstantFalse:
    case Op::OpSpecConstantFalse: out = {c.konst(ir::Type::kBool, 0)}; break;
    case Op::OpConstant:
    case Op::OpSpecConstant:
      if (t.width == 64 && c.m.operand_count(in) > 3) {  // int64 or double
        out = {c.konst(t.scalar, c.m.operand(in, 2)), c.konst(t.scalar, c.m.operand(in, 3))};  // low word first
        break;
      }
      if (t.width == 16 && t.op == static_cast<uint16_t>(Op::OpTypeFloat)) {  // held as the float32 of the half
        out = {c.konst(t.scalar, math::as_bits(math::half_to_float(static_cast<uint16_t>(c.m.operand(in, 2)))))};
        break;
      }
      if (t.width == 8 || t.width == 16) {  // signed literals come sign-extended: keep the zero-extended form
        out = {c.konst(t.scalar, c.m.operand(in, 2) & ((1u << t.width) - 1))};
        break;
      }
      if (t.width != 32) { c.unsupported("non-32-bit constant"); return; }
      out = {c.konst(t.scalar, c.m.operand(in, 2))};
      break;
    case Op::OpConstantComposite:
    case Op::OpSpecConstantComposite:
      for (uint32_t i = 2; i < c.m.operand_count(in); ++i) {
        const std::vector<Reg>& e = c.val(c.m.operand(in, i));
        out.insert(out.end(), e.begin(), e.end());
      }
      break;
    case Op::OpConstantNull:
    case Op::OpUndef:
      for (ir::Type ft : flat_types(c, in.result_type)) out.push_back(c.konst(ft, 0));
      break;
    default: c.unsupported(std::string("constant instruction ") + std::to_string(in.opcode)); return;
  }
  for (const auto& [id, b] : c.builtin_of)
    if (id == in.result_id && b == static_cast<int32_t>(spv::BuiltIn::WorkgroupSize) && out.size() == 3)
      for (int i = 0; i < 3; ++i) c.p.local_size[i] = c.p.regs[out[i]].value;
}

}  // namespace mosaic::lower
