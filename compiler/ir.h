// Mosaic IR (DESIGN §4).
//
// A Program is the lowered entry point of one stage. Values live in virtual
// registers; every register holds one 32-bit scalar *for each lane* of the
// group being executed (structure of arrays), with a uniformity flag (same
// value in all lanes). SPIR-V vectors, matrices and aggregates are flattened
// into their scalar components at lowering, so the IR is scalar per lane and
// vector across lanes — the shape a JIT maps onto <W x i32> / <W x float>.
//
// Registers are written under the current execution mask only, which is what
// makes SSA values defined inside divergent control flow (and OpPhi copies on
// edges) correct; phi registers are the only registers with several writers.
//
// Control flow is a tree of structured constructs (If, Loop, Switch) built
// from SPIR-V's merge/continue annotations. Divergence is explicit: a
// construct runs its regions under masks, Break/Continue/Return/Kill park
// lanes until the construct that they target is left.
//
// Memory is addressed as (space, binding slot, descriptor index, byte offset);
// offsets come from SPIR-V layout decorations (Offset, ArrayStride,
// MatrixStride) for buffers, so std140/std430/scalar layouts all work.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "compiler/shader_abi.h"

namespace mosaic::ir {

using Reg = uint32_t;
constexpr Reg kNoReg = ~0u;

enum class Type : uint8_t { kBool, kI32, kF32 };

// Pure per-lane operations: X(name, arity). Semantics live in ir_eval.h,
// shared by the interpreter and constant folding so they agree bit for bit.
#define MOSAIC_IR_PURE_OPS(X)                                                                        \
  X(Copy, 1) X(Select, 3)                                                                            \
  X(IAdd, 2) X(ISub, 2) X(IMul, 2) X(SDiv, 2) X(UDiv, 2) X(SRem, 2) X(SMod, 2) X(UMod, 2)            \
  X(SNegate, 1) X(Not, 1) X(BitAnd, 2) X(BitOr, 2) X(BitXor, 2) X(Shl, 2) X(ShrL, 2) X(ShrA, 2)      \
  X(UMulHi, 2) X(SMulHi, 2) X(UAddCarry, 2) X(USubBorrow, 2)                                         \
  X(BitReverse, 1) X(BitCount, 1) X(BfInsert, 4) X(BfSExtract, 3) X(BfUExtract, 3)                   \
  X(FindILsb, 1) X(FindSMsb, 1) X(FindUMsb, 1)                                                       \
  X(IEq, 2) X(INe, 2) X(SLt, 2) X(SLe, 2) X(SGt, 2) X(SGe, 2) X(ULt, 2) X(ULe, 2) X(UGt, 2) X(UGe, 2) \
  X(SAbs, 1) X(SSign, 1) X(SMin, 2) X(SMax, 2) X(UMin, 2) X(UMax, 2) X(SClamp, 3) X(UClamp, 3)       \
  X(FAdd, 2) X(FSub, 2) X(FMul, 2) X(FDiv, 2) X(FRem, 2) X(FMod, 2) X(FNegate, 1)                    \
  X(FOrdEq, 2) X(FOrdNe, 2) X(FOrdLt, 2) X(FOrdLe, 2) X(FOrdGt, 2) X(FOrdGe, 2)                      \
  X(FUnordEq, 2) X(FUnordNe, 2) X(FUnordLt, 2) X(FUnordLe, 2) X(FUnordGt, 2) X(FUnordGe, 2)          \
  X(IsNan, 1) X(IsInf, 1)                                                                            \
  X(FToS, 1) X(FToU, 1) X(SToF, 1) X(UToF, 1) X(QuantizeF16, 1)                                      \
  X(LNot, 1) X(LAnd, 2) X(LOr, 2) X(LEq, 2) X(LNe, 2)                                                \
  X(FAbs, 1) X(FSign, 1) X(Floor, 1) X(Ceil, 1) X(Trunc, 1) X(Round, 1) X(RoundEven, 1) X(Fract, 1)  \
  X(FMin, 2) X(FMax, 2) X(FClamp, 3) X(FMix, 3) X(Step, 2) X(SmoothStep, 3) X(Fma, 3)                \
  X(Sqrt, 1) X(InverseSqrt, 1) X(Exp, 1) X(Exp2, 1) X(Log, 1) X(Log2, 1) X(Pow, 2)                   \
  X(Sin, 1) X(Cos, 1) X(Tan, 1) X(Asin, 1) X(Acos, 1) X(Atan, 1) X(Atan2, 2)                         \
  X(Sinh, 1) X(Cosh, 1) X(Tanh, 1) X(Asinh, 1) X(Acosh, 1) X(Atanh, 1)                               \
  X(Ldexp, 2) X(FrexpMant, 1) X(FrexpExp, 1)                                                         \
  X(PackHalf2x16, 2) X(UnpackHalf2x16, 2) X(PackSnorm2x16, 2) X(PackUnorm2x16, 2)                    \
  X(UnpackSnorm2x16, 2) X(UnpackUnorm2x16, 2) X(PackSnorm4x8, 4) X(PackUnorm4x8, 4)                  \
  X(UnpackSnorm4x8, 2) X(UnpackUnorm4x8, 2)                                                         \
  X(UDiv64Lo, 4) X(UDiv64Hi, 4) X(SDiv64Lo, 4) X(SDiv64Hi, 4) X(UMod64Lo, 4) X(UMod64Hi, 4)          \
  X(SRem64Lo, 4) X(SRem64Hi, 4) X(SMod64Lo, 4) X(SMod64Hi, 4) X(U64ToF, 2) X(S64ToF, 2)              \
  X(FToU64Lo, 1) X(FToU64Hi, 1) X(FToS64Lo, 1) X(FToS64Hi, 1)                                     \
  X(RoundF16, 1)                                                                                   \
  MOSAIC_IR_F64_OPS(X)

// 64-bit integers are (low, high) register pairs (lower_int64.cpp); the *64Lo /
// *64Hi ops give one half of a 64-bit result from operands (a.lo, a.hi, b.lo, b.hi).
// 8/16-bit integers are zero-extended 32-bit registers (lower_small_int.cpp);
// float16 values are float32 registers holding a half-representable value:
// RoundF16 rounds a float to the nearest half (ties to even, overflow to
// infinity, half denormals kept) and gives it back as a float (lower_float16.cpp).

// Doubles (shaderFloat64) are (low, high) register pairs as well
// (lower_float64.cpp): D* ops take the operands' words (a.lo, a.hi, b.lo, b.hi)
// and the *Lo / *Hi forms give one half of a double result (ir_eval_f64.h).
#define MOSAIC_IR_F64_OPS(X)                                                                          \
  X(DAddLo, 4) X(DAddHi, 4) X(DSubLo, 4) X(DSubHi, 4) X(DMulLo, 4) X(DMulHi, 4)                      \
  X(DDivLo, 4) X(DDivHi, 4) X(DRemLo, 4) X(DRemHi, 4) X(DModLo, 4) X(DModHi, 4)                      \
  X(DMinLo, 4) X(DMinHi, 4) X(DMaxLo, 4) X(DMaxHi, 4)                                                \
  X(DOrdEq, 4) X(DOrdNe, 4) X(DOrdLt, 4) X(DOrdLe, 4) X(DOrdGt, 4) X(DOrdGe, 4)                      \
  X(DUnordEq, 4) X(DUnordNe, 4) X(DUnordLt, 4) X(DUnordLe, 4) X(DUnordGt, 4) X(DUnordGe, 4)          \
  X(DIsNan, 2) X(DIsInf, 2)                                                                          \
  X(DFloorLo, 2) X(DFloorHi, 2) X(DCeilLo, 2) X(DCeilHi, 2) X(DTruncLo, 2) X(DTruncHi, 2)            \
  X(DRoundLo, 2) X(DRoundHi, 2) X(DRoundEvenLo, 2) X(DRoundEvenHi, 2) X(DFractLo, 2) X(DFractHi, 2)  \
  X(DSqrtLo, 2) X(DSqrtHi, 2) X(DInverseSqrtLo, 2) X(DInverseSqrtHi, 2) X(DSignLo, 2) X(DSignHi, 2)  \
  X(DFrexpMantLo, 2) X(DFrexpMantHi, 2) X(DFrexpExp, 2) X(DLdexpLo, 3) X(DLdexpHi, 3)                \
  X(DToF, 2) X(FToDLo, 1) X(FToDHi, 1) X(DToS, 2) X(DToU, 2)                                         \
  X(SToDLo, 1) X(SToDHi, 1) X(UToDLo, 1) X(UToDHi, 1)                                                \
  X(S64ToDLo, 2) X(S64ToDHi, 2) X(U64ToDLo, 2) X(U64ToDHi, 2)                                        \
  X(DToS64Lo, 2) X(DToS64Hi, 2) X(DToU64Lo, 2) X(DToU64Hi, 2)

// Operations with effects or inputs beyond their operands: X(name).
//  Load      dst = mem[space, slot, src0 (byte offset) + imm]          src1: descriptor index
//            (kPhysical: the address is src0 | src1 << 32, plus imm2)
//  Store     mem[...] = src2                                           src1: descriptor index
//  Atomic*   dst = old value; src2 value, src3 comparator (CompareExchange)
//  Builtin   dst = built-in `imm` (abi-level BuiltIn), component `imm2`
//  ArrayLength dst = (buffer size - imm) / imm2 for slot, src1 descriptor index
//  Barrier   workgroup control barrier (memory barriers are no-ops: lockstep)
//  Deriv     dst = derivative of src0 over the 2x2 quad (lanes 4q..4q+3 are
//            (x,y), (x+1,y), (x,y+1), (x+1,y+1)); imm 0: d/dx, 1: d/dy; imm2 1: fine
//  Image     sample / fetch / query / read / write / atomic through
//            abi::ImageCallbacks; imm indexes Program::images, which holds its
//            operands and its 4 result registers (too many for src[]/dst).
//            Kept by DCE; never uniform.
//  Subgroup  dst = cross-lane op of the active lanes of the lane's subgroup
//            (compiler/subgroup.h): src0 value, src1 lane operand, imm kind and
//            combining op, imm2 cluster size. Never uniform (two subgroups may
//            share a SIMD group); removable when unused.
//  Emit      geometry: imm 0 EmitVertex, 1 EndPrimitive (stream 0) for the
//            active lanes, through geometry_emit (compiler/geometry.h).
//  Load8/16  Load of 1 or 2 bytes, zero-extended; Store8/16 stores the low 1 or
//            2 bytes of src2 and no other byte. Operands as Load/Store; only in
//            explicitly laid out spaces (StorageBuffer, Uniform, PushConstant,
//            Physical), bounds-checked on the bytes they access.
//  Atomic64  a 64-bit integer atomic (compiler/atomic64.h): src0/src1 address as
//            for Load (the static offset folded in), imm slot, imm2 indexes
//            Program::atomics64 (kind, value/comparator/result pairs); src2/src3
//            repeat the value pair, dst the result's low word.
#define MOSAIC_IR_SPECIAL_OPS(X)                                                                   \
  X(Load) X(Store) X(AtomicAdd) X(AtomicSub) X(AtomicSMin) X(AtomicSMax) X(AtomicUMin) X(AtomicUMax) \
  X(AtomicAnd) X(AtomicOr) X(AtomicXor) X(AtomicExchange) X(AtomicCompareExchange)                 \
  X(Builtin) X(ArrayLength) X(Barrier) X(Deriv) X(Image) X(Subgroup) X(Emit)                      \
  X(Load8) X(Load16) X(Store8) X(Store16) X(Atomic64)

enum class Op : uint16_t {
#define MOSAIC_X(n, ...) k##n,
  MOSAIC_IR_PURE_OPS(MOSAIC_X) kFirstSpecial_,
  MOSAIC_IR_SPECIAL_OPS(MOSAIC_X)
#undef MOSAIC_X
  kCount_
};

const char* op_name(Op op);
int op_arity(Op op);  // pure ops: operand count; special ops: -1
inline bool is_pure(Op op) { return op < Op::kFirstSpecial_; }
inline bool is_atomic(Op op) { return op >= Op::kAtomicAdd && op <= Op::kAtomicCompareExchange; }
inline bool is_load(Op op) { return op == Op::kLoad || op == Op::kLoad8 || op == Op::kLoad16; }
inline bool is_store(Op op) { return op == Op::kStore || op == Op::kStore8 || op == Op::kStore16; }
inline bool is_narrow_access(Op op) { return op >= Op::kLoad8 && op <= Op::kStore16; }
// Bytes a Load/Store/atomic touches.
inline uint32_t access_bytes(Op op) {
  return op == Op::kLoad8 || op == Op::kStore8 ? 1u : op == Op::kLoad16 || op == Op::kStore16 ? 2u : 4u;
}

enum class Space : uint8_t {
  kNone,
  kStorageBuffer,  // SSBO (incl. Uniform+BufferBlock)
  kUniform,        // UBO
  kPushConstant,
  kWorkgroup,      // shared by the workgroup (tessellation: the patch's memory, abi::kMaxPatchVertices)
  kPrivate,        // per lane: Private and Function variables
  kInput,          // per lane: stage inputs, byte offset = abi slot * 4
  kOutput,         // per lane: stage outputs, byte offset = abi slot * 4
  kImage,          // image / sampler / combined descriptors (UniformConstant)
  kPhysical,       // PhysicalStorageBuffer: a 64-bit address (src0 low, src1 high word) + imm2
};

// Built-ins the IR knows, independent of SPIR-V's numbering.
enum class Builtin : uint8_t {
  kGlobalInvocationId, kLocalInvocationId, kLocalInvocationIndex, kWorkgroupId,
  kNumWorkgroups, kWorkgroupSize, kSubgroupSize, kSubgroupLocalInvocationId,
  kVertexIndex, kInstanceIndex, kFragCoord, kFrontFacing, kHelperInvocation,
  kBaseVertex, kBaseInstance, kDrawIndex,  // shaderDrawParameters: the same for every lane of a draw
  kViewIndex,                              // multiview: the view being drawn, the same for every lane
  kPrimitiveId, kInvocationId,             // geometry: gl_PrimitiveIDIn, gl_InvocationID (tessellation: gl_PrimitiveID too)
  kTessCoord, kPatchVertices,              // tessellation: gl_TessCoord, gl_PatchVerticesIn
  kCount_
};
const char* builtin_name(Builtin b);

struct Inst {
  Op op = Op::kCopy;
  Type type = Type::kI32;  // result type (Store: stored type)
  Space space = Space::kNone;
  Reg dst = kNoReg;
  Reg src[4] = {kNoReg, kNoReg, kNoReg, kNoReg};
  uint32_t imm = 0;   // see MOSAIC_IR_SPECIAL_OPS; pure ops: flags (kUnmaskedWrite)
  uint32_t imm2 = 0;
};
// Pure ops' imm: the write may ignore the execution mask, since no read can
// observe the old value of the inactive lanes (passes.h: mark_unmasked_writes).
constexpr uint32_t kUnmaskedWrite = 1;

struct RegInfo {
  Type type = Type::kI32;
  bool uniform = false;
  bool is_const = false;  // value known at compile time; never written by an Inst
  uint32_t value = 0;     // the constant's bits
};

// A region is a sequence of statements: instructions or construct nodes.
struct Stmt {
  uint32_t index : 31;
  uint32_t is_node : 1;
};
using Region = std::vector<Stmt>;

enum class NodeKind : uint8_t {
  kIf,           // cond; regions[0] then, regions[1] else
  kLoop,         // regions[0] body (from the header), regions[1] continue construct
  kSwitch,       // cond = selector; regions[i] per case in order; case_values
  kBreak,        // lanes leave construct `target` (If, Loop or Switch) and resume after it
  kContinue,     // lanes go to the continue construct of loop `target`
  kFallThrough,  // switch case falls into the next case
  kReturn,       // lanes leave the entry point
  kKill,         // OpKill / OpTerminateInvocation: lanes stop and are reported killed
  kDemote,       // OpDemoteToHelperInvocation: lanes become helpers (stores dropped)
  kUnreachable,  // lanes stop (behaviour is undefined in SPIR-V; Mosaic stops the lane)
};

struct SwitchCase {
  std::vector<uint32_t> values;  // literals selecting this case
  bool is_default = false;
  // The region's first `prologue` statements are the OpPhi copies of the edge
  // from the switch header: they run for the lanes selecting this case only,
  // not for lanes falling through from the previous case.
  uint32_t prologue = 0;
};

struct Node {
  NodeKind kind = NodeKind::kIf;
  Reg cond = kNoReg;
  uint32_t target = 0;  // Break/Continue/FallThrough: index of the construct node
  std::vector<Region> regions;
  std::vector<SwitchCase> cases;  // Switch: parallel to regions
};

// A resource the program accesses; Load/Store `imm`... name it by `slot`.
struct Binding {
  Space space = Space::kNone;
  uint32_t set = 0;
  uint32_t binding = 0;
  uint32_t array_size = 1;  // 0 = runtime array
  bool written = false;
  abi::DescriptorKind image_kind = abi::DescriptorKind::kSampledImage;  // space kImage
};

// Operands of an Image instruction. Descriptor indices select elements of the
// image's and the sampler's bindings (sampler_slot == image_slot for combined
// image samplers; ~0u when the op needs no sampler).
// kRead / kWrite / kAtomic are storage image and texel buffer accesses; the
// last two are side effects, dropped for fragment helper lanes.
enum class ImageOpKind : uint8_t { kSample, kFetch, kQuerySize, kQueryLevels, kQuerySamples, kRead, kWrite, kAtomic, kGather };
inline bool image_op_writes(ImageOpKind k) { return k == ImageOpKind::kWrite || k == ImageOpKind::kAtomic; }
struct ImageInst {
  ImageOpKind kind = ImageOpKind::kSample;
  uint32_t flags = 0;  // abi::ImageOpFlags
  abi::ImageAtomicOp atomic = abi::ImageAtomicOp::kAdd;  // kAtomic
  // kGather: the component gathered (constant in SPIR-V) and, with
  // abi::kImageGatherOffsets, the four ConstOffsets (x, y) of textureGatherOffsets.
  uint32_t component = 0;
  int32_t gather_offsets[4][2] = {};
  uint32_t image_slot = 0, sampler_slot = ~0u;
  Reg image_index = kNoReg, sampler_index = kNoReg;
  Reg coord[4] = {kNoReg, kNoReg, kNoReg, kNoReg};
  Reg lod = kNoReg;
  Reg grad_x[3] = {kNoReg, kNoReg, kNoReg}, grad_y[3] = {kNoReg, kNoReg, kNoReg};
  Reg offset[3] = {kNoReg, kNoReg, kNoReg};
  Reg dref = kNoReg;
  Reg texel[4] = {kNoReg, kNoReg, kNoReg, kNoReg};  // write: the texel; atomic: value, comparator
  Reg result[4] = {kNoReg, kNoReg, kNoReg, kNoReg};
  // Every register operand, for passes that walk uses.
  template <class F> void for_each_src(F f) const {
    f(image_index); f(sampler_index); f(lod); f(dref);
    for (int k = 0; k < 4; ++k) { f(coord[k]); f(texel[k]); }
    for (int k = 0; k < 3; ++k) { f(grad_x[k]); f(grad_y[k]); f(offset[k]); }
  }
};

// Operands of an Atomic64 instruction: `op` is an Atomic* op, or kLoad /
// kStore for OpAtomicLoad / OpAtomicStore (no result).
struct Atomic64 {
  Op op = Op::kAtomicAdd;
  Reg value[2] = {kNoReg, kNoReg}, cmp[2] = {kNoReg, kNoReg}, result[2] = {kNoReg, kNoReg};
};

// A Location-decorated stage input or output (reflection and pipeline linking).
struct InterfaceVar {
  uint32_t location = 0;
  uint32_t component = 0;
  uint32_t slots = 0;  // 32-bit words used from slot location*4+component on (4 per location)
  uint32_t components = 0;  // 32-bit words of the variable's type (maxGeometryTotalOutputComponents counts these)
  bool flat = false, no_perspective = false, centroid = false, sample = false;
};

// Geometry stage execution modes.
enum class GeometryOutputKind : uint8_t { kPoints, kLineStrip, kTriangleStrip };
struct GeometryInfo {
  uint32_t input_vertices = 0;  // 1 points, 2 lines, 4 lines adjacency, 3 triangles, 6 triangles adjacency
  GeometryOutputKind output = GeometryOutputKind::kPoints;
  uint32_t max_vertices = 0;    // OutputVertices
  uint32_t invocations = 1;     // Invocations
};

// Tessellation execution modes; either stage may declare them, the pipeline
// merges the two (0: not declared by this stage).
enum class TessDomainKind : uint8_t { kNone, kTriangles, kQuads, kIsolines };
enum class TessSpacingKind : uint8_t { kNone, kEqual, kFractionalEven, kFractionalOdd };
enum class TessOrder : uint8_t { kNone, kCw, kCcw };
struct TessInfo {
  uint32_t output_vertices = 0;  // OutputVertices
  TessDomainKind domain = TessDomainKind::kNone;
  TessSpacingKind spacing = TessSpacingKind::kNone;
  TessOrder order = TessOrder::kNone;
  bool point_mode = false;
};

struct Program {
  abi::Stage stage = abi::Stage::kCompute;
  GeometryInfo geometry;  // stage kGeometry
  TessInfo tess;          // tessellation stages
  std::vector<InterfaceVar> inputs, outputs;
  uint32_t builtin_outputs = 0;  // bit per abi output slot group: 1 Position, 2 PointSize, 4 FragDepth, 8 ClipDistance,
                                 // 16 SecondColor (Index 1), 32 CullDistance, 64 PrimitiveId, 128 Layer,
                                 // 256 ViewportIndex
  bool discards = false;         // OpKill / OpTerminateInvocation / OpDemoteToHelperInvocation
  bool reads_point_coord = false;  // gl_PointCoord (input slots abi::kSlotPointCoord)
  bool reads_primitive_id = false;  // fragment gl_PrimitiveID (input slot abi::kSlotPrimitiveId)
  bool early_fragment_tests = false;
  bool has_side_effects = false; // buffer or image stores, atomics
  std::string entry_name;
  uint32_t local_size[3] = {1, 1, 1};
  std::vector<RegInfo> regs;
  std::vector<Inst> insts;
  std::vector<Node> nodes;
  Region body;
  std::vector<Binding> bindings;   // slot -> resource
  std::vector<ImageInst> images;   // operands of Image instructions
  std::vector<Atomic64> atomics64; // operands of Atomic64 instructions
  uint32_t private_bytes = 0;      // per lane
  uint32_t shared_bytes = 0;       // per workgroup
  bool zero_shared = false;        // a Workgroup variable has a null initializer: shared memory starts zeroed
  uint32_t push_constant_bytes = 0;
  bool uses_barrier = false;

  Reg new_reg(Type t) {
    regs.push_back(RegInfo{t, false, false, 0});
    return static_cast<Reg>(regs.size() - 1);
  }
};

std::string dump(const Program& p);
// Structural checks: register indices, arities, types of constants, construct
// targets. Returns an empty string when the program is well formed.
std::string verify(const Program& p);

}  // namespace mosaic::ir
