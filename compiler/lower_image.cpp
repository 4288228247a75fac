// Lowering of image instructions to ir::Op::kImage (operands in
// Program::images). Images and samplers are never registers: like pointers,
// each value statically names its descriptor binding, and only the array
// index is dynamic (ImageHandle). Storage images and texel buffers use the
// same instruction (kRead / kWrite / kAtomic); OpImageTexelPointer is only
// ever the pointer operand of an atomic, so it is kept as a TexelPointer and
// folded into that atomic.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

namespace {

constexpr uint32_t kBias = 0x1, kLod = 0x2, kGrad = 0x4, kConstOffset = 0x8, kOffset = 0x10, kConstOffsets = 0x20,
                   kSample = 0x40, kMinLod = 0x80;
// Other bits (NonPrivateTexel, VolatileTexel, SignExtend, ZeroExtend, Nontemporal)
// carry no id and change nothing here; MakeTexelAvailable/Visible are storage-only.

const ImageHandle* handle(Ctx& c, uint32_t id) {
  auto it = c.images.find(id);
  if (it == c.images.end()) {
    c.unsupported("image operand %" + std::to_string(id) + " that is not a loaded descriptor");
    return nullptr;
  }
  return &it->second;
}

// Spatial coordinate count of an image type (cube: the 3D direction).
uint32_t coord_dims(const TypeInfo& t) {
  switch (static_cast<spv::Dim>(t.image_dim)) {
    case spv::Dim::Dim1D: return 1;
    case spv::Dim::Dim2D: return 2;
    case spv::Dim::Dim3D: case spv::Dim::Cube: return 3;
    default: return 0;
  }
}

bool is_buffer(const TypeInfo& t) { return static_cast<spv::Dim>(t.image_dim) == spv::Dim::Buffer; }

// Integer coordinate count of a storage image / texel buffer access: the
// spatial ones plus the layer (cube and cube arrays: x, y, layer-face).
uint32_t texel_coords(const TypeInfo& t) {
  switch (static_cast<spv::Dim>(t.image_dim)) {
    case spv::Dim::Dim1D: return t.image_arrayed ? 2 : 1;
    case spv::Dim::Dim2D: return t.image_arrayed ? 3 : 2;
    case spv::Dim::Dim3D: case spv::Dim::Cube: return 3;
    case spv::Dim::Buffer: return 1;
    default: return 0;
  }
}

ir::ImageInst& new_image_inst(Ctx& c, uint32_t result, uint32_t result_type, ir::ImageOpKind kind, const ImageHandle& h) {
  ir::Inst in;
  in.op = ir::Op::kImage;
  in.imm = static_cast<uint32_t>(c.p.images.size());
  c.emit_inst(in);
  ir::ImageInst& ii = c.p.images.emplace_back();
  ii.kind = kind;
  ii.image_slot = h.image_slot;
  ii.image_index = h.image_index;
  ii.sampler_slot = h.sampler_slot;
  ii.sampler_index = h.sampler_index;
  // All four result words get registers (the callbacks write four); the value
  // takes as many as its type has components.
  std::vector<ir::Type> types = flat_types(c, result_type);
  std::vector<Reg> out;
  for (uint32_t k = 0; k < 4; ++k) {
    ii.result[k] = c.p.new_reg(k < types.size() ? types[k] : Type::kI32);
    if (k < types.size()) out.push_back(ii.result[k]);
  }
  c.vals[result] = std::move(out);
  return ii;
}

// Reads the optional image-operands mask and its ids (starting at operand `i`).
// ConstOffsets is taken by gathers only (SPIR-V allows it nowhere else).
bool image_operands(Ctx& c, const spirv::Instruction& in, uint32_t i, ir::ImageInst& ii, uint32_t dims) {
  if (i >= c.m.operand_count(in)) return true;
  uint32_t mask = c.m.operand(in, i++);
  if ((mask & (kSample | kMinLod)) || ((mask & kConstOffsets) && ii.kind != ir::ImageOpKind::kGather)) {
    c.unsupported("image operands Sample / MinLod, or ConstOffsets outside a gather");
    return false;
  }
  auto next = [&]() { return i < c.m.operand_count(in) ? c.m.operand(in, i++) : 0u; };
  if (mask & kBias) {
    ii.flags |= abi::kImageBias;
    ii.lod = c.scalar(next());
  }
  if (mask & kLod) {
    ii.flags = (ii.flags & ~uint32_t(abi::kImageImplicitLod)) | abi::kImageLod;
    ii.lod = c.scalar(next());
  }
  if (mask & kGrad) {
    ii.flags = (ii.flags & ~uint32_t(abi::kImageImplicitLod)) | abi::kImageGrad;
    const std::vector<Reg> dx = c.val(next());
    const std::vector<Reg> dy = c.val(next());
    for (uint32_t k = 0; k < 3 && k < dx.size() && k < dy.size(); ++k) {
      ii.grad_x[k] = dx[k];
      ii.grad_y[k] = dy[k];
    }
  }
  if (mask & (kConstOffset | kOffset)) {
    ii.flags |= abi::kImageOffset;
    const std::vector<Reg> off = c.val(next());
    for (uint32_t k = 0; k < 3 && k < off.size() && k < dims; ++k) ii.offset[k] = off[k];
  }
  if (mask & kConstOffsets) {
    // An array of 4 ivec2 constants: 8 constant registers.
    const std::vector<Reg> off = c.val(next());
    if (off.size() != 8) { c.fail(StatusCode::kInvalidSpirv, "ConstOffsets is not 4 two-component offsets"); return false; }
    for (uint32_t k = 0; k < 8; ++k) {
      if (!c.p.regs[off[k]].is_const) { c.fail(StatusCode::kInvalidSpirv, "ConstOffsets that are not constants"); return false; }
      ii.gather_offsets[k / 2][k % 2] = static_cast<int32_t>(c.p.regs[off[k]].value);
    }
    ii.flags |= abi::kImageGatherOffsets;
  }
  return !c.failed();
}

void sample(Ctx& c, const spirv::Instruction& in, bool explicit_lod, bool dref, bool proj) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (!h) return;
  if (h->sampler_slot == ~0u) { c.unsupported("sampling without a sampler"); return; }
  const TypeInfo& it = c.type(h->image_type);
  const uint32_t dims = coord_dims(it);
  if (!dims || it.image_ms) { c.unsupported("sampling this image dimensionality"); return; }
  std::vector<Reg> coord = c.val(c.m.operand(in, 3));
  uint32_t n = dims + (it.image_arrayed ? 1u : 0u);
  if (coord.size() < n + (proj ? 1u : 0u)) { c.fail(StatusCode::kInvalidSpirv, "coordinate too short"); return; }
  Reg q = proj ? coord[n] : ir::kNoReg;
  uint32_t next = 4;
  Reg dref_reg = ir::kNoReg;
  if (dref) dref_reg = c.scalar(c.m.operand(in, next++));
  if (proj) {
    for (uint32_t k = 0; k < dims; ++k) coord[k] = c.emit(ir::Op::kFDiv, Type::kF32, coord[k], q);
    if (dref) dref_reg = c.emit(ir::Op::kFDiv, Type::kF32, dref_reg, q);
  }
  // Work on a copy: image_operands may create constants, and no reference into
  // Program::images is held across calls that could grow it.
  ImageHandle copy = *h;
  ir::ImageInst ii = new_image_inst(c, in.result_id, in.result_type, ir::ImageOpKind::kSample, copy);
  size_t index = c.p.images.size() - 1;
  for (uint32_t k = 0; k < n && k < 4; ++k) ii.coord[k] = coord[k];
  if (!explicit_lod && c.p.stage == abi::Stage::kFragment) ii.flags |= abi::kImageImplicitLod;
  if (dref) {
    ii.flags |= abi::kImageDref;
    ii.dref = dref_reg;
  }
  image_operands(c, in, next, ii, dims);
  c.p.images[index] = ii;
}

