// Lowering driver: module-level declarations, then the entry function.
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;

namespace {

bool capability_supported(spv::Capability cap) {
  switch (cap) {
    case spv::Capability::VariablePointers: case spv::Capability::VariablePointersStorageBuffer:
    case spv::Capability::StorageInputOutput16: case spv::Capability::GroupNonUniformPartitionedNV:
    case spv::Capability::GroupNonUniformRotateKHR:
      return false;
    default: return true;
  }
}

// Geometry execution modes: input primitive, output strip kind, limits.
void geometry_mode(const spirv::SpirvModule& m, const spirv::Instruction& in, ir::GeometryInfo& g) {
  using M = spv::ExecutionMode;
  switch (static_cast<M>(m.operand(in, 1))) {
    case M::InputPoints: g.input_vertices = 1; break;
    case M::InputLines: g.input_vertices = 2; break;
    case M::InputLinesAdjacency: g.input_vertices = 4; break;
    case M::Triangles: g.input_vertices = 3; break;
    case M::InputTrianglesAdjacency: g.input_vertices = 6; break;
    case M::OutputPoints: g.output = ir::GeometryOutputKind::kPoints; break;
    case M::OutputLineStrip: g.output = ir::GeometryOutputKind::kLineStrip; break;
    case M::OutputTriangleStrip: g.output = ir::GeometryOutputKind::kTriangleStrip; break;
    case M::OutputVertices: g.max_vertices = m.operand(in, 2); break;
    case M::Invocations: g.invocations = m.operand(in, 2); break;
    default: break;
  }
}

// Tessellation execution modes (either stage may declare them).
void tess_mode(const spirv::SpirvModule& m, const spirv::Instruction& in, ir::TessInfo& t) {
  using M = spv::ExecutionMode;
  switch (static_cast<M>(m.operand(in, 1))) {
    case M::OutputVertices: t.output_vertices = m.operand(in, 2); break;
    case M::Triangles: t.domain = ir::TessDomainKind::kTriangles; break;
    case M::Quads: t.domain = ir::TessDomainKind::kQuads; break;
    case M::Isolines: t.domain = ir::TessDomainKind::kIsolines; break;
    case M::SpacingEqual: t.spacing = ir::TessSpacingKind::kEqual; break;
    case M::SpacingFractionalEven: t.spacing = ir::TessSpacingKind::kFractionalEven; break;
    case M::SpacingFractionalOdd: t.spacing = ir::TessSpacingKind::kFractionalOdd; break;
    case M::VertexOrderCw: t.order = ir::TessOrder::kCw; break;
    case M::VertexOrderCcw: t.order = ir::TessOrder::kCcw; break;
    case M::PointMode: t.point_mode = true; break;
    default: break;
  }
}

bool is_tessellation(abi::Stage s) {
  return s == abi::Stage::kTessellationControl || s == abi::Stage::kTessellationEvaluation;
}

}  // namespace

