// Loops whose active lanes all run every iteration together (passes.h:
// lockstep_loops).
//
// A loop is in lockstep when every way out of an iteration for some lanes
// (Break or Continue to it, a jump to an enclosing construct, Return, Kill,
// Unreachable) sits only under Ifs and Switches whose conditions have the
// same value in every active lane: then every lane that enters the loop runs
// each iteration, and all leave at once. Whether a condition is the same in
// every lane is decided under that very assumption (an induction over the
// iterations): a register is the same in all lanes (`same` below) if it is a
// constant or uniform, or if it is written only
//  - by pure ops directly in the loop's body or continue construct (which,
//    in lockstep, run for all lanes or for none) from such registers, and
//  - at most once outside the loop, by a pure op of such operands directly
//    before the loop in the region holding it (every lane entering the loop
//    ran it in the same run of that region);
// or (a temporary) written once, directly in the body or continue construct,
// from such registers, and read in the loop only later in that same region.
// `for (int i = 0; i < 64; ++i)` is the case this is for: i is a phi of a
// constant and of i + 1, so the exit's condition is the same in every lane.
#include <vector>

#include "compiler/passes.h"

namespace mosaic::ir {

namespace {

constexpr uint32_t kNone = ~0u;

struct Where {
  uint32_t node = kNone;  // the construct whose region holds the statement; kNone: the body
  uint32_t region = 0;
  uint32_t index = 0;
};

struct Analysis {
  const Program& p;
  std::vector<Where> inst_at, node_at;
  std::vector<std::vector<uint32_t>> writers;  // register -> instructions writing it

  explicit Analysis(const Program& prog) : p(prog) {
    inst_at.assign(p.insts.size(), Where{kNone, kNone, 0});
    node_at.assign(p.nodes.size(), Where{kNone, kNone, 0});
    writers.resize(p.regs.size());
    place(p.body, kNone, 0);
    for (uint32_t i = 0; i < p.insts.size(); ++i) {
      const Inst& in = p.insts[i];
      auto add = [&](Reg r) {
        if (r != kNoReg && r < writers.size()) writers[r].push_back(i);
      };
      add(in.dst);
      if (in.op == Op::kImage && in.imm < p.images.size())
        for (Reg x : p.images[in.imm].result) add(x);
      if (in.op == Op::kAtomic64 && in.imm2 < p.atomics64.size())
        for (Reg x : p.atomics64[in.imm2].result) add(x);
    }
  }

  void place(const Region& r, uint32_t node, uint32_t k) {
    for (uint32_t i = 0; i < r.size(); ++i) {
      const Where w{node, k, i};
      if (!r[i].is_node) {
        inst_at[r[i].index] = w;
        continue;
      }
      node_at[r[i].index] = w;
      const Node& n = p.nodes[r[i].index];
      for (uint32_t s = 0; s < n.regions.size(); ++s) place(n.regions[s], r[i].index, s);
    }
  }

  // Whether construct `n` lies inside loop `loop` (not the loop itself).
  bool within(uint32_t n, uint32_t loop) const {
    for (uint32_t k = node_at[n].node; k != kNone; k = node_at[k].node)
      if (k == loop) return true;
    return false;
  }
  bool inst_within(uint32_t i, uint32_t loop) const {
    const uint32_t owner = inst_at[i].node;
    return owner == loop || (owner != kNone && within(owner, loop));
  }
  uint32_t part(const Where& w) const {  // switch cases: prologue 0, the rest 1
    if (w.node == kNone || p.nodes[w.node].kind != NodeKind::kSwitch) return 0;
    const Node& n = p.nodes[w.node];
    return w.region < n.cases.size() && n.cases[w.region].prologue && w.index >= n.cases[w.region].prologue ? 1 : 0;
  }

  // The lanes jumping from a statement inside `loop` leave the iteration
  // (rather than a construct inside it).
  bool leaves(const Node& j, uint32_t loop) const {
    switch (j.kind) {
      case NodeKind::kBreak:
      case NodeKind::kFallThrough:
      case NodeKind::kContinue:  // to the loop itself too: those lanes skip the rest of the body
        return j.target >= p.nodes.size() || j.target == loop || !within(j.target, loop);
      case NodeKind::kReturn:
      case NodeKind::kKill:
      case NodeKind::kUnreachable: return true;
      default: return false;
    }
  }

  // Exits of `loop` in `r` (regions of constructs below it): each must sit
  // under Ifs/Switches of `same` conditions only. Sets `found` when r holds one.
  bool exits_ok(const Region& r, uint32_t loop, bool on_same_path, const std::vector<uint8_t>& same, bool& found) const {
    for (Stmt s : r) {
      if (!s.is_node) continue;
      const Node& n = p.nodes[s.index];
      if (leaves(n, loop)) {
        found = true;
        if (!on_same_path) return false;
        continue;
      }
      const bool selection = n.kind == NodeKind::kIf || n.kind == NodeKind::kSwitch;
      const bool path = on_same_path && selection && n.cond != kNoReg && n.cond < same.size() && same[n.cond];
      for (const Region& sub : n.regions)
        if (!exits_ok(sub, loop, path, same, found)) return false;
    }
    return true;
  }