// OpImageGather / OpImageDrefGather: 2D, cube and their arrays; the
// component (a constant) is ignored by the Dref form.
void gather(Ctx& c, const spirv::Instruction& in, bool dref) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (!h) return;
  if (h->sampler_slot == ~0u) { c.unsupported("gathering without a sampler"); return; }
  const TypeInfo& it = c.type(h->image_type);
  const auto dim = static_cast<spv::Dim>(it.image_dim);
  if ((dim != spv::Dim::Dim2D && dim != spv::Dim::Cube) || it.image_ms) {
    c.fail(StatusCode::kInvalidSpirv, "gather from an image that is not 2D or cube");
    return;
  }
  const uint32_t dims = coord_dims(it);
  std::vector<Reg> coord = c.val(c.m.operand(in, 3));
  const uint32_t n = dims + (it.image_arrayed ? 1u : 0u);
  if (coord.size() < n) { c.fail(StatusCode::kInvalidSpirv, "coordinate too short"); return; }
  Reg dref_reg = ir::kNoReg;
  uint32_t component = 0;
  if (dref) {
    dref_reg = c.scalar(c.m.operand(in, 4));
  } else {
    const std::vector<Reg> comp = c.val(c.m.operand(in, 4));
    if (comp.empty() || !c.p.regs[comp[0]].is_const || c.p.regs[comp[0]].value > 3) {
      c.fail(StatusCode::kInvalidSpirv, "gather component that is not a constant 0..3");
      return;
    }
    component = c.p.regs[comp[0]].value;
  }
  ImageHandle copy = *h;
  ir::ImageInst ii = new_image_inst(c, in.result_id, in.result_type, ir::ImageOpKind::kGather, copy);
  size_t index = c.p.images.size() - 1;
  for (uint32_t k = 0; k < n && k < 4; ++k) ii.coord[k] = coord[k];
  ii.component = component;
  if (dref) {
    ii.flags |= abi::kImageDref;
    ii.dref = dref_reg;
  }
  image_operands(c, in, 5, ii, dims);
  if (ii.flags & (abi::kImageLod | abi::kImageBias | abi::kImageGrad)) {
    c.fail(StatusCode::kInvalidSpirv, "gather with a LOD, bias or gradient operand");
    return;
  }
  c.p.images[index] = ii;
}