Status lower_entry_point(const spirv::SpirvModule& m, const std::string& name, abi::Stage stage, ir::Program& out) {
  out = ir::Program{};
  Ctx c(m, out);
  c.types.resize(m.bound);
  c.vals.resize(m.bound);
  uint32_t fn = 0;
  for (const spirv::Instruction& in : m.insts) {
    auto op = static_cast<Op>(in.opcode);
    if (op == Op::OpCapability) {
      auto cap = static_cast<spv::Capability>(m.operand(in, 0));
      if (!capability_supported(cap))
        return Status::error(StatusCode::kUnsupported, "unsupported capability " + std::to_string(static_cast<uint32_t>(cap)));
    } else if (op == Op::OpExtInstImport) {
      if (m.string_at(in, 1) == "GLSL.std.450") c.glsl_set = in.result_id;
    } else if (op == Op::OpEntryPoint) {
      if (m.operand(in, 0) == static_cast<uint32_t>(stage) && m.string_at(in, 2) == name) fn = m.operand(in, 1);
    }
  }
  if (!fn) return Status::error(StatusCode::kInvalidArgument, "no entry point '" + name + "' for this stage");
  if (stage != abi::Stage::kCompute && stage != abi::Stage::kVertex && stage != abi::Stage::kFragment &&
      stage != abi::Stage::kGeometry && !is_tessellation(stage))
    return Status::error(StatusCode::kUnsupported, "only vertex, tessellation, geometry, fragment and compute entry points are lowered");
  out.stage = stage;
  out.entry_name = name;
  collect_decorations(c);
  std::vector<uint32_t> local_size_ids;
  bool in_functions = false;
  for (const spirv::Instruction& in : m.insts) {
    if (c.failed()) break;
    auto op = static_cast<Op>(in.opcode);
    if (op == Op::OpFunction) in_functions = true;
    if (in_functions) continue;
    switch (op) {
      case Op::OpExecutionMode:
        if (m.operand(in, 0) != fn) break;
        if (m.operand(in, 1) == static_cast<uint32_t>(spv::ExecutionMode::LocalSize))
          for (int i = 0; i < 3; ++i) out.local_size[i] = m.operand(in, 2 + static_cast<uint32_t>(i));
        if (m.operand(in, 1) == static_cast<uint32_t>(spv::ExecutionMode::EarlyFragmentTests)) out.early_fragment_tests = true;
        if (stage == abi::Stage::kGeometry) geometry_mode(m, in, out.geometry);
        if (is_tessellation(stage)) tess_mode(m, in, out.tess);
        break;
      case Op::OpExecutionModeId:
        if (m.operand(in, 0) == fn && m.operand(in, 1) == static_cast<uint32_t>(spv::ExecutionMode::LocalSizeId))
          local_size_ids = {m.operand(in, 2), m.operand(in, 3), m.operand(in, 4)};
        break;
      case Op::OpVariable: lower_global_variable(c, in); break;
      case Op::OpConstant: case Op::OpConstantTrue: case Op::OpConstantFalse: case Op::OpConstantComposite:
      case Op::OpConstantNull: case Op::OpSpecConstant: case Op::OpSpecConstantTrue: case Op::OpSpecConstantFalse:
      case Op::OpSpecConstantComposite: case Op::OpUndef:
        lower_constant(c, in);
        break;
      case Op::OpSpecConstantOp: c.unsupported("OpSpecConstantOp that spirv-opt could not fold"); break;
      default:
        if (in.opcode >= static_cast<uint16_t>(Op::OpTypeVoid) && in.opcode <= static_cast<uint16_t>(Op::OpTypeForwardPointer))
          lower_type(c, in);
        else if (in.opcode == static_cast<uint16_t>(Op::OpTypeRayQueryKHR) || in.opcode == static_cast<uint16_t>(Op::OpTypeAccelerationStructureKHR))
          lower_type(c, in);
        break;
    }
  }
  for (size_t i = 0; i < local_size_ids.size() && !c.failed(); ++i) {
    uint32_t v;
    if (!c.const_u32(local_size_ids[i], v)) { c.unsupported("LocalSizeId that is not a constant"); break; }
    out.local_size[i] = v;
  }
  // WorkgroupSize built-in constants override the execution mode (lower_constant).
  for (const auto& [id, b] : c.builtin_of)
    if (b == static_cast<int32_t>(spv::BuiltIn::WorkgroupSize) && id < c.vals.size() && c.vals[id].size() == 3)
      for (int i = 0; i < 3; ++i) out.local_size[i] = out.regs[c.vals[id][i]].value;
  if (c.failed()) return c.status;
  uint64_t invocations = uint64_t(out.local_size[0]) * out.local_size[1] * out.local_size[2];
  if (stage == abi::Stage::kCompute && (invocations == 0 || invocations > abi::kMaxWorkgroupInvocations))
    return Status::error(StatusCode::kUnsupported, "workgroup size must be 1..1024 invocations");
  if (stage == abi::Stage::kGeometry) {
    const ir::GeometryInfo& g = out.geometry;
    if (!g.input_vertices || !g.max_vertices)
      return Status::error(StatusCode::kInvalidSpirv, "geometry shader without an input primitive or OutputVertices");
    if (g.max_vertices > abi::kMaxGeometryOutputVertices || g.invocations == 0 || g.invocations > abi::kMaxGeometryInvocations)
      return Status::error(StatusCode::kUnsupported, "geometry OutputVertices over " +
                                                         std::to_string(abi::kMaxGeometryOutputVertices) + " or Invocations over " +
                                                         std::to_string(abi::kMaxGeometryInvocations));
  }
  if (out.tess.output_vertices > abi::kMaxPatchVertices)
    return Status::error(StatusCode::kUnsupported, "tessellation OutputVertices over " + std::to_string(abi::kMaxPatchVertices));
  // Private variables with initialisers: stored before the entry function runs.
  for (const spirv::Instruction& in : m.insts) {
    if (in.opcode == static_cast<uint16_t>(Op::OpFunction)) break;
    if (in.opcode == static_cast<uint16_t>(Op::OpVariable) && m.operand_count(in) > 3 && c.ptrs.count(in.result_id) &&
        c.ptrs[in.result_id].space == ir::Space::kPrivate)
      store_ptr(c, c.ptrs[in.result_id], c.val(m.operand(in, 3)));
  }
  lower_function(c, fn);
  // Per-lane private memory is replicated for up to 1024 lanes: keep it bounded.
  if (c.status.is_ok() && out.private_bytes > 64 * 1024)
    return Status::error(StatusCode::kUnsupported, "more than 64 KiB of private/function memory per invocation");
  return c.status;
}

}  // namespace mosaic::lower