  // The registers that hold one value in all lanes while `loop` runs in lockstep.
  std::vector<uint8_t> same_values(uint32_t loop) const {
    const Where at = node_at[loop];
    std::vector<uint8_t> same(p.regs.size(), 0);
    std::vector<uint8_t> candidate(p.regs.size(), 0);
    for (Reg r = 0; r < p.regs.size(); ++r) {
      if (p.regs[r].is_const || p.regs[r].uniform) {
        same[r] = 1;
        continue;
      }
      uint32_t outside = 0, inside = 0;
      bool ok = !writers[r].empty();
      for (uint32_t i : writers[r]) {
        const Inst& in = p.insts[i];
        const Where w = inst_at[i];
        if (!is_pure(in.op) || in.dst != r || w.region == kNone) { ok = false; break; }
        if (w.node == loop) { ++inside; continue; }
        if (inst_within(i, loop)) { ok = false; break; }  // under a construct inside the loop
        // Outside: directly before the loop, in its region and switch part.
        ok = ok && w.node == at.node && w.region == at.region && w.index < at.index && part(w) == part(at);
        ++outside;
      }
      if (!ok || outside > 1) continue;
      if (outside == 0 && !(inside == 1 && temporary(r, loop))) continue;
      candidate[r] = 1;
      same[r] = 1;
    }
    // Optimistic start, then drop what reads a register not known the same.
    bool changed = true;
    while (changed) {
      changed = false;
      for (Reg r = 0; r < p.regs.size(); ++r) {
        if (!candidate[r] || !same[r]) continue;
        for (uint32_t i : writers[r]) {
          const Inst& in = p.insts[i];
          for (int k = 0; k < op_arity(in.op); ++k)
            if (in.src[k] == kNoReg || in.src[k] >= same.size() || !same[in.src[k]]) {
              same[r] = 0;
              changed = true;
            }
          if (!same[r]) break;
        }
      }
    }
    return same;
  }

  // Whether statement s reads r (anywhere inside it).
  bool reads(Stmt s, Reg r) const {
    if (!s.is_node) {
      const Inst& in = p.insts[s.index];
      for (Reg x : in.src)
        if (x == r) return true;
      bool hit = in.op == Op::kAtomic64;  // its operands live in a side table: conservative
      if (in.op == Op::kImage && in.imm < p.images.size()) p.images[in.imm].for_each_src([&](Reg x) { hit = hit || x == r; });
      return hit;
    }
    const Node& n = p.nodes[s.index];
    if (n.cond == r) return true;
    for (const Region& q : n.regions)
      for (Stmt t : q)
        if (reads(t, r)) return true;
    return false;
  }

  // r's one writer is directly in `loop`'s region k at index i; every read of
  // r inside the loop follows it in that region (so reads see this iteration's
  // value, or run for no lane).
  bool temporary(Reg r, uint32_t loop) const {
    const Where w = inst_at[writers[r][0]];
    const Node& l = p.nodes[loop];
    for (uint32_t k = 0; k < l.regions.size(); ++k)
      for (uint32_t i = 0; i < l.regions[k].size(); ++i)
        if (!(k == w.region && i > w.index) && reads(l.regions[k][i], r)) return false;
    return true;
  }
};

}  // namespace

std::vector<LockstepLoop> lockstep_loops(const Program& p) {
  Analysis a(p);
  std::vector<LockstepLoop> out(p.nodes.size());
  for (uint32_t n = 0; n < p.nodes.size(); ++n) {
    const Node& l = p.nodes[n];
    if (l.kind != NodeKind::kLoop || l.regions.empty() || a.node_at[n].region == kNone) continue;
    const std::vector<uint8_t> same = a.same_values(n);
    bool ok = true;
    for (const Region& r : l.regions) {
      bool found = false;
      ok = ok && a.exits_ok(r, n, true, same, found);
    }
    if (!ok) continue;
    out[n].lockstep = true;
    // The first statement of the continue construct that may end the iteration.
    out[n].continue_exit = l.regions.size() > 1 ? uint32_t(l.regions[1].size()) : 0;
    if (l.regions.size() > 1)
      for (uint32_t i = 0; i < l.regions[1].size(); ++i) {
        bool found = false;
        a.exits_ok(Region{l.regions[1][i]}, n, true, same, found);
        if (found) {
          out[n].continue_exit = i;
          break;
        }
      }
  }
  return out;
}

}  // namespace mosaic::ir
