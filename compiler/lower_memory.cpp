// Lowering of variables and memory access: access chains become byte-offset
// arithmetic from the layout decorations, composite loads/stores are split
// into scalar Load/Store instructions.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

namespace {

int32_t map_builtin(int32_t spv_builtin) {
  switch (static_cast<spv::BuiltIn>(spv_builtin)) {
    case spv::BuiltIn::GlobalInvocationId: return static_cast<int32_t>(ir::Builtin::kGlobalInvocationId);
    case spv::BuiltIn::LocalInvocationId: return static_cast<int32_t>(ir::Builtin::kLocalInvocationId);
    case spv::BuiltIn::LocalInvocationIndex: return static_cast<int32_t>(ir::Builtin::kLocalInvocationIndex);
    case spv::BuiltIn::WorkgroupId: return static_cast<int32_t>(ir::Builtin::kWorkgroupId);
    case spv::BuiltIn::NumWorkgroups: return static_cast<int32_t>(ir::Builtin::kNumWorkgroups);
    case spv::BuiltIn::WorkgroupSize: return static_cast<int32_t>(ir::Builtin::kWorkgroupSize);
    case spv::BuiltIn::SubgroupLocalInvocationId: return static_cast<int32_t>(ir::Builtin::kSubgroupLocalInvocationId);
    case spv::BuiltIn::VertexIndex: return static_cast<int32_t>(ir::Builtin::kVertexIndex);
    case spv::BuiltIn::InstanceIndex: return static_cast<int32_t>(ir::Builtin::kInstanceIndex);
    case spv::BuiltIn::FragCoord: return static_cast<int32_t>(ir::Builtin::kFragCoord);
    case spv::BuiltIn::FrontFacing: return static_cast<int32_t>(ir::Builtin::kFrontFacing);
    case spv::BuiltIn::HelperInvocation: return static_cast<int32_t>(ir::Builtin::kHelperInvocation);
    case spv::BuiltIn::BaseVertex: return static_cast<int32_t>(ir::Builtin::kBaseVertex);
    case spv::BuiltIn::BaseInstance: return static_cast<int32_t>(ir::Builtin::kBaseInstance);
    case spv::BuiltIn::DrawIndex: return static_cast<int32_t>(ir::Builtin::kDrawIndex);
    case spv::BuiltIn::ViewIndex: return static_cast<int32_t>(ir::Builtin::kViewIndex);
    case spv::BuiltIn::InvocationId: return static_cast<int32_t>(ir::Builtin::kInvocationId);
    case spv::BuiltIn::TessCoord: return static_cast<int32_t>(ir::Builtin::kTessCoord);
    case spv::BuiltIn::PatchVertices: return static_cast<int32_t>(ir::Builtin::kPatchVertices);
    default: return derived_builtin(spv_builtin);
  }
}

uint32_t align4(uint32_t v) { return (v + 3u) & ~3u; }

// Built-in outputs live in abi output slots; -1 when Mosaic has no slot for it.
int32_t output_slot(int32_t spv_builtin) {
  switch (static_cast<spv::BuiltIn>(spv_builtin)) {
    case spv::BuiltIn::Position: return abi::kSlotPosition;
    case spv::BuiltIn::PointSize: return abi::kSlotPointSize;
    case spv::BuiltIn::FragDepth: return abi::kSlotFragDepth;
    case spv::BuiltIn::ClipDistance: return abi::kSlotClipDistance;
    case spv::BuiltIn::PrimitiveId: return abi::kSlotPrimitiveId;
    case spv::BuiltIn::CullDistance: return abi::kSlotCullDistance;
    case spv::BuiltIn::Layer: return abi::kSlotLayer;
    case spv::BuiltIn::ViewportIndex: return abi::kSlotViewportIndex;
    default: return -1;
  }
}
uint32_t output_bit(int32_t slot) {
  return slot == int32_t(abi::kSlotPosition) ? 1u : slot == int32_t(abi::kSlotPointSize) ? 2u
       : slot == int32_t(abi::kSlotFragDepth) ? 4u : slot == int32_t(abi::kSlotCullDistance) ? 32u
       : slot == int32_t(abi::kSlotPrimitiveId) ? 64u : slot == int32_t(abi::kSlotLayer) ? 128u
       : slot == int32_t(abi::kSlotViewportIndex) ? 256u : 8u;
}

// Byte size of `type` in the layout `p` uses when it is not explicit.
uint32_t implicit_size(const Ctx& c, const Ptr& p, uint32_t type) {
  return p.interface_layout ? 16u * locations(c, type) : natural_size(c, type);
}

// Selects member k of a built-in block (gl_PerVertex): an input built-in or an
// output slot; a geometry stage's gl_in[] reads the previous stage's output slots.
void builtin_member(Ctx& c, Ptr& p, const TypeInfo& t, uint32_t k) {
  p.builtin_members = 0;
  p.type = t.members[k];
  if (p.space == ir::Space::kInput) {
    int32_t slot = output_slot(t.member_builtin[k]);
    if (slot < 0 || slot == int32_t(abi::kSlotPrimitiveId) || slot == int32_t(abi::kSlotLayer) ||
        slot == int32_t(abi::kSlotViewportIndex)) {
      p.space = ir::Space::kNone;
      return;
    }
    p.imm += static_cast<uint32_t>(slot) * 4u;
  } else if (p.space == ir::Space::kOutput) {
    int32_t slot = output_slot(t.member_builtin[k]);
    if (slot < 0) { p.space = ir::Space::kNone; return; }  // e.g. PrimitiveShadingRate: rejected if written
    p.imm = static_cast<uint32_t>(slot) * 4u;
    c.p.builtin_outputs |= output_bit(slot);
  } else if (p.space == ir::Space::kWorkgroup) {  // tessellation: a vertex's slots in the patch memory
    int32_t slot = output_slot(t.member_builtin[k]);
    if (slot < 0 || slot == int32_t(abi::kSlotPrimitiveId)) { p.space = ir::Space::kNone; return; }
    p.imm += static_cast<uint32_t>(slot) * 4u;
  } else {
    p.builtin = map_builtin(t.member_builtin[k]);
  }
}

// A PhysicalStorageBuffer pointer held as a value (loaded, converted from an
// integer, a phi or a select): its two address words are the base.
Ptr physical_ptr(Ctx& c, uint32_t pointer_type, const std::vector<Reg>& v) {
  Ptr p;
  p.space = ir::Space::kPhysical;
  p.type = c.type(pointer_type).elem;
  p.explicit_layout = true;
  p.phys_lo = v.size() > 0 ? v[0] : c.konst(Type::kI32, 0);
  p.phys_hi = v.size() > 1 ? v[1] : c.konst(Type::kI32, 0);
  return p;
}

// The pointer's address with its dynamic offset added (static imm stays apart).
Ptr fold_physical(Ctx& c, const Ptr& p) {
  if (p.space != ir::Space::kPhysical || p.offset == ir::kNoReg) return p;
  Ptr q = p;
  add64_signed32(c, p.phys_lo, p.phys_hi, p.offset, q.phys_lo, q.phys_hi);
  q.offset = ir::kNoReg;
  return q;
}

// Address words of a physical pointer (as stored or converted to an integer).
std::vector<Reg> physical_value(Ctx& c, const Ptr& p) {
  Ptr q = fold_physical(c, p);
  if (q.imm == 0) return {q.phys_lo, q.phys_hi};
  Reg lo, hi;
  add64_signed32(c, q.phys_lo, q.phys_hi, c.konst(Type::kI32, q.imm), lo, hi);
  return {lo, hi};
}

Ptr ptr_of(Ctx& c, uint32_t id) {
  auto it = c.ptrs.find(id);
  if (it == c.ptrs.end()) {
    const spirv::Instruction* d = c.m.def_of(id);
    if (d && is_physical_pointer(c, d->result_type)) {
      const std::vector<Reg>& v = c.val(id);
      return physical_ptr(c, d->result_type, v);
    }
    c.unsupported("pointer %" + std::to_string(id) + " without a known root (variable pointers?)");
    return Ptr{};
  }
  return it->second;
}

// dynamic offset += idx * stride
void add_dynamic(Ctx& c, Ptr& p, Reg idx, uint32_t stride) {
  const ir::RegInfo& ri = c.p.regs[idx];
  if (ri.is_const) {
    p.imm += ri.value * stride;
    return;
  }
  Reg scaled = stride == 1 ? idx : c.emit(ir::Op::kIMul, Type::kI32, idx, c.konst(Type::kI32, stride));
  p.offset = p.offset == ir::kNoReg ? scaled : c.emit(ir::Op::kIAdd, Type::kI32, p.offset, scaled);
}

// Byte stride between the components of a vector the pointer points at.
// vec_stride is 0 unless a row-major matrix's MatrixStride sets it.
uint32_t component_stride(const Ctx& c, const Ptr& p, const TypeInfo& vec) {
  if (p.builtin >= 0) return 4;
  if (p.vec_stride) return p.vec_stride;  // a row-major matrix's column (dmat too)
  if (is_wide(c, vec.elem)) return 8;
  return p.explicit_layout ? scalar_bytes(c, vec.elem) : 4;  // 8/16-bit components are packed in buffers
}

void access_chain(Ctx& c, const spirv::Instruction& in) {
  Ptr p = ptr_of(c, c.m.operand(in, 2));
  if (c.failed()) return;
  uint32_t first = 3;
  if (in.opcode == static_cast<uint16_t>(Op::OpPtrAccessChain)) {
    // The Element operand steps over whole pointees by the pointer type's ArrayStride.
    if (p.space != ir::Space::kPhysical) { c.unsupported("OpPtrAccessChain outside PhysicalStorageBuffer"); return; }
    const spirv::Instruction* base = c.m.def_of(c.m.operand(in, 2));
    uint32_t stride = base ? c.type(base->result_type).array_stride : 0;
    Reg idx = c.scalar(c.m.operand(in, 3));
    if (c.failed()) return;
    add_dynamic(c, p, idx, stride);
    first = 4;
  }
  for (uint32_t i = first; i < c.m.operand_count(in); ++i) {
    uint32_t index_id = c.m.operand(in, i);
    const TypeInfo& t = c.type(p.type);
    auto op = static_cast<Op>(t.op);
    if (p.vertex_array) {  // geometry input: the vertex selects a whole slot table
      Reg v = c.scalar(index_id);
      if (c.failed()) return;
      add_dynamic(c, p, v, abi::kSlotCount * 4);
      p.type = t.elem;
      p.vertex_array = false;
      continue;
    }
    if (p.builtin_members) {  // gl_PerVertex-like block of built-ins
      uint32_t k;
      if (!c.const_u32(index_id, k) || k >= t.member_builtin.size()) { c.unsupported("built-in block index"); return; }
      builtin_member(c, p, t, k);
      continue;
    }
    if (p.builtin >= 0) {
      uint32_t k;
      if (!c.const_u32(index_id, k)) { c.unsupported("dynamic index into a built-in"); return; }
      p.imm += 4 * k;
      p.type = t.elem;
      continue;
    }
    Reg idx = c.scalar(index_id);
    if (c.failed()) return;
    if (p.desc_array) {
      p.desc = idx;
      p.desc_array = false;
      p.type = t.elem;
      continue;
    }
    if (op == Op::OpTypeStruct) {
      uint32_t k = c.p.regs[idx].value;
      if (!c.p.regs[idx].is_const || k >= t.members.size()) { c.fail(StatusCode::kInvalidSpirv, "bad struct index"); return; }
      if (p.explicit_layout) {
        p.imm += t.member_offset[k];
        p.matrix_stride = t.member_matrix_stride[k];
        p.row_major = t.member_row_major[k] != 0;
      } else {
        for (uint32_t j = 0; j < k; ++j) p.imm += implicit_size(c, p, t.members[j]);
        p.matrix_stride = 0;
      }
      p.vec_stride = 0;
      p.type = t.members[k];
    } else if (op == Op::OpTypeArray || op == Op::OpTypeRuntimeArray) {
      uint32_t stride = p.explicit_layout ? t.array_stride : implicit_size(c, p, t.elem);
      add_dynamic(c, p, idx, stride);
      p.type = t.elem;
    } else if (op == Op::OpTypeMatrix) {
      uint32_t mstride = p.explicit_layout ? p.matrix_stride : p.interface_layout ? 16 : natural_size(c, t.elem);
      if (p.explicit_layout && p.row_major) {
        add_dynamic(c, p, idx, scalar_bytes(c, p.type));
        p.vec_stride = mstride;
      } else {
        add_dynamic(c, p, idx, mstride);
        p.vec_stride = 0;
      }
      p.type = t.elem;
    } else if (op == Op::OpTypeVector) {
      add_dynamic(c, p, idx, component_stride(c, p, t));
      p.type = t.elem;
    } else {
      c.fail(StatusCode::kInvalidSpirv, "access chain through a non-composite");
      return;
    }
  }
  if (p.space == ir::Space::kPhysical) {
    // Also a value: it may be stored, converted to an integer, selected or a phi operand.
    p = fold_physical(c, p);
    c.vals[in.result_id] = physical_value(c, p);
  }
  c.ptrs[in.result_id] = p;
}

// Visits every scalar of the pointee in flattened order with its pointer.
template <class Fn>
void for_each_scalar(Ctx& c, const Ptr& p, Fn&& fn) {
  const TypeInfo& t = c.type(p.type);
  auto op = static_cast<Op>(t.op);
  switch (op) {
    case Op::OpTypeBool:
    case Op::OpTypeInt:
    case Op::OpTypeFloat:
    case Op::OpTypePointer:
      if (is_wide(c, p.type)) {  // two words, low first (little endian)
        // Stage inputs/outputs: two components of the location (a dvec3/dvec4 runs into the next one).
        if (p.builtin >= 0) { c.unsupported("64-bit built-in"); return; }
        Ptr hi = p;
        hi.imm += 4;
        fn(p, Type::kI32, Narrow::kNone);
        fn(hi, Type::kI32, Narrow::kNone);
        return;
      }
      if (op == Op::OpTypePointer) { c.unsupported("memory access of a logical pointer"); return; }
      if (t.width == 8 || t.width == 16) {
        // Buffers hold them packed; private and workgroup memory a word per value (natural layout).
        if (p.interface_layout || p.builtin >= 0) { c.unsupported("8/16-bit stage inputs/outputs"); return; }
        fn(p, t.scalar, p.explicit_layout ? narrow_of(c, p.type) : Narrow::kNone);
        return;
      }
      if (t.width != 32) { c.unsupported("memory access of a non-32-bit scalar"); return; }
      fn(p, t.scalar, Narrow::kNone);
      return;
    case Op::OpTypeVector:
      for (uint32_t i = 0; i < t.count; ++i) {
        Ptr e = p;
        e.imm += i * component_stride(c, p, t);
        e.type = t.elem;
        for_each_scalar(c, e, fn);
      }
      return;
    case Op::OpTypeMatrix: {
      uint32_t ms = p.explicit_layout ? p.matrix_stride : p.interface_layout ? 16 : natural_size(c, t.elem);
      for (uint32_t col = 0; col < t.count; ++col) {
        Ptr e = p;
        e.type = t.elem;
        if (p.explicit_layout && p.row_major) { e.imm += scalar_bytes(c, p.type) * col; e.vec_stride = ms; }
        else { e.imm += ms * col; e.vec_stride = 0; }
        for_each_scalar(c, e, fn);
      }
      return;
    }
    case Op::OpTypeArray: {
      uint32_t stride = p.vertex_array ? abi::kSlotCount * 4 : p.explicit_layout ? t.array_stride : implicit_size(c, p, t.elem);
      for (uint32_t i = 0; i < t.count && !c.failed(); ++i) {
        Ptr e = p;
        e.imm += i * stride;
        e.type = t.elem;
        e.vertex_array = false;
        for_each_scalar(c, e, fn);
      }
      return;
    }
    case Op::OpTypeStruct:
      for (size_t k = 0; k < t.members.size() && !c.failed(); ++k) {
        Ptr e = p;
        e.type = t.members[k];
        e.vec_stride = 0;
        if (p.builtin_members) {
          builtin_member(c, e, t, static_cast<uint32_t>(k));
        } else if (p.explicit_layout) {
          e.imm += t.member_offset[k];
          e.matrix_stride = t.member_matrix_stride[k];
          e.row_major = t.member_row_major[k] != 0;
        } else {
          for (size_t j = 0; j < k; ++j) e.imm += implicit_size(c, p, t.members[j]);
        }
        for_each_scalar(c, e, fn);
      }
      return;
    default: c.unsupported("memory access of an opaque or runtime-sized type"); return;
  }
}

// `p` must be folded (fold_physical) when it is physical.
ir::Inst mem_inst(ir::Op op, const Ptr& p, Type t) {
  ir::Inst in;
  in.op = op;
  in.type = t;
  in.space = p.space;
  in.imm = p.slot;
  in.imm2 = p.imm;
  in.src[0] = p.space == ir::Space::kPhysical ? p.phys_lo : p.offset;
  in.src[1] = p.space == ir::Space::kPhysical ? p.phys_hi : p.desc;
  return in;
}

void load(Ctx& c, uint32_t result, const Ptr& pointer) {
  const Ptr p = fold_physical(c, pointer);
  std::vector<Reg> out;
  for_each_scalar(c, p, [&](const Ptr& e, Type t, Narrow n) {
    if (e.builtin >= kDerivedBuiltin) {
      out.push_back(load_derived_builtin(c, e.builtin, e.imm / 4));
      return;
    }
    if (e.builtin >= 0) {
      ir::Inst in;
      in.op = ir::Op::kBuiltin;
      in.type = t;
      in.imm = static_cast<uint32_t>(e.builtin);
      in.imm2 = e.imm / 4;
      in.dst = c.p.new_reg(t);
      c.emit_inst(in);
      out.push_back(in.dst);
      return;
    }
    if (e.builtin_members || e.space == ir::Space::kNone) { c.unsupported("load from this storage class"); return; }
    if (n != Narrow::kNone) {
      ir::Inst in = mem_inst(n == Narrow::kI8 ? ir::Op::kLoad8 : ir::Op::kLoad16, e, Type::kI32);
      in.dst = c.p.new_reg(Type::kI32);
      c.emit_inst(in);
      // A half's bits become the float32 register form (exact).
      out.push_back(n == Narrow::kF16 ? c.emit(ir::Op::kUnpackHalf2x16, Type::kF32, in.dst, c.konst(Type::kI32, 0)) : in.dst);
      return;
    }
    ir::Inst in = mem_inst(ir::Op::kLoad, e, t);
    in.dst = c.p.new_reg(t);
    c.emit_inst(in);
    out.push_back(in.dst);
  });
  c.vals[result] = std::move(out);
}

}  // namespace