void fetch(Ctx& c, const spirv::Instruction& in) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (!h) return;
  const TypeInfo& it = c.type(h->image_type);
  const uint32_t dims = is_buffer(it) ? 1 : coord_dims(it);  // texel buffers: 1D
  const bool ms = it.image_ms && static_cast<spv::Dim>(it.image_dim) == spv::Dim::Dim2D;
  if (!dims || (it.image_ms && !ms) || static_cast<spv::Dim>(it.image_dim) == spv::Dim::Cube || it.image_sampled != 1) {
    c.unsupported("fetch from this image type");
    return;
  }
  std::vector<Reg> coord = c.val(c.m.operand(in, 3));
  ImageHandle copy = *h;
  copy.sampler_slot = ~0u;
  copy.sampler_index = ir::kNoReg;
  ir::ImageInst tmp = new_image_inst(c, in.result_id, in.result_type, ir::ImageOpKind::kFetch, copy);
  size_t index = c.p.images.size() - 1;
  uint32_t n = dims + (it.image_arrayed ? 1u : 0u);
  for (uint32_t k = 0; k < n && k < coord.size() && k < 4; ++k) tmp.coord[k] = coord[k];
  if (ms) {
    // texelFetch(sampler2DMS[Array], P, sample): the Sample operand alone, kept in `lod`.
    if (c.m.operand_count(in) < 6 || c.m.operand(in, 4) != kSample) {
      c.fail(StatusCode::kInvalidSpirv, "a multisampled fetch needs the Sample operand and no other");
      return;
    }
    tmp.lod = c.scalar(c.m.operand(in, 5));
    tmp.flags |= abi::kImageSample;
  } else {
    image_operands(c, in, 4, tmp, dims);
  }
  c.p.images[index] = tmp;
}

void query(Ctx& c, const spirv::Instruction& in, ir::ImageOpKind kind, bool with_lod) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (!h) return;
  const TypeInfo& it = c.type(h->image_type);
  if (!coord_dims(it) && !is_buffer(it)) { c.unsupported("query of this image dimensionality"); return; }
  ImageHandle copy = *h;
  copy.sampler_slot = ~0u;
  copy.sampler_index = ir::kNoReg;
  Reg lod = with_lod ? c.scalar(c.m.operand(in, 3)) : ir::kNoReg;
  ir::ImageInst& ii = new_image_inst(c, in.result_id, in.result_type, kind, copy);
  if (with_lod) {
    ii.flags |= abi::kImageLod;
    ii.lod = lod;
  }
}

// ---- Storage images and texel buffers -------------------------------------------

// Storage images of every dimensionality with texel coordinates; multisampled
// ones only in 2D (and 2D arrays), the ones Vulkan allows.
bool storage_dims_ok(Ctx& c, const ImageHandle& h) {
  const TypeInfo& it = c.type(h.image_type);
  if (!texel_coords(it) || (it.image_ms && static_cast<spv::Dim>(it.image_dim) != spv::Dim::Dim2D)) {
    c.unsupported("storage access to this image dimensionality (multisampled or subpass)");
    return false;
  }
  return true;
}

