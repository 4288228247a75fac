// The reference interpreter: executes Mosaic IR one instruction at a time over
// all active lanes (structure of arrays, lanes innermost). It is the oracle the
// JIT is tested against, so it favours obviousness over speed.
//
// Workgroups and barriers. A compute workgroup of N <= 1024 invocations is
// ceil(N/W) SIMD groups of W lanes. The interpreter runs them *in lockstep*:
// every instruction executes for all groups (L = ceil(N/W)*W lanes) before the
// next one starts. Vulkan requires OpControlBarrier to be reached in
// workgroup-uniform control flow, so when lockstep execution reaches a barrier
// every invocation has finished everything before it: the barrier is a no-op,
// and so are memory barriers (one thread, coherent memory). The JIT, which
// keeps one SIMD group per native call, instead runs the groups as coroutines
// that suspend at each Barrier instruction (Program::uses_barrier says whether
// any exists) and resumes them in group order (jit/jit_codegen_coro.cpp);
// with no barrier it runs the groups one after the other. Both orders give the
// same results for every race-free shader, which is all Vulkan defines.
#pragma once
#include <cstdint>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"
#include "compiler/status.h"

namespace mosaic::interp {

struct Limits {
  // Instructions executed per SIMD group, summed; exceeding it stops the
  // workgroup with kRuntimeLimit instead of hanging on an endless loop.
  uint64_t max_steps = uint64_t(1) << 34;
};

Status run_workgroup(const ir::Program& p, uint32_t simd_width, const abi::Resources& res,
                     const abi::ComputeWorkgroup& wg, const Limits& limits = {});

// Runs one SIMD group of a vertex or fragment program (lanes = g.lane_count).
// Live and helper lanes execute; helpers write no outputs or memory. On
// return g.killed_mask has the live lanes that were killed or demoted.
Status run_simd_group(const ir::Program& p, const abi::Resources& res, abi::SimdGroup& g, const Limits& limits = {});

}  // namespace mosaic::interp
