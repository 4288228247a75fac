// IR passes. Each keeps the program valid for ir::verify.
#pragma once
#include "compiler/ir.h"

namespace mosaic::ir {

// Pure instructions whose operands are all constants become constant
// registers (evaluated with ir_eval.h, the interpreter's own semantics).
// Returns the number of instructions folded.
uint32_t fold_constants(Program& p);

// Removes pure instructions whose results are never used, transitively.
// Roots: stores, atomics, barriers and the conditions of constructs. (Output
// stores of a graphics stage whose location the next stage does not read are
// the roots a pipeline-aware caller will drop before this pass.)
uint32_t eliminate_dead_code(Program& p);

// Pipeline linking (DESIGN §4, §5): stores to output slots the next stage
// does not read (live_slots[slot] == 0, abi slot numbering) are removed,
// then dead-code elimination drops everything that only computed them.
// Built-in output slots are kept. Returns the number of stores removed.
uint32_t eliminate_unread_outputs(Program& p, const std::vector<uint8_t>& live_slots);

// Sets RegInfo::uniform: constants, workgroup-uniform built-ins, loads of
// uniform addresses from uniform/push-constant memory, and pure results of
// uniform operands computed in uniform control flow.
void analyze_uniformity(Program& p);

// Sets kUnmaskedWrite in the imm of the pure instructions whose write needs
// no execution mask: the only writer of a register that is read only later in
// the same region (or in the continue construct of the loop whose body that
// is, when no Continue precedes the write), and by no cross-lane operation
// (write_masks.cpp). Both backends honour the flag, so they still agree bit
// for bit. Returns the number of instructions marked; conservative: a
// program without the marks runs the same.
uint32_t mark_unmasked_writes(Program& p);

// Per construct node: whether it is a loop whose lanes run in lockstep (every
// lane entering it runs every iteration and all leave together: its exits sit
// under conditions with one value in all lanes, lockstep_loops.cpp), and then
// the index of the first statement of its continue construct that holds an
// exit (its size when none does).
struct LockstepLoop {
  bool lockstep = false;
  uint32_t continue_exit = 0;
};
std::vector<LockstepLoop> lockstep_loops(const Program& p);

// Per register: 1 when no result can tell one NaN in it from another, so an
// op writing it need not make its NaN results canonical (nan_payloads.cpp):
// every reader gives a NaN (canonical) or the same result for any NaN operand,
// or passes the value on to such a register. The JIT skips the canonical NaN
// of the ops writing such a register; the interpreter keeps it, and both still
// write the same bits everywhere a result can see.
std::vector<uint8_t> unobserved_nan_payloads(const Program& p);

// Applies f(region) to every region, outermost first.
template <class F> void for_each_region(Program& p, F&& f) {
  f(p.body);
  for (size_t i = 0; i < p.nodes.size(); ++i)
    for (Region& r : p.nodes[i].regions) f(r);
}

}  // namespace mosaic::ir
