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
  std::vector<uint32_t> builtin;   // [(builtin * 4 + component) * L + lane]
  const uint32_t* const* inputs = nullptr;  // graphics stages: abi slot -> lanes
  uint32_t* const* outputs = nullptr;
  abi::GeometryOutput* geometry = nullptr;  // geometry stage: EmitVertex's sink
  uint8_t* shared = nullptr;
  uint32_t shared_size = 0;
  uint64_t steps = 0;
  uint64_t max_steps = 0;
  bool over_budget = false;  // the budget ran out, or res.cancel was set

  State(const ir::Program& prog, const abi::Resources& r) : p(prog), res(r) {}
  uint32_t* reg(ir::Reg r) { return r == ir::kNoReg ? zero.data() : &regs[size_t(r) * lanes]; }
  uint8_t* mask(uint32_t node, uint32_t which) { return &node_mask[(size_t(node) * 4 + which) * lanes]; }
  void set_builtin(ir::Builtin b, uint32_t comp, uint32_t lane, uint32_t v) {
    builtin[(size_t(b) * 4 + comp) * lanes + lane] = v;
  }
  // Allocates per-run storage for `lanes` lanes and fills constant registers.
  void init(uint32_t lane_count, uint32_t simd_width, uint64_t budget);
};

// interp_memory.cpp
void exec_memory(State& s, const ir::Inst& in, const uint8_t* mask);
// interp_image.cpp
void exec_image(State& s, const ir::Inst& in, const uint8_t* mask);
// interp_subgroup.cpp
void exec_subgroup(State& s, const ir::Inst& in, const uint8_t* mask);
// interp.cpp: runs the program body under `mask` (L bytes); false when over budget.
bool run_body(State& s, uint8_t* mask);

}  // namespace mosaic::interp