void store_ptr(Ctx& c, const Ptr& pointer, const std::vector<Reg>& v) {
  const Ptr p = fold_physical(c, pointer);
  if (p.space == ir::Space::kPhysical) c.p.has_side_effects = true;
  size_t i = 0;
  for_each_scalar(c, p, [&](const Ptr& e, Type t, Narrow n) {
    if (e.space == ir::Space::kNone || e.builtin >= 0) { c.unsupported("store to this storage class"); return; }
    if (i >= v.size()) { c.fail(StatusCode::kInvalidSpirv, "store of a mismatched value"); return; }
    ir::Op sop = n == Narrow::kNone ? ir::Op::kStore : n == Narrow::kI8 ? ir::Op::kStore8 : ir::Op::kStore16;
    ir::Inst in = mem_inst(sop, e, n == Narrow::kNone ? t : Type::kI32);
    Reg value = v[i++];
    if (n == Narrow::kF16) value = c.emit(ir::Op::kPackHalf2x16, Type::kI32, value, c.konst(Type::kF32, 0));
    in.src[2] = value;
    c.emit_inst(in);
    if (e.space == ir::Space::kStorageBuffer || e.space == ir::Space::kUniform) {
      c.p.bindings[e.slot].written = true;
      c.p.has_side_effects = true;
    }
  });
}