// Storage accesses take no sampling operands; multisampled images take the
// Sample operand (shaderStorageImageMultisample), kept as the sample index in
// `lod` with abi::kImageSample (ops->flags / ops->lod).
bool storage_image_type(Ctx& c, const ImageHandle& h, uint32_t mask_operand, const spirv::Instruction& in,
                        ir::ImageInst* ops) {
  if (!storage_dims_ok(c, h)) return false;
  const bool ms = c.type(h.image_type).image_ms;
  const uint32_t mask = mask_operand < c.m.operand_count(in) ? c.m.operand(in, mask_operand) : 0u;
  if (mask & (kBias | kLod | kGrad | kConstOffset | kOffset | kConstOffsets | kMinLod)) {
    c.unsupported("image operands on a storage image access");
    return false;
  }
  if (bool(mask & kSample) != ms) {
    c.fail(StatusCode::kInvalidSpirv, "a multisampled storage access needs the Sample operand, others must not have it");
    return false;
  }
  if (ms) {
    ops->flags |= abi::kImageSample;
    ops->lod = c.scalar(c.m.operand(in, mask_operand + 1));
  }
  return true;
}

void mark_written(Ctx& c, uint32_t slot) {
  c.p.bindings[slot].written = true;
  c.p.has_side_effects = true;
}

void set_coords(ir::ImageInst& ii, const std::vector<Reg>& coord, uint32_t n) {
  for (uint32_t k = 0; k < n && k < coord.size() && k < 4; ++k) ii.coord[k] = coord[k];
}

Reg builtin(Ctx& c, ir::Builtin b, uint32_t component, Type t) {
  ir::Inst in;
  in.op = ir::Op::kBuiltin;
  in.type = t;
  in.imm = static_cast<uint32_t>(b);
  in.imm2 = component;
  in.dst = c.p.new_reg(t);
  c.emit_inst(in);
  return in.dst;
}

// subpassLoad: a storage read of the input attachment's view at the
// fragment's pixel (integer FragCoord plus the coordinate operand, an offset)
// and layer ViewIndex (0 without multiview; a 2D view ignores it); of a
// multisampled one (subpassInputMS), the Sample operand's sample.
void subpass_read(Ctx& c, const spirv::Instruction& in, const ImageHandle& h) {
  const bool ms = c.type(h.image_type).image_ms;
  if (c.p.stage != abi::Stage::kFragment) { c.fail(StatusCode::kInvalidSpirv, "subpass data outside a fragment shader"); return; }
  // SignExtend / ZeroExtend (0x1000, 0x2000) change nothing for 32-bit texels.
  const uint32_t mask = (4 < c.m.operand_count(in) ? c.m.operand(in, 4) : 0) & ~0x3000u;
  if (mask != (ms ? kSample : 0u) || (ms && c.m.operand_count(in) < 6)) {
    c.unsupported("image operands on a subpass read other than a multisampled one's Sample");
    return;
  }
  ImageHandle copy = h;
  copy.sampler_slot = ~0u;
  copy.sampler_index = ir::kNoReg;
  std::vector<Reg> offset = c.val(c.m.operand(in, 3));
  Reg coord[3];
  for (uint32_t k = 0; k < 2; ++k) {
    coord[k] = c.emit(ir::Op::kFToS, Type::kI32, builtin(c, ir::Builtin::kFragCoord, k, Type::kF32));
    if (k < offset.size()) coord[k] = c.emit(ir::Op::kIAdd, Type::kI32, coord[k], offset[k]);
  }
  coord[2] = builtin(c, ir::Builtin::kViewIndex, 0, Type::kI32);
  const Reg sample = ms ? c.scalar(c.m.operand(in, 5)) : ir::kNoReg;
  ir::ImageInst& ii = new_image_inst(c, in.result_id, in.result_type, ir::ImageOpKind::kRead, copy);
  for (uint32_t k = 0; k < 3; ++k) ii.coord[k] = coord[k];
  ii.coord[3] = sample;
  ii.flags |= abi::kImageSubpass;
}

void storage_read(Ctx& c, const spirv::Instruction& in) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (h && static_cast<spv::Dim>(c.type(h->image_type).image_dim) == spv::Dim::SubpassData) {
    subpass_read(c, in, *h);
    return;
  }
  ir::ImageInst ops;
  if (!h || !storage_image_type(c, *h, 4, in, &ops)) return;
  ImageHandle copy = *h;
  copy.sampler_slot = ~0u;
  copy.sampler_index = ir::kNoReg;
  const uint32_t n = texel_coords(c.type(copy.image_type));
  std::vector<Reg> coord = c.val(c.m.operand(in, 3));
  ir::ImageInst& ii = new_image_inst(c, in.result_id, in.result_type, ir::ImageOpKind::kRead, copy);
  set_coords(ii, coord, n);
  ii.flags |= ops.flags;
  ii.lod = ops.lod;
}

