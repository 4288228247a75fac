// Internal: the frame a JIT-compiled SIMD group runs against, and the runtime
// thunks the generated code calls for what is not worth inlining (rare pure
// ops, dynamic memory addressing, atomics, images). Plain C++: both the code
// generator (for field offsets and thunk addresses) and the runtime include it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"

namespace mosaic::jit {

struct BufferSpan {
  uint8_t* data = nullptr;
  uint64_t size = 0;
};
// An image binding's span (resolve_buffers): `data` is element 0's image
// handle, `size` its sampler handle, read by the inline sampler as the
// abi::InlineImage and abi::InlineSampler they begin with (never null: a
// kNone one stands in for what is unbound).
inline BufferSpan image_span(const void* image, const void* sampler) {
  return {static_cast<uint8_t*>(const_cast<void*>(image)), uint64_t(reinterpret_cast<uintptr_t>(sampler))};
}

// One SIMD group's view of the world. Lanes are SoA: arrays of W words.
struct Frame {
  const ir::Program* program = nullptr;
  const abi::Resources* res = nullptr;
  const BufferSpan* buffers = nullptr;      // per binding slot: its descriptor element 0
  const uint32_t* builtins = nullptr;       // [(builtin * 4 + component) * W + lane]
  const uint32_t* const* inputs = nullptr;  // graphics: abi slot -> lanes (nullptr reads 0)
  uint32_t* const* outputs = nullptr;
  abi::GeometryOutput* geometry = nullptr;  // geometry: EmitVertex's sink
  uint8_t* shared = nullptr;                // compute: workgroup memory
  uint64_t shared_size = 0;
  uint32_t* priv = nullptr;                 // private memory [word * W + lane], zeroed
  const uint8_t* push = nullptr;
  uint64_t push_size = 0;
  uint64_t steps_left = 0;  // instruction budget, shared by the groups of a workgroup
  const uint32_t* cancel = nullptr;  // abi::Resources::cancel's word (never null), polled per loop iteration
  uint32_t exec_mask = 0;   // in: lanes that run (live or helper)
  uint32_t helper_mask = 0; // in: helper lanes; out: helpers including demoted lanes
  uint32_t killed_mask = 0; // out: lanes that executed OpKill
  // Programs with workgroup barriers (a coroutine per SIMD group, jit_codegen.cpp):
  void* coro = nullptr;       // the suspended coroutine's handle; nullptr: not started
  void* coro_slot = nullptr;  // the runtime's memory for its coroutine frame (mosaic_jit_coro_frame)
  int32_t status = 0;         // out: a kGroup* code, kGroupAtBarrier while suspended
};

class Code;
// jit_runtime.cpp, also for the fused fragment routines (jit_fused.cpp):
// element 0 of every buffer binding, a Frame before its lanes are set, and
// the rows of the built-ins `code` reads for group `g` ([(builtin * 4 + component) * W + lane]).
void resolve_buffers(const ir::Program& p, const abi::Resources& res, BufferSpan* out);
Frame base_frame(const ir::Program& p, const abi::Resources& res, const BufferSpan* buffers, uint64_t max_steps);
void set_group_builtins(const Code& code, const abi::SimdGroup& g, uint32_t helper_mask, uint32_t* builtins);

// A graphics SIMD group call's Frame with what it points to, on the caller's
// stack (thread-locals cost a __tls_get_addr each in a shared library): the
// program's buffer spans (past 32 bindings a per-thread vector), the rows of
// the built-ins (only those the code reads get written, nothing is cleared),
// and zeroed private memory. Shared by run_simd_group and the fused fragment
// routines; not copyable (the Frame points into it).
struct GroupFrame {
  static constexpr size_t kStackBindings = 32;
  alignas(BufferSpan) unsigned char stack_buffers[sizeof(BufferSpan) * kStackBindings];  // resolve_buffers fills it
  alignas(64) uint32_t builtins[size_t(ir::Builtin::kCount_) * 4 * abi::kMaxSimdWidth];
  Frame frame;
  GroupFrame(const Code& code, const ir::Program& p, const abi::Resources& res, uint64_t max_steps);
  GroupFrame(const GroupFrame&) = delete;
  GroupFrame& operator=(const GroupFrame&) = delete;
};

// What a fused routine (jit_fused.cpp, jit_fused_vertex.cpp) keeps besides
// its ABI entry: the shader's code, the routine's own module, the program and
// the step budget of each group.
struct FusedCode {
  std::shared_ptr<const Code> shader, glue;
  const ir::Program* program = nullptr;
  uint64_t max_steps = 0;
};

// Return codes of a compiled group function.
constexpr int32_t kGroupOk = 0;
constexpr int32_t kGroupOverBudget = 1;
constexpr int32_t kGroupAtBarrier = 2;  // suspended at a barrier: call again to resume

// The distinct registers an Image instruction names (kNoReg excluded), which
// identify its code in the cache key. The image area holds kMaxImageRegs
// slots of W words: operand i (compiler/image_call.h's ImageOperand) in slot i.
constexpr uint32_t kMaxImageRegs = 25;
inline uint32_t image_regs(const ir::ImageInst& ii, ir::Reg out[kMaxImageRegs]) {
  uint32_t n = 0;
  auto add = [&](ir::Reg r) {
    if (r == ir::kNoReg) return;
    for (uint32_t i = 0; i < n; ++i)
      if (out[i] == r) return;
    out[n++] = r;
  };
  ii.for_each_src(add);
  for (int k = 0; k < 4; ++k) add(ii.result[k]);
  return n;
}

// Thunks (jit_runtime.cpp). All lane arrays hold W words.
extern "C" {
// d[l] = op(a[l], b[l], c[l], e[l]) for every lane, with ir_eval.h's semantics.
void mosaic_jit_pure(uint32_t op, uint32_t width, uint32_t* d, const uint32_t* a, const uint32_t* b,
                     const uint32_t* c, const uint32_t* e);
// A Load/Store/Atomic/ArrayLength with the interpreter's exact bounds rules,
// for lanes in `mask`; `helper` lanes do not write. d holds the old dst lanes.
void mosaic_jit_memory(Frame* f, uint32_t width, uint32_t inst, uint32_t mask, uint32_t helper, uint32_t* d,
                       const uint32_t* off, const uint32_t* desc, const uint32_t* val, const uint32_t* cmp);
// An Atomic64 instruction (compiler/atomic64.h) for the lanes in `mask`; `area`
// holds 8 slots of W words: offset, descriptor, value lo/hi, comparator lo/hi
// in, result lo/hi out.
void mosaic_jit_atomic64(Frame* f, uint32_t width, uint32_t inst, uint32_t mask, uint32_t helper, uint32_t* area);
// An Image instruction; `area` holds its operands by position (ImageOperand), W words each.
// `helpers`: fragment helper (and demoted) lanes, whose image writes and atomics call_image drops.
void mosaic_jit_image(Frame* f, uint32_t width, uint32_t image, uint32_t mask, uint32_t helpers, uint32_t* area);
// A Subgroup instruction (compiler/subgroup.h) for the lanes in `mask`.
void mosaic_jit_subgroup(uint32_t imm, uint32_t imm2, uint32_t width, uint32_t mask, uint32_t* d, const uint32_t* a,
                         const uint32_t* b);
// An Emit instruction (compiler/geometry.h) for the lanes in `mask`.
void mosaic_jit_emit(Frame* f, uint32_t kind, uint32_t width, uint32_t mask);
// Memory for a SIMD group's coroutine frame: `size` bytes aligned to `align`,
// from f->coro_slot, which the runtime reuses from workgroup to workgroup.
void* mosaic_jit_coro_frame(Frame* f, uint64_t size, uint64_t align);
}

}  // namespace mosaic::jit