namespace {

bool is_int64(const Ctx& c, uint32_t type) {
  const TypeInfo& t = c.type(type);
  return t.op == static_cast<uint16_t>(Op::OpTypeInt) && t.width == 64;
}

// A 64-bit atomic: one Atomic64 instruction whose operand and result pairs
// are in Program::atomics64 (compiler/atomic64.h); its imm2 indexes them, so
// the static offset moves into the address registers. `kind` is an Atomic*
// op, or kLoad / kStore for OpAtomicLoad / OpAtomicStore.
void atomic64(Ctx& c, uint32_t result_id, const Ptr& pointer, ir::Op kind, std::vector<Reg> value, std::vector<Reg> cmp) {
  Ptr p = fold_physical(c, pointer);
  if (p.space != ir::Space::kStorageBuffer && p.space != ir::Space::kWorkgroup && p.space != ir::Space::kPhysical) {
    c.unsupported("64-bit atomics in this storage class");
    return;
  }
  Reg zero = c.konst(Type::kI32, 0);
  value.resize(2, zero);
  cmp.resize(2, zero);
  ir::Inst ai = mem_inst(ir::Op::kAtomic64, p, Type::kI32);
  if (p.space == ir::Space::kPhysical) {
    if (p.imm) add64_signed32(c, p.phys_lo, p.phys_hi, c.konst(Type::kI32, p.imm), ai.src[0], ai.src[1]);
  } else {
    Reg imm = c.konst(Type::kI32, p.imm);
    ai.src[0] = p.offset == ir::kNoReg ? imm : p.imm ? c.emit(ir::Op::kIAdd, Type::kI32, p.offset, imm) : p.offset;
    if (ai.src[1] == ir::kNoReg) ai.src[1] = zero;
  }
  ir::Atomic64 w;
  w.op = kind;
  w.value[0] = value[0], w.value[1] = value[1];
  w.cmp[0] = cmp[0], w.cmp[1] = cmp[1];
  if (kind != ir::Op::kStore) {
    w.result[0] = c.p.new_reg(Type::kI32);
    w.result[1] = c.p.new_reg(Type::kI32);
    c.vals[result_id] = {w.result[0], w.result[1]};
  }
  ai.imm2 = static_cast<uint32_t>(c.p.atomics64.size());
  ai.src[2] = value[0];
  ai.src[3] = value[1];
  ai.dst = w.result[0];
  c.p.atomics64.push_back(w);
  c.emit_inst(ai);
  if (kind != ir::Op::kLoad) {
    if (p.space == ir::Space::kStorageBuffer) c.p.bindings[p.slot].written = true;
    c.p.has_side_effects = true;
  }
}

ir::Op atomic_op(Op op) {
  switch (op) {
    case Op::OpAtomicIAdd: case Op::OpAtomicIIncrement: return ir::Op::kAtomicAdd;
    case Op::OpAtomicISub: case Op::OpAtomicIDecrement: return ir::Op::kAtomicSub;
    case Op::OpAtomicSMin: return ir::Op::kAtomicSMin;
    case Op::OpAtomicSMax: return ir::Op::kAtomicSMax;
    case Op::OpAtomicUMin: return ir::Op::kAtomicUMin;
    case Op::OpAtomicUMax: return ir::Op::kAtomicUMax;
    case Op::OpAtomicAnd: return ir::Op::kAtomicAnd;
    case Op::OpAtomicOr: return ir::Op::kAtomicOr;
    case Op::OpAtomicXor: return ir::Op::kAtomicXor;
    case Op::OpAtomicExchange: return ir::Op::kAtomicExchange;
    case Op::OpAtomicCompareExchange: return ir::Op::kAtomicCompareExchange;
    default: return ir::Op::kCount_;
  }
}

}  // namespace

