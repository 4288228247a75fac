// Lowering of image instructions to ir::Op::kImage (operands in
// Program::images). Images and samplers are never registers: like pointers,
// each value statically names its descriptor binding, and only the array
// index is dynamic (ImageHandle).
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
bool image_operands(Ctx& c, const spirv::Instruction& in, uint32_t i, ir::ImageInst& ii, uint32_t dims) {
  if (i >= c.m.operand_count(in)) return true;
  uint32_t mask = c.m.operand(in, i++);
  if (mask & (kConstOffsets | kSample | kMinLod)) {
    c.unsupported("image operands ConstOffsets / Sample / MinLod");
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

void fetch(Ctx& c, const spirv::Instruction& in) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (!h) return;
  const TypeInfo& it = c.type(h->image_type);
  const uint32_t dims = coord_dims(it);
  if (!dims || it.image_ms || static_cast<spv::Dim>(it.image_dim) == spv::Dim::Cube || it.image_sampled != 1) {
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
  image_operands(c, in, 4, tmp, dims);
  c.p.images[index] = tmp;
}

void query(Ctx& c, const spirv::Instruction& in, ir::ImageOpKind kind, bool with_lod) {
  const ImageHandle* h = handle(c, c.m.operand(in, 2));
  if (!h) return;
  const TypeInfo& it = c.type(h->image_type);
  if (!coord_dims(it)) { c.unsupported("query of this image dimensionality"); return; }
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
    case Op::OpImageQuerySizeLod: query(c, in, ir::ImageOpKind::kQuerySize, true); return true;
    case Op::OpImageQuerySize: query(c, in, ir::ImageOpKind::kQuerySize, false); return true;
    case Op::OpImageQueryLevels: query(c, in, ir::ImageOpKind::kQueryLevels, false); return true;
    case Op::OpImageQuerySamples: query(c, in, ir::ImageOpKind::kQuerySamples, false); return true;
    default: return false;
  }
}

}  // namespace mosaic::lower
