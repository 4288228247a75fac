// Internal: the interpreter's per-run state, shared by interp_*.cpp.
#pragma once
#include <vector>

#include "compiler/interp.h"

namespace mosaic::interp {

struct State {
  const ir::Program& p;
  const abi::Resources& res;
  uint32_t lanes = 0;  // L: all SIMD groups of the workgroup side by side
  uint32_t width = 8;  // W
  std::vector<uint32_t> regs;      // regs[reg * L + lane]
  std::vector<uint32_t> priv;      // private memory, SoA: [word * L + lane]
  std::vector<uint8_t> node_mask;  // 4 masks of L lanes per construct node
  std::vector<uint8_t> helper;     // demoted lanes (stores are dropped)
  std::vector<uint8_t> killed;
  std::vector<uint32_t> zero;      // L zero words, for absent operands
  std::vector<uint32_t> builtin;   // [(builtin * 3 + component) * L + lane]
  uint8_t* shared = nullptr;
  uint32_t shared_size = 0;
  uint64_t steps = 0;
  uint64_t max_steps = 0;
  bool over_budget = false;

  State(const ir::Program& prog, const abi::Resources& r) : p(prog), res(r) {}
  uint32_t* reg(ir::Reg r) { return r == ir::kNoReg ? zero.data() : &regs[size_t(r) * lanes]; }
  uint8_t* mask(uint32_t node, uint32_t which) { return &node_mask[(size_t(node) * 4 + which) * lanes]; }
};

// interp_memory.cpp
void exec_memory(State& s, const ir::Inst& in, const uint8_t* mask);

}  // namespace mosaic::interp