void lower_global_variable(Ctx& c, const spirv::Instruction& in) {
  uint32_t id = in.result_id;
  const TypeInfo& pt = c.type(in.result_type);
  auto sc = static_cast<spv::StorageClass>(pt.storage);
  Ptr p;
  p.type = pt.elem;
  const TypeInfo& t = c.type(p.type);
  auto add_binding = [&](ir::Space space, uint32_t array_size) {
    ir::Binding b;
    b.space = space;
    b.set = c.set_of.count(id) ? c.set_of[id] : 0;
    b.binding = c.binding_of.count(id) ? c.binding_of[id] : 0;
    b.array_size = array_size;
    c.p.bindings.push_back(b);
    return static_cast<uint32_t>(c.p.bindings.size() - 1);
  };
  switch (sc) {
    case spv::StorageClass::StorageBuffer:
    case spv::StorageClass::Uniform: {
      bool array = t.op == static_cast<uint16_t>(Op::OpTypeArray) || t.op == static_cast<uint16_t>(Op::OpTypeRuntimeArray);
      uint32_t block_type = array ? t.elem : p.type;
      ir::Space space = sc == spv::StorageClass::StorageBuffer || c.type(block_type).buffer_block
                            ? ir::Space::kStorageBuffer : ir::Space::kUniform;
      if (!c.type(block_type).block && !c.type(block_type).buffer_block) {
        c.unsupported("uniform/storage variable that is not a Block");
        return;
      }
      p.space = space;
      p.explicit_layout = true;
      p.desc_array = array;
      p.slot = add_binding(space, array ? t.count : 1);
      break;
    }
    case spv::StorageClass::PushConstant:
      p.space = ir::Space::kPushConstant;
      p.explicit_layout = true;
      c.p.push_constant_bytes = explicit_size(c, p.type, 0, false);
      break;
    case spv::StorageClass::Workgroup:
      if (!t.components) { c.unsupported("workgroup variable of unsized type"); return; }
      p.space = ir::Space::kWorkgroup;
      p.imm = c.p.shared_bytes;
      c.p.shared_bytes = align4(c.p.shared_bytes + natural_size(c, p.type));
      // shaderZeroInitializeWorkgroupMemory: the only initializer Vulkan allows
      // is OpConstantNull; the dispatch zeroes the workgroup's memory before it
      // runs (no store here: invocations start at different times).
      if (c.m.operand_count(in) > 3) {
        const spirv::Instruction* init = c.m.def_of(c.m.operand(in, 3));
        if (!init || init->opcode != static_cast<uint16_t>(Op::OpConstantNull)) {
          c.unsupported("workgroup variable initializer other than OpConstantNull");
          return;
        }
        c.p.zero_shared = true;
      }
      break;
    case spv::StorageClass::Private:
      if (!t.components) { c.unsupported("private variable of unsized type"); return; }
      p.space = ir::Space::kPrivate;
      p.imm = c.p.private_bytes;
      c.p.private_bytes += natural_size(c, p.type);
      break;
    case spv::StorageClass::Input:
    case spv::StorageClass::Output: {
      bool out = sc == spv::StorageClass::Output;
      auto b = c.builtin_of.find(id);
      auto loc = c.location_of.find(id);
      const abi::Stage st = c.p.stage;
      const bool tcs = st == abi::Stage::kTessellationControl, tes = st == abi::Stage::kTessellationEvaluation;
      // Tessellation control outputs and evaluation inputs are the patch's
      // memory (abi::kMaxPatchVertices): patch constants first, then the vertices.
      const bool patch_mem = (tcs && out) || (tes && !out);
      const bool patch_const = c.patch_of.count(id) != 0;
      // Geometry and tessellation control inputs other than built-ins such as
      // PrimitiveIdIn / InvocationId are arrays over the input vertices, and so
      // are the patch memory's variables other than the patch constants.
      const bool per_vertex = ((!out && (st == abi::Stage::kGeometry || tcs)) || (patch_mem && !patch_const)) &&
                              b == c.builtin_of.end() && t.op == static_cast<uint16_t>(Op::OpTypeArray);
      const uint32_t vtype = per_vertex ? t.elem : p.type;
      const TypeInfo& vt = c.type(vtype);
      const uint32_t base = patch_mem && per_vertex ? abi::kSlotCount * 4u : 0u;
      p.vertex_array = per_vertex;
      const bool tess_level = b != c.builtin_of.end() && (b->second == int32_t(spv::BuiltIn::TessLevelOuter) ||
                                                          b->second == int32_t(spv::BuiltIn::TessLevelInner));
      if (tess_level) {
        if (!patch_mem) { p.space = ir::Space::kNone; break; }
        p.space = ir::Space::kWorkgroup;
        p.imm = 4u * (b->second == int32_t(spv::BuiltIn::TessLevelOuter) ? abi::kPatchSlotTessLevelOuter
                                                                           : abi::kPatchSlotTessLevelInner);
      } else if (b != c.builtin_of.end()) {
        if (out) {
          int32_t slot = output_slot(b->second);
          if (slot < 0) { p.space = ir::Space::kNone; break; }
          p.space = ir::Space::kOutput;
          p.imm = static_cast<uint32_t>(slot) * 4u;
          c.p.builtin_outputs |= output_bit(slot);
        } else if (b->second == static_cast<int32_t>(spv::BuiltIn::PrimitiveId) &&
                   (st == abi::Stage::kGeometry || tcs || tes)) {
          p.builtin = static_cast<int32_t>(ir::Builtin::kPrimitiveId);  // gl_PrimitiveIDIn (tessellation: the patch)
        } else if ((b->second == static_cast<int32_t>(spv::BuiltIn::PrimitiveId) ||
                    b->second == static_cast<int32_t>(spv::BuiltIn::Layer) ||
                    b->second == static_cast<int32_t>(spv::BuiltIn::ViewportIndex)) &&
                   c.p.stage == abi::Stage::kFragment) {
          // Per-primitive values the rasterizer puts into input slots.
          const bool prim = b->second == static_cast<int32_t>(spv::BuiltIn::PrimitiveId);
          p.space = ir::Space::kInput;
          p.imm = uint32_t(prim ? abi::kSlotPrimitiveId : output_slot(b->second)) * 4u;
          if (prim) c.p.reads_primitive_id = true;
        } else if (b->second == static_cast<int32_t>(spv::BuiltIn::PrimitiveId)) {
          p.space = ir::Space::kNone;  // not an input of the vertex stage
        } else if (b->second == int32_t(spv::BuiltIn::PointCoord)) {
          p.space = ir::Space::kInput;
          p.imm = abi::kSlotPointCoord * 4u;
          c.p.reads_point_coord = true;
        } else {
          p.builtin = map_builtin(b->second);
          if (p.builtin == static_cast<int32_t>(ir::Builtin::kInvocationId) && st != abi::Stage::kGeometry && !tcs)
            p.builtin = -1;
          if (p.builtin < 0) p.space = ir::Space::kNone;  // unknown built-in: rejected at first use
        }
      } else if (vt.op == static_cast<uint16_t>(Op::OpTypeStruct) && !vt.member_builtin.empty() && vt.member_builtin[0] >= 0) {
        p.builtin_members = 1;
        p.space = patch_mem ? ir::Space::kWorkgroup : out ? ir::Space::kOutput : per_vertex ? ir::Space::kInput : ir::Space::kNone;
        p.imm = base;
      } else if (loc != c.location_of.end() && out && c.index_of.count(id) && c.index_of[id] == 1) {
        // Dual-source blending: one second source, at location 0 (maxFragmentDualSrcAttachments = 1).
        uint32_t comp = c.component_of.count(id) ? c.component_of[id] : 0;
        if (loc->second != 0 || locations(c, p.type) > 1) {
          c.unsupported("Index 1 output beyond location 0");
          return;
        }
        p.space = ir::Space::kOutput;
        p.interface_layout = true;
        p.imm = (abi::kSlotSecondColor + comp) * 4;
        c.p.builtin_outputs |= 16;
      } else if (loc != c.location_of.end()) {
        uint32_t comp = c.component_of.count(id) ? c.component_of[id] : 0;
        if (loc->second + locations(c, vtype) > abi::kMaxLocations) { c.unsupported("location beyond 31"); return; }
        p.space = patch_mem ? ir::Space::kWorkgroup : out ? ir::Space::kOutput : ir::Space::kInput;
        p.interface_layout = true;
        p.imm = base + (loc->second * 4 + comp) * 4;
        ir::InterfaceVar v;
        v.location = loc->second;
        v.component = comp;
        v.slots = 4 * locations(c, vtype) - comp;
        v.components = c.type(vtype).components;
        uint8_t f = c.interp_of.count(id) ? c.interp_of[id] : 0;
        v.flat = f & 1;
        v.no_perspective = f & 2;
        v.centroid = f & 4;
        v.sample = f & 8;
        (out ? c.p.outputs : c.p.inputs).push_back(v);
      } else {
        p.space = ir::Space::kNone;
      }
      break;
    }
    case spv::StorageClass::UniformConstant: {
      // Images, samplers and combined image samplers (or arrays of them): a
      // binding whose elements the image instructions name (lower_image.cpp).
      bool array = t.op == static_cast<uint16_t>(Op::OpTypeArray) || t.op == static_cast<uint16_t>(Op::OpTypeRuntimeArray);
      const TypeInfo& e = c.type(array ? t.elem : p.type);
      abi::DescriptorKind kind = abi::DescriptorKind::kSampledImage;
      if (e.op == static_cast<uint16_t>(Op::OpTypeSampler)) kind = abi::DescriptorKind::kSampler;
      else if (e.op == static_cast<uint16_t>(Op::OpTypeSampledImage)) kind = abi::DescriptorKind::kCombinedImageSampler;
      else if (e.op != static_cast<uint16_t>(Op::OpTypeImage)) { p.space = ir::Space::kNone; break; }
      else if (static_cast<spv::Dim>(e.image_dim) == spv::Dim::Buffer)
        kind = e.image_sampled == 2 ? abi::DescriptorKind::kStorageTexelBuffer : abi::DescriptorKind::kUniformTexelBuffer;
      else if (e.image_sampled == 2) kind = abi::DescriptorKind::kStorageImage;
      p.space = ir::Space::kImage;
      p.desc_array = array;
      p.slot = add_binding(ir::Space::kImage, array ? t.count : 1);
      c.p.bindings.back().image_kind = kind;
      break;
    }
    default:
      p.space = ir::Space::kNone;  // Output, images, ...: rejected at first use
      break;
  }
  c.ptrs[id] = p;
}

