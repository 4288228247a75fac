// Random Mosaic IR programs for differential testing of the backends: expression
// trees over every pure op, subgroup operations and derivatives, with adversarial constants (NaN, Inf, -0, denormals,
// INT_MIN), nested If/Loop/Switch with Break/Continue/FallThrough/Return, temporaries
// read only where they are defined (and body values read in loops' continue constructs), and
// loads/stores/atomics on buffers and private memory, in bounds and out of them,
// and loops of per-lane or constant trip counts (lockstep loops).
// Every loop counts towards a per-lane limit, so every program terminates.
#pragma once
#include <cstdint>

#include "compiler/ir.h"

namespace mosaic::test {

// Buffer layout the programs expect: set 0 binding 0 holds kInputWords words
// (read only); binding 1 holds kOutputSlots words per invocation: at the end
// every register an instruction wrote (up to kOutputSlots) is stored there.
constexpr uint32_t kInputWords = 256;
constexpr uint32_t kOutputSlots = 256;

// A compute program of `invocations` lanes (local_size x).
ir::Program random_program(uint32_t seed, uint32_t invocations);

}  // namespace mosaic::test