void storage_write(Ctx& c, const spirv::Instruction& in) {
  const ImageHandle* h = handle(c, c.m.operand(in, 0));
  ir::ImageInst ops;
  if (!h || !storage_image_type(c, *h, 3, in, &ops)) return;
  ImageHandle copy = *h;
  copy.sampler_slot = ~0u;
  copy.sampler_index = ir::kNoReg;
  const uint32_t n = texel_coords(c.type(copy.image_type));
  std::vector<Reg> coord = c.val(c.m.operand(in, 1));
  std::vector<Reg> texel = c.val(c.m.operand(in, 2));
  ir::ImageInst& ii = new_image_inst(c, 0, 0, ir::ImageOpKind::kWrite, copy);
  set_coords(ii, coord, n);
  for (uint32_t k = 0; k < 4 && k < texel.size(); ++k) ii.texel[k] = texel[k];  // missing components: 0
  ii.flags |= ops.flags;
  ii.lod = ops.lod;
  mark_written(c, copy.image_slot);
}

void texel_pointer(Ctx& c, const spirv::Instruction& in) {
  auto it = c.ptrs.find(c.m.operand(in, 2));
  if (it == c.ptrs.end() || it->second.space != ir::Space::kImage || it->second.desc_array) {
    c.unsupported("OpImageTexelPointer on something other than an image variable");
    return;
  }
  TexelPointer tp;
  tp.image.image_slot = it->second.slot;
  tp.image.image_index = it->second.desc;
  tp.image.image_type = it->second.type;
  if (!storage_dims_ok(c, tp.image)) return;
  // The Sample operand is always there; it must be 0 for single-sampled images.
  if (c.type(tp.image.image_type).image_ms) tp.sample = c.scalar(c.m.operand(in, 4));
  tp.coord = c.val(c.m.operand(in, 3));
  c.texel_ptrs[in.result_id] = std::move(tp);
}

// Atomics whose pointer is an OpImageTexelPointer; false for other pointers
// (lower_memory.cpp handles those).
bool image_atomic(Ctx& c, const spirv::Instruction& in) {
  using A = abi::ImageAtomicOp;
  const auto op = static_cast<Op>(in.opcode);
  A aop = A::kAdd;
  uint32_t ptr_operand = 2, value_operand = 5;
  switch (op) {
    case Op::OpAtomicLoad: aop = A::kLoad; value_operand = ~0u; break;
    case Op::OpAtomicStore: aop = A::kStore; ptr_operand = 0; value_operand = 3; break;
    case Op::OpAtomicExchange: aop = A::kExchange; break;
    case Op::OpAtomicCompareExchange: aop = A::kCompareExchange; value_operand = 6; break;
    case Op::OpAtomicIIncrement: aop = A::kAdd; value_operand = ~0u; break;
    case Op::OpAtomicIDecrement: aop = A::kSub; value_operand = ~0u; break;
    case Op::OpAtomicIAdd: aop = A::kAdd; break;
    case Op::OpAtomicISub: aop = A::kSub; break;
    case Op::OpAtomicSMin: aop = A::kSMin; break;
    case Op::OpAtomicUMin: aop = A::kUMin; break;
    case Op::OpAtomicSMax: aop = A::kSMax; break;
    case Op::OpAtomicUMax: aop = A::kUMax; break;
    case Op::OpAtomicAnd: aop = A::kAnd; break;
    case Op::OpAtomicOr: aop = A::kOr; break;
    case Op::OpAtomicXor: aop = A::kXor; break;
    default: return false;
  }
  if (ptr_operand >= c.m.operand_count(in)) return false;
  auto it = c.texel_ptrs.find(c.m.operand(in, ptr_operand));
  if (it == c.texel_ptrs.end()) return false;
  const TexelPointer tp = it->second;
  const TypeInfo& rt = c.type(in.result_type);
  if (op != Op::OpAtomicStore && (rt.op != static_cast<uint16_t>(Op::OpTypeInt) || rt.width != 32)) {
    c.unsupported("image atomics on non-32-bit-integer texels");
    return true;
  }
  Reg value = ir::kNoReg, comparator = ir::kNoReg;
  if (op == Op::OpAtomicIIncrement || op == Op::OpAtomicIDecrement) value = c.konst(Type::kI32, 1);
  else if (value_operand != ~0u) value = c.scalar(c.m.operand(in, value_operand));
  if (op == Op::OpAtomicCompareExchange) comparator = c.scalar(c.m.operand(in, 7));
  const uint32_t n = texel_coords(c.type(tp.image.image_type));
  ir::ImageInst& ii = new_image_inst(c, in.result_id, op == Op::OpAtomicStore ? 0 : in.result_type,
                                     ir::ImageOpKind::kAtomic, tp.image);
  ii.atomic = aop;
  set_coords(ii, tp.coord, n);
  ii.texel[0] = value;
  ii.texel[1] = comparator;
  if (tp.sample != ir::kNoReg) {
    ii.flags |= abi::kImageSample;
    ii.lod = tp.sample;
  }
  if (aop != A::kLoad) mark_written(c, tp.image.image_slot);
  return true;
}

}  // namespace