// Function-scope variable: per-lane private memory; initialiser stored here.
static void function_variable(Ctx& c, const spirv::Instruction& in) {
  Ptr p;
  p.type = c.type(in.result_type).elem;
  if (!c.type(p.type).components) { c.unsupported("function variable of unsized type"); return; }
  p.space = ir::Space::kPrivate;
  p.imm = c.p.private_bytes;
  c.p.private_bytes += natural_size(c, p.type);
  c.ptrs[in.result_id] = p;
  if (c.m.operand_count(in) > 3) store_ptr(c, p, c.val(c.m.operand(in, 3)));
}

bool lower_memory_inst(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  switch (op) {
    case Op::OpVariable: function_variable(c, in); return true;
    case Op::OpAccessChain:
    case Op::OpInBoundsAccessChain:
    case Op::OpPtrAccessChain: access_chain(c, in); return true;
    case Op::OpConvertUToPtr: {
      // bufferDeviceAddress: the address is the host pointer (icd/buffer.cpp).
      std::vector<Reg> v = c.val(c.m.operand(in, 2));
      if (v.size() == 1) v.push_back(c.konst(Type::kI32, 0));
      c.vals[in.result_id] = v;
      return true;
    }
    case Op::OpConvertPtrToU: {
      Ptr p = ptr_of(c, c.m.operand(in, 2));
      if (c.failed()) return true;
      if (p.space != ir::Space::kPhysical) { c.unsupported("OpConvertPtrToU of a logical pointer"); return true; }
      std::vector<Reg> v = physical_value(c, p);
      if (!is_wide(c, in.result_type)) v.resize(1);
      c.vals[in.result_id] = v;
      return true;
    }
    case Op::OpLoad: {
      Ptr p = ptr_of(c, c.m.operand(in, 2));
      if (!c.failed()) load(c, in.result_id, p);
      return true;
    }
    case Op::OpStore: {
      Ptr p = ptr_of(c, c.m.operand(in, 0));
      if (!c.failed()) store_ptr(c, p, c.val(c.m.operand(in, 1)));
      return true;
    }
    case Op::OpCopyMemory: {
      Ptr dst = ptr_of(c, c.m.operand(in, 0));
      Ptr src = ptr_of(c, c.m.operand(in, 1));
      if (c.failed()) return true;
      load(c, in.result_id ? in.result_id : 0, src);
      std::vector<Reg> v = std::move(c.vals[0]);
      store_ptr(c, dst, v);
      return true;
    }
    case Op::OpArrayLength: {
      Ptr p = ptr_of(c, c.m.operand(in, 2));
      if (c.failed()) return true;
      const TypeInfo& st = c.type(p.type);
      uint32_t k = c.m.operand(in, 3);
      if (k >= st.members.size() || !p.explicit_layout) { c.fail(StatusCode::kInvalidSpirv, "OpArrayLength"); return true; }
      ir::Inst li = mem_inst(ir::Op::kArrayLength, p, Type::kI32);
      li.imm2 = p.imm + st.member_offset[k];
      li.src[2] = c.konst(Type::kI32, c.type(st.members[k]).array_stride);
      li.dst = c.p.new_reg(Type::kI32);
      c.emit_inst(li);
      c.vals[in.result_id] = {li.dst};
      return true;
    }
    case Op::OpAtomicLoad: {
      Ptr p = ptr_of(c, c.m.operand(in, 2));
      if (c.failed()) return true;
      if (is_int64(c, p.type)) atomic64(c, in.result_id, p, ir::Op::kLoad, {}, {});  // one 8-byte read: no tearing
      else load(c, in.result_id, p);
      return true;
    }
    case Op::OpAtomicStore: {
      Ptr p = ptr_of(c, c.m.operand(in, 0));
      if (c.failed()) return true;
      if (is_int64(c, p.type)) atomic64(c, 0, p, ir::Op::kStore, c.val(c.m.operand(in, 3)), {});
      else store_ptr(c, p, c.val(c.m.operand(in, 3)));
      return true;
    }
    default: break;
  }
  ir::Op aop = atomic_op(op);
  if (aop == ir::Op::kCount_) return false;
  Ptr p = ptr_of(c, c.m.operand(in, 2));
  if (c.failed()) return true;
  if (is_int64(c, p.type)) {  // shaderBufferInt64Atomics / shaderSharedInt64Atomics
    std::vector<Reg> value, cmp;
    if (op == Op::OpAtomicIIncrement || op == Op::OpAtomicIDecrement) {
      value = {c.konst(Type::kI32, 1), c.konst(Type::kI32, 0)};
    } else if (op == Op::OpAtomicCompareExchange) {
      value = c.val(c.m.operand(in, 6));
      cmp = c.val(c.m.operand(in, 7));
    } else {
      value = c.val(c.m.operand(in, 5));
    }
    atomic64(c, in.result_id, p, aop, value, cmp);
    return true;
  }
  p = fold_physical(c, p);
  if (c.type(p.type).width != 32 || c.type(p.type).op != static_cast<uint16_t>(Op::OpTypeInt)) {
    c.unsupported("atomics on non-32-bit-integer types");
    return true;
  }
  if (p.space != ir::Space::kStorageBuffer && p.space != ir::Space::kWorkgroup && p.space != ir::Space::kPrivate &&
      p.space != ir::Space::kPhysical) {
    c.unsupported("atomics in this storage class");
    return true;
  }
  ir::Inst ai = mem_inst(aop, p, Type::kI32);
  if (op == Op::OpAtomicIIncrement || op == Op::OpAtomicIDecrement) {
    ai.src[2] = c.konst(Type::kI32, 1);
  } else if (op == Op::OpAtomicCompareExchange) {
    ai.src[2] = c.scalar(c.m.operand(in, 6));
    ai.src[3] = c.scalar(c.m.operand(in, 7));
  } else {
    ai.src[2] = c.scalar(c.m.operand(in, 5));
  }
  ai.dst = c.p.new_reg(Type::kI32);
  c.emit_inst(ai);
  if (p.space == ir::Space::kStorageBuffer) c.p.bindings[p.slot].written = true;
  if (p.space != ir::Space::kPrivate) c.p.has_side_effects = true;
  c.vals[in.result_id] = {ai.dst};
  return true;
}

}  // namespace mosaic::lower
