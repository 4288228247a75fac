// The LLVM JIT backend (DESIGN §4): Mosaic IR compiled to native SIMD code,
// one SIMD group of W lanes per call, values as <W x i32>, execution masks as
// <W x i1>. It reproduces the reference interpreter bit for bit; programs it
// cannot compile stay on the interpreter. Compute programs with workgroup
// barriers run one coroutine per SIMD group (jit_codegen_coro.cpp).
// This header has no LLVM types, so the rest of the build does not see LLVM.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"
#include "compiler/status.h"

namespace mosaic::jit {

struct Frame;  // jit_frame.h: what generated code reads and writes
using GroupFn = int32_t (*)(Frame* frame);

// Native code for one program at one SIMD width; shared through the cache.
class Code {
 public:
  virtual ~Code() = default;
  GroupFn fn = nullptr;
  uint32_t width = 8;
  uint32_t builtins_used = 0;  // bit per ir::Builtin the program reads: the rest is not filled in
  bool uses_private = false;
  // What a pipeline cache keeps: the relocatable object file the code was
  // linked from, then its function's name and one byte of the name's length.
  std::shared_ptr<const std::string> object;
};

// A Code with the width, built-ins and private-memory use that compile()
// gives `p`, and no machine code: what a fused routine's glue depends on
// (compile_fused_fragment reads these, not the function), so the glue can be
// compiled while the program is.
std::shared_ptr<const Code> code_shape(const ir::Program& p, uint32_t simd_width);

// Everything the machine code depends on, as bytes: the program, the width,
// the host CPU and its features, the LLVM version and this build. Equal keys:
// interchangeable object files (pipeline caches persist them by this key).
std::string code_key(const ir::Program& p, uint32_t simd_width);

// Compiles `p` for `simd_width` lanes, or returns live code of an identical
// program and width, or links `object` (an object file a pipeline cache kept
// for code_key(p, simd_width)) without compiling; an object that does not
// link is ignored. kUnsupported: the caller keeps the interpreter.
Status compile(const ir::Program& p, uint32_t simd_width, std::shared_ptr<const Code>& out,
               std::shared_ptr<const std::string> object = nullptr);

// A fused fragment routine (shader_abi.h) around `shader`, the code of the
// fragment program `p` at state.simd_width; kUnsupported for a state it does
// not take. The routine keeps the code alive; `p` must outlive it.
Status compile_fused_fragment(std::shared_ptr<const Code> shader, const ir::Program& p, uint64_t max_steps,
                              const abi::FusedFragmentState& state, std::shared_ptr<const abi::FusedFragment>& out);

// A fused vertex routine (shader_abi.h) around `shader`, the code of the
// vertex program `p` at state.simd_width; kUnsupported for a state it does
// not take. The routine keeps the code alive; `p` must outlive it.
Status compile_fused_vertex(std::shared_ptr<const Code> shader, const ir::Program& p, uint64_t max_steps,
                            const abi::FusedVertexState& state, std::shared_ptr<const abi::FusedVertex>& out);

// Whether the JIT is the backend: MOSAIC_BACKEND=interp|jit (default jit).
bool enabled();

// Entry points with the interpreter's contracts (interp.h).
Status run_workgroup(const Code& code, const ir::Program& p, const abi::Resources& res,
                     const abi::ComputeWorkgroup& wg, uint64_t max_steps);
Status run_simd_group(const Code& code, const ir::Program& p, const abi::Resources& res, abi::SimdGroup& g,
                      uint64_t max_steps);

}  // namespace mosaic::jit