bool lower_image_inst(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  switch (op) {
    case Op::OpLoad: {
      auto it = c.ptrs.find(c.m.operand(in, 2));
      if (it == c.ptrs.end() || it->second.space != ir::Space::kImage) return false;
      const Ptr& p = it->second;
      const TypeInfo& t = c.type(in.result_type);
      ImageHandle h;
      if (t.op != static_cast<uint16_t>(Op::OpTypeSampler)) {
        h.image_slot = p.slot;
        h.image_index = p.desc;
        h.image_type = t.op == static_cast<uint16_t>(Op::OpTypeSampledImage) ? t.elem : in.result_type;
      }
      if (t.op != static_cast<uint16_t>(Op::OpTypeImage)) {
        h.sampler_slot = p.slot;
        h.sampler_index = p.desc;
      }
      c.images[in.result_id] = h;
      return true;
    }
    case Op::OpSampledImage: {
      const ImageHandle* img = handle(c, c.m.operand(in, 2));
      const ImageHandle* smp = img ? handle(c, c.m.operand(in, 3)) : nullptr;
      if (!smp) return true;
      ImageHandle h = *img;
      h.sampler_slot = smp->sampler_slot;
      h.sampler_index = smp->sampler_index;
      c.images[in.result_id] = h;
      return true;
    }
    case Op::OpImage: {
      const ImageHandle* img = handle(c, c.m.operand(in, 2));
      if (!img) return true;
      ImageHandle h = *img;
      h.sampler_slot = ~0u;
      h.sampler_index = ir::kNoReg;
      c.images[in.result_id] = h;
      return true;
    }
    case Op::OpCopyObject:
      if (!c.images.count(c.m.operand(in, 2))) return false;
      c.images[in.result_id] = c.images[c.m.operand(in, 2)];
      return true;
    case Op::OpImageSampleImplicitLod: sample(c, in, false, false, false); return true;
    case Op::OpImageSampleExplicitLod: sample(c, in, true, false, false); return true;
    case Op::OpImageSampleDrefImplicitLod: sample(c, in, false, true, false); return true;
    case Op::OpImageSampleDrefExplicitLod: sample(c, in, true, true, false); return true;
    case Op::OpImageSampleProjImplicitLod: sample(c, in, false, false, true); return true;
    case Op::OpImageSampleProjExplicitLod: sample(c, in, true, false, true); return true;
    case Op::OpImageSampleProjDrefImplicitLod: sample(c, in, false, true, true); return true;
    case Op::OpImageSampleProjDrefExplicitLod: sample(c, in, true, true, true); return true;
    case Op::OpImageFetch: fetch(c, in); return true;
    case Op::OpImageGather: gather(c, in, false); return true;
    case Op::OpImageDrefGather: gather(c, in, true); return true;
    case Op::OpImageQuerySizeLod: query(c, in, ir::ImageOpKind::kQuerySize, true); return true;
    case Op::OpImageQuerySize: query(c, in, ir::ImageOpKind::kQuerySize, false); return true;
    case Op::OpImageQueryLevels: query(c, in, ir::ImageOpKind::kQueryLevels, false); return true;
    case Op::OpImageQuerySamples: query(c, in, ir::ImageOpKind::kQuerySamples, false); return true;
    case Op::OpImageRead: storage_read(c, in); return true;
    case Op::OpImageWrite: storage_write(c, in); return true;
    case Op::OpImageTexelPointer: texel_pointer(c, in); return true;
    default: return image_atomic(c, in);
  }
}

}  // namespace mosaic::lower
