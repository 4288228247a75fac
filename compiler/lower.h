// Internal: lowering of one SPIR-V entry point to Mosaic IR. The work is
// split by instruction class over lower_*.cpp; this header is their shared
// context. Not part of the compiler's public API.
#pragma once
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "compiler/ir.h"
#include "compiler/spirv_reader.h"
#include "compiler/status.h"

namespace mosaic::lower {

using ir::Reg;

// What lowering knows about a SPIR-V type (indexed by its result id).
struct TypeInfo {
  uint16_t op = 0;  // spv::Op of the OpType* instruction; 0 if not a type
  uint32_t width = 32;
  bool is_signed = false;
  uint32_t elem = 0;        // vector/matrix/array/pointer: element (pointee) type
  uint32_t count = 0;       // vector components, matrix columns, array length (0: runtime)
  uint32_t storage = 0;     // pointer: storage class
  uint32_t components = 0;  // flattened scalar count; 0 for runtime arrays and opaque types
  ir::Type scalar = ir::Type::kI32;
  std::vector<uint32_t> members;
  // Layout decorations (explicitly laid out storage classes).
  uint32_t array_stride = 0;
  std::vector<uint32_t> member_offset;
  std::vector<uint32_t> member_matrix_stride;
  std::vector<uint8_t> member_row_major;
  std::vector<int32_t> member_builtin;  // -1 when none
  bool block = false;
  bool buffer_block = false;
  // OpTypeImage (OpTypeSampledImage: elem is the image type).
  uint32_t image_dim = 0;  // spv::Dim
  bool image_depth = false, image_arrayed = false, image_ms = false;
  uint32_t image_sampled = 0;  // 1 sampled, 2 storage
};

// An image, sampler or combined value: which descriptors it names.
struct ImageHandle {
  uint32_t image_slot = ~0u, sampler_slot = ~0u;
  Reg image_index = ir::kNoReg, sampler_index = ir::kNoReg;
  uint32_t image_type = 0;  // OpTypeImage id
};

// OpImageTexelPointer: one texel of a storage image or texel buffer, only
// used by atomics (lower_image.cpp).
struct TexelPointer {
  ImageHandle image;
  std::vector<Reg> coord;
  Reg sample = ir::kNoReg;  // multisampled images: the sample index
};

// A pointer value. Pointers never become registers: in Vulkan's logical
// addressing every pointer has a statically known root variable, so only the
// byte offset (and a descriptor-array index) are dynamic.
struct Ptr {
  ir::Space space = ir::Space::kNone;
  uint32_t slot = 0;        // binding slot for buffers
  Reg desc = ir::kNoReg;    // descriptor array index (buffers), kNoReg: 0
  Reg offset = ir::kNoReg;  // dynamic byte offset, kNoReg: 0
  uint32_t imm = 0;         // static byte offset
  uint32_t type = 0;        // pointee type id
  bool explicit_layout = false;
  bool interface_layout = false;  // stage input/output: 16 bytes (4 slots) per location
  bool desc_array = false;      // the next index selects the descriptor
  uint32_t matrix_stride = 0;   // pointee is (an array of) a matrix: its layout
  bool row_major = false;
  uint32_t vec_stride = 4;      // pointee is a vector: stride between components
  int32_t builtin = -1;         // ir::Builtin when pointing at a built-in input
  uint32_t builtin_members = 0; // builtin block: struct whose members are built-ins
  bool vertex_array = false;    // geometry input: the next index is the vertex (abi::kGeometryInputSlots)
  // Space kPhysical (PhysicalStorageBuffer): the 64-bit base address as two
  // registers; offset and imm are signed 32-bit offsets from it.
  Reg phys_lo = ir::kNoReg, phys_hi = ir::kNoReg;
};

struct Block {
  uint32_t label = 0;
  uint32_t first = 0;       // index of the first instruction after OpLabel
  uint32_t terminator = 0;  // index of the terminator
  uint32_t merge_inst = ~0u;  // OpSelectionMerge / OpLoopMerge, ~0u when none
  uint32_t order = 0;       // position in the function
  bool visited = false;
};

struct Construct {
  ir::NodeKind kind = ir::NodeKind::kIf;
  uint32_t node = 0;
  uint32_t merge = 0;
  uint32_t cont = 0;    // loops
  uint32_t header = 0;  // loops
  std::vector<uint32_t> case_labels;  // switches
};

struct Ctx {
  const spirv::SpirvModule& m;
  ir::Program& p;
  Status status;

  std::vector<TypeInfo> types;               // by id
  std::vector<std::vector<Reg>> vals;        // by id: flattened components
  std::unordered_map<uint32_t, Ptr> ptrs;    // by id
  std::unordered_map<uint32_t, ImageHandle> images;  // by id: loaded images/samplers
  std::unordered_map<uint32_t, TexelPointer> texel_ptrs;  // by id: OpImageTexelPointer results
  std::unordered_map<uint32_t, int32_t> builtin_of;  // variable id -> SPIR-V BuiltIn
  std::unordered_map<uint32_t, uint32_t> set_of, binding_of, spec_id_of, location_of, component_of, index_of;
  std::unordered_map<uint32_t, uint8_t> interp_of;  // bit 0 Flat, 1 NoPerspective, 2 Centroid, 3 Sample
  std::unordered_map<uint64_t, Reg> const_cache;
  uint32_t glsl_set = 0;  // id of the GLSL.std.450 import

