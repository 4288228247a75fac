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
  uint32_t vec_stride = 0;      // pointee is a vector (or a row-major matrix column): stride between components (0: its component size)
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
  std::unordered_map<uint32_t, bool> patch_of;      // Patch-decorated (tessellation per-patch) variables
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
// 8/16-bit types: integers are zero-extended registers, float16 a float32
// register holding a half-representable value (ir.h). Narrow::kNone: 32/64-bit or bool.
enum class Narrow : uint8_t { kNone, kI8, kI16, kF16 };
Narrow narrow_of(const Ctx& c, uint32_t type);            // of a scalar, or a vector's/matrix's components
std::vector<Narrow> flat_narrow(const Ctx& c, uint32_t type);  // per flattened component (parallel to flat_types)
inline uint32_t narrow_bits(Narrow n) { return n == Narrow::kI8 ? 8 : n == Narrow::kNone ? 32 : 16; }
uint32_t scalar_bytes(const Ctx& c, uint32_t type);       // explicit-layout bytes of a scalar/vector/matrix component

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

// lower_small_int.cpp: 8/16-bit integer instructions (re-normalised to their
// width, signed operands sign-extended) and bitcasts involving 8/16-bit types.
bool lower_small_int_inst(Ctx& c, const spirv::Instruction& in);
Reg zero_extend_to(Ctx& c, Reg v, uint32_t bits);  // low `bits` of v (bits < 32)
Reg sign_extend_from(Ctx& c, Reg v, uint32_t bits);  // v's low `bits` sign-extended to 32

// lower_float16.cpp: float16 results of arithmetic, conversions and built-ins
// are computed in float32 and rounded to half (RoundF16).
bool lower_float16_inst(Ctx& c, const spirv::Instruction& in);
void round_half_components(Ctx& c, uint32_t result_id, uint32_t result_type);

// lower_float64.cpp: doubles (shaderFloat64) as (low, high) word pairs:
// arithmetic, compares, conversions, OpSelect and the per-component
// GLSL.std.450 functions; the products and geometric functions are
// lower_glsl.cpp's, written once over FArith for both widths.
bool is_double(const Ctx& c, uint32_t type);  // a 64-bit float, or a vector/matrix of them
bool lower_float64_inst(Ctx& c, const spirv::Instruction& in);

// A float scalar of either width: `lo` alone for 32 bits, (lo, hi) for a double.
struct FVal {
  Reg lo = ir::kNoReg, hi = ir::kNoReg;
};
// Float arithmetic on FVals, 32-bit ops or the double ops of MOSAIC_IR_F64_OPS.
struct FArith {
  Ctx& c;
  bool wide;
  FVal add(FVal a, FVal b) { return bin(ir::Op::kFAdd, ir::Op::kDAddLo, ir::Op::kDAddHi, a, b); }
  FVal sub(FVal a, FVal b) { return bin(ir::Op::kFSub, ir::Op::kDSubLo, ir::Op::kDSubHi, a, b); }
  FVal mul(FVal a, FVal b) { return bin(ir::Op::kFMul, ir::Op::kDMulLo, ir::Op::kDMulHi, a, b); }
  FVal div(FVal a, FVal b) { return bin(ir::Op::kFDiv, ir::Op::kDDivLo, ir::Op::kDDivHi, a, b); }
  FVal min(FVal a, FVal b) { return bin(ir::Op::kFMin, ir::Op::kDMinLo, ir::Op::kDMinHi, a, b); }
  FVal max(FVal a, FVal b) { return bin(ir::Op::kFMax, ir::Op::kDMaxLo, ir::Op::kDMaxHi, a, b); }
  FVal sqrt(FVal a) { return un(ir::Op::kSqrt, ir::Op::kDSqrtLo, ir::Op::kDSqrtHi, a); }
  FVal inverse_sqrt(FVal a) { return un(ir::Op::kInverseSqrt, ir::Op::kDInverseSqrtLo, ir::Op::kDInverseSqrtHi, a); }
  FVal trunc(FVal a) { return un(ir::Op::kTrunc, ir::Op::kDTruncLo, ir::Op::kDTruncHi, a); }
  FVal neg(FVal a);  // sign bit flipped
  FVal abs(FVal a);  // sign bit cleared
  Reg lt(FVal a, FVal b);  // ordered a < b
  FVal select(Reg cond, FVal a, FVal b);
  FVal k(double v);  // a constant (rounded to float for 32 bits)
  FVal dot(const std::vector<FVal>& a, const std::vector<FVal>& b);  // ((a0*b0 + a1*b1) + a2*b2) + ...
  std::vector<FVal> split(const std::vector<Reg>& words) const;  // flattened value -> scalars
  static std::vector<Reg> join(const std::vector<FVal>& v);
  FVal bin(ir::Op f32, ir::Op lo, ir::Op hi, FVal a, FVal b);
  FVal un(ir::Op f32, ir::Op lo, ir::Op hi, FVal a);
};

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
