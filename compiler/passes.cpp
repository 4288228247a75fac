// Constant folding, dead-code elimination and uniformity analysis.
#include <functional>

#include "compiler/ir_eval.h"
#include "compiler/passes.h"

namespace mosaic::ir {

namespace {
std::vector<uint32_t> count_defs(const Program& p) {
  std::vector<uint32_t> defs(p.regs.size(), 0);
  for (const Inst& in : p.insts)
    if (in.dst != kNoReg) ++defs[in.dst];
  return defs;
}
bool has_effect(const Inst& in) {
  // Image ops are kept although they only read: their results live in the
  // side table (Program::images), which DCE does not track.
  return !is_pure(in.op) && !is_load(in.op) && in.op != Op::kBuiltin && in.op != Op::kArrayLength && in.op != Op::kDeriv &&
         in.op != Op::kSubgroup;
}

void drop_insts(Program& p, const std::vector<uint8_t>& dead) {
  for_each_region(p, [&](Region& r) {
    size_t w = 0;
    for (Stmt s : r)
      if (s.is_node || !dead[s.index]) r[w++] = s;
    r.resize(w);
  });
}
}  // namespace

uint32_t fold_constants(Program& p) {
  std::vector<uint32_t> defs = count_defs(p);
  std::vector<uint8_t> dead(p.insts.size(), 0);
  uint32_t folded = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (size_t i = 0; i < p.insts.size(); ++i) {
      Inst& in = p.insts[i];
      if (dead[i] || !is_pure(in.op) || in.dst == kNoReg || defs[in.dst] != 1) continue;
      int n = op_arity(in.op);
      uint32_t v[4] = {0, 0, 0, 0};
      bool all = true;
      for (int k = 0; k < n; ++k) {
        if (in.src[k] == kNoReg || !p.regs[in.src[k]].is_const) { all = false; break; }
        v[k] = p.regs[in.src[k]].value;
      }
      if (!all) continue;
      RegInfo& r = p.regs[in.dst];
      r.is_const = true;
      r.uniform = true;
      r.value = eval::pure(in.op, v[0], v[1], v[2], v[3]);
      dead[i] = 1;
      ++folded;
      changed = true;
    }
  }
  drop_insts(p, dead);
  return folded;
}

uint32_t eliminate_dead_code(Program& p) {
  std::vector<uint8_t> live_reg(p.regs.size(), 0);
  std::vector<uint8_t> live_inst(p.insts.size(), 0);
  for (const Node& n : p.nodes)
    if (n.cond != kNoReg) live_reg[n.cond] = 1;
  // Instructions reachable from the tree only (folded ones are gone).
  std::vector<uint32_t> order;
  for_each_region(p, [&](Region& r) {
    for (Stmt s : r)
      if (!s.is_node) order.push_back(s.index);
  });
  bool changed = true;
  while (changed) {
    changed = false;
    for (uint32_t i : order) {
      const Inst& in = p.insts[i];
      if (live_inst[i]) continue;
      if (has_effect(in) || (in.dst != kNoReg && live_reg[in.dst])) {
        live_inst[i] = 1;
        changed = true;
        for (Reg s : in.src)
          if (s != kNoReg) live_reg[s] = 1;
        if (in.op == Op::kImage)
          p.images[in.imm].for_each_src([&](Reg s) { if (s != kNoReg) live_reg[s] = 1; });
        if (in.op == Op::kAtomic64)  // the comparator pair lives in the side table (src2/src3: the value)
          for (Reg s : p.atomics64[in.imm2].cmp)
            if (s != kNoReg) live_reg[s] = 1;
      }
    }
  }
  std::vector<uint8_t> dead(p.insts.size(), 0);
  uint32_t removed = 0;
  for (uint32_t i : order)
    if (!live_inst[i]) { dead[i] = 1; ++removed; }
  drop_insts(p, dead);
  return removed;
}

uint32_t eliminate_unread_outputs(Program& p, const std::vector<uint8_t>& live_slots) {
  std::vector<uint8_t> dead(p.insts.size(), 0);
  uint32_t removed = 0;
  for (size_t i = 0; i < p.insts.size(); ++i) {
    const Inst& in = p.insts[i];
    if (in.op != Op::kStore || in.space != Space::kOutput) continue;
    if (in.src[0] != kNoReg && !p.regs[in.src[0]].is_const) continue;  // dynamic index: keep
    uint32_t slot = (in.imm2 + (in.src[0] == kNoReg ? 0 : p.regs[in.src[0]].value)) / 4;
    if (slot >= abi::kSlotPosition) continue;
    if (slot < live_slots.size() && live_slots[slot]) continue;
    dead[i] = 1;
    ++removed;
  }
  drop_insts(p, dead);
  std::vector<InterfaceVar> kept;
  for (const InterfaceVar& v : p.outputs) {
    bool any = false;
    for (uint32_t k = 0; k < v.slots; ++k) {
      uint32_t slot = v.location * 4 + v.component + k;
      any = any || (slot < live_slots.size() && live_slots[slot]);
    }
    if (any) kept.push_back(v);
  }
  p.outputs = std::move(kept);
  eliminate_dead_code(p);
  return removed;
}

void analyze_uniformity(Program& p) {
  std::vector<uint32_t> defs = count_defs(p);
  for (RegInfo& r : p.regs) r.uniform = r.is_const;
  // Walk the tree tracking whether control flow is uniform; iterate because
  // loop-carried values are seen before their definitions.
  bool changed = true;
  std::function<void(const Region&, bool)> walk = [&](const Region& r, bool uniform_cf) {
    for (Stmt s : r) {
      if (s.is_node) {
        const Node& n = p.nodes[s.index];
        bool u = uniform_cf && (n.cond == kNoReg || p.regs[n.cond].uniform);
        if (n.kind == NodeKind::kLoop) u = false;  // exits may be divergent: conservative
        for (const Region& sub : n.regions) walk(sub, u);
        continue;
      }
      const Inst& in = p.insts[s.index];
      if (in.dst == kNoReg || p.regs[in.dst].uniform || defs[in.dst] != 1 || !uniform_cf) continue;
      bool u = false;
      if (is_pure(in.op)) {
        u = true;
        for (int k = 0; k < op_arity(in.op); ++k) u = u && in.src[k] != kNoReg && p.regs[in.src[k]].uniform;
      } else if (in.op == Op::kBuiltin) {
        auto b = static_cast<Builtin>(in.imm);
        u = b == Builtin::kWorkgroupId || b == Builtin::kNumWorkgroups || b == Builtin::kWorkgroupSize || b == Builtin::kSubgroupSize ||
            b == Builtin::kBaseVertex || b == Builtin::kBaseInstance || b == Builtin::kDrawIndex ||
            b == Builtin::kViewIndex || b == Builtin::kPatchVertices;
      } else if (is_load(in.op) && (in.space == Space::kUniform || in.space == Space::kPushConstant)) {
        u = (in.src[0] == kNoReg || p.regs[in.src[0]].uniform) && (in.src[1] == kNoReg || p.regs[in.src[1]].uniform);
      }
      if (u) { p.regs[in.dst].uniform = true; changed = true; }
    }
  };
  while (changed) {
    changed = false;
    walk(p.body, true);
  }
}

}  // namespace mosaic::ir