  // Function being lowered.
  std::unordered_map<uint32_t, Block> blocks;
  std::vector<Construct> stack;
  int32_t cur_node = -1;   // -1: program body
  uint32_t cur_region = 0;

  Ctx(const spirv::SpirvModule& mod, ir::Program& prog) : m(mod), p(prog) {}

  bool failed() const { return !status.is_ok(); }
  void fail(StatusCode c, const std::string& msg) {
    if (status.is_ok()) status = Status::error(c, msg);
  }
  void unsupported(const std::string& what) { fail(StatusCode::kUnsupported, "unsupported: " + what); }

  ir::Region& region() { return cur_node < 0 ? p.body : p.nodes[static_cast<size_t>(cur_node)].regions[cur_region]; }
  const TypeInfo& type(uint32_t id) const {
    static const TypeInfo none;
    return id < types.size() ? types[id] : none;
  }
  Reg konst(ir::Type t, uint32_t bits);
  Reg emit(ir::Op op, ir::Type t, Reg a = ir::kNoReg, Reg b = ir::kNoReg, Reg c = ir::kNoReg, Reg d = ir::kNoReg);
  void emit_inst(const ir::Inst& in);
  uint32_t new_node(ir::NodeKind k, size_t regions);  // appended to the current region
  const std::vector<Reg>& val(uint32_t id);  // fails (and returns zeros) when undefined
  Reg scalar(uint32_t id) { const auto& v = val(id); return v.empty() ? konst(ir::Type::kI32, 0) : v[0]; }
  bool const_u32(uint32_t id, uint32_t& out) const;  // value of a scalar OpConstant
};

// lower_types.cpp: types, decorations, constants, layouts.
// 64-bit integers and physical pointers are two 32-bit words (low, high).
bool is_wide(const Ctx& c, uint32_t type);      // a 64-bit integer or a PhysicalStorageBuffer pointer
bool has_wide(const Ctx& c, uint32_t type);     // is_wide, or a vector of them
bool is_physical_pointer(const Ctx& c, uint32_t type);
void collect_decorations(Ctx& c);
void lower_type(Ctx& c, const spirv::Instruction& in);
void lower_constant(Ctx& c, const spirv::Instruction& in);
uint32_t natural_size(const Ctx& c, uint32_t type);   // bytes, private/shared layout
uint32_t locations(const Ctx& c, uint32_t type);      // interface locations a type occupies
uint32_t explicit_size(const Ctx& c, uint32_t type, uint32_t matrix_stride, bool row_major);
ir::Type scalar_type(const Ctx& c, uint32_t type);      // of a scalar or a vector's components
std::vector<ir::Type> flat_types(const Ctx& c, uint32_t type);

// lower_memory.cpp: variables, access chains, loads, stores, atomics.
void lower_global_variable(Ctx& c, const spirv::Instruction& in);
bool lower_memory_inst(Ctx& c, const spirv::Instruction& in);
void store_ptr(Ctx& c, const Ptr& p, const std::vector<Reg>& v);

// lower_image.cpp: OpSampledImage, OpImage, sampling, fetches, queries, storage
// image reads/writes and image atomics.
bool lower_image_inst(Ctx& c, const spirv::Instruction& in);

// lower_int64.cpp: arithmetic, compares and conversions on 64-bit integers.
bool lower_int64_inst(Ctx& c, const spirv::Instruction& in);
// 64-bit helpers shared with memory lowering: (lo, hi) + sign-extended 32-bit `add`.
void add64_signed32(Ctx& c, Reg lo, Reg hi, Reg add, Reg& out_lo, Reg& out_hi);

// lower_arith.cpp: arithmetic, logic, conversions, composites.
bool lower_arith_inst(Ctx& c, const spirv::Instruction& in);

// lower_glsl.cpp: GLSL.std.450 and vector/matrix products.
bool lower_glsl_inst(Ctx& c, const spirv::Instruction& in);
bool lower_matrix_inst(Ctx& c, const spirv::Instruction& in);

// lower_dot.cpp: integer dot products (OpSDot & co, packed and accumulating).
bool lower_dot_inst(Ctx& c, const spirv::Instruction& in);

// lower_subgroup.cpp: OpGroupNonUniform* (Subgroup scope only).
bool lower_subgroup_inst(Ctx& c, const spirv::Instruction& in);
// Built-ins computed in the IR rather than read (SubgroupSize, NumSubgroups,
// SubgroupId, SubgroupEq/Ge/Gt/Le/LtMask): Ptr::builtin codes from
// kDerivedBuiltin on (-1 for others), and the value of one component.
constexpr int32_t kDerivedBuiltin = 0x10000;
int32_t derived_builtin(int32_t spv_builtin);
Reg load_derived_builtin(Ctx& c, int32_t code, uint32_t component);

// lower_cfg.cpp: the entry function's structured control flow.
void lower_function(Ctx& c, uint32_t function_id);

// lower_module.cpp: the driver.
Status lower_entry_point(const spirv::SpirvModule& m, const std::string& name, abi::Stage stage, ir::Program& out);

}  // namespace mosaic::lower
