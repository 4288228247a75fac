// Which register writes need the execution mask (passes.h: mark_unmasked_writes).
//
// A write of r under mask m keeps the old value of the lanes outside m; that
// costs a load and a select per write in the JIT and a lane test in the
// interpreter. It is only needed when some later read can see those lanes'
// old value. The rule used here, for a pure instruction P that is r's only
// writer, directly in region R at index i:
//  - every read of r lies in R after i (directly or inside a construct
//    there), in the same part of a switch case (prologue or rest, since lanes
//    falling through join between them). Within one run of R the mask only
//    shrinks, so every lane reading r there was active at P in the same run,
//    and P is not run again before the read;
//  - or, when R is a loop body, in the loop's continue construct, provided no
//    Continue to that loop can come before P (the lanes re-joining there all
//    passed P in this iteration);
//  - and no cross-lane operation reads r (derivatives read the quad's other
//    lanes whatever their mask; subgroup and image operands are treated the
//    same way, conservatively).
// Everything else (several writers: phis; reads after a construct, at the
// next iteration, before P) keeps the mask, with one more case: a pure write
// directly in the continue construct of a loop in lockstep (lockstep_loops.cpp),
// before anything there that can end the iteration, whatever the register's
// other writers (the phi copies of `for (int i = 0; i < 64; ++i)`). The
// continue construct runs only when some lane reaches it (both backends skip
// it otherwise), so then every lane that entered the loop is active there; the
// write may take the others as well provided the register is also written
// directly before the loop in its region (the phi's entry copy: a lane that
// skipped an earlier run of the loop gets a fresh value before this one),
// every read of it is in the loop or later in the loop's own run of its region
// (as above, with the loop's position for P's), and none is cross-lane: only
// lanes that entered the loop read it. Unmasked lanes then hold values no lane can observe, so both
// backends give the same results whatever they compute there.
#include <vector>

#include "compiler/passes.h"

namespace mosaic::ir {

namespace {

constexpr uint32_t kNone = ~0u;
constexpr uint32_t kMany = ~0u - 1;  // anchor: writes in the continue constructs of two loops

struct Pos {
  uint32_t region = kNone;  // region id (see Marker::id)
  uint32_t index = 0;
  uint32_t part = 0;        // switch case: 0 prologue, 1 the rest
};

struct Marker {
  const Program& p;
  std::vector<uint32_t> first_region;  // node -> id of its regions[0]; the body is id 0
  std::vector<uint32_t> loop_of_body;  // region id -> loop node whose regions[0] it is, or kNone
  std::vector<uint32_t> prologue;      // region id -> switch case prologue length (0: none)
  std::vector<uint32_t> first_continue;  // loop node -> lowest body index holding a Continue to it
  std::vector<uint32_t> writes;        // register -> number of writers
  std::vector<Pos> writer;             // register -> position of its pure writer
  std::vector<uint8_t> keep_mask;      // register -> some read may observe inactive lanes
  std::vector<uint32_t> at;            // region id -> index of the statement being walked, or kNone
  std::vector<LockstepLoop> lockstep;  // node -> lockstep_loops()
  std::vector<Pos> node_pos;           // node -> where its statement is
  std::vector<uint32_t> anchor;        // register -> the lockstep loop of its continue-construct writes (kNone; kMany)
  std::vector<uint8_t> anchor_seen;    // register -> some read is outside what the lockstep rule allows
  std::vector<uint8_t> loop_write;     // instruction -> a write the lockstep rule covers
  std::vector<const Region*> region_of;  // region id -> the region

  explicit Marker(const Program& prog) : p(prog) {
    uint32_t next = 1;
    first_region.resize(p.nodes.size());
    for (size_t n = 0; n < p.nodes.size(); ++n) {
      first_region[n] = next;
      next += uint32_t(p.nodes[n].regions.size());
    }
    loop_of_body.assign(next, kNone);
    prologue.assign(next, 0);
    for (size_t n = 0; n < p.nodes.size(); ++n) {
      const Node& nd = p.nodes[n];
      if (nd.kind == NodeKind::kLoop && !nd.regions.empty()) loop_of_body[first_region[n]] = uint32_t(n);
      if (nd.kind == NodeKind::kSwitch)
        for (size_t k = 0; k < nd.regions.size() && k < nd.cases.size(); ++k) prologue[first_region[n] + k] = nd.cases[k].prologue;
    }
    at.assign(next, kNone);
    first_continue.assign(p.nodes.size(), kNone);
    writes.assign(p.regs.size(), 0);
    writer.assign(p.regs.size(), Pos{});
    keep_mask.assign(p.regs.size(), 0);
    lockstep = lockstep_loops(p);
    node_pos.assign(p.nodes.size(), Pos{});
    anchor.assign(p.regs.size(), kNone);
    anchor_seen.assign(p.regs.size(), 0);
    loop_write.assign(p.insts.size(), 0);
    region_of.assign(next, nullptr);
    region_of[0] = &p.body;
    for (size_t n = 0; n < p.nodes.size(); ++n)
      for (size_t k = 0; k < p.nodes[n].regions.size(); ++k) region_of[first_region[n] + k] = &p.nodes[n].regions[k];
  }

  // Some instruction directly before `loop` in its region (and switch part) writes r.
  bool written_before(uint32_t loop, Reg r) const {
    const Pos& w = node_pos[loop];
    if (w.region == kNone) return false;
    const Region& reg = *region_of[w.region];
    for (uint32_t i = 0; i < w.index && i < reg.size(); ++i)
      if (!reg[i].is_node && p.insts[reg[i].index].dst == r && part(w.region, i) == w.part) return true;
    return false;
  }

  uint32_t part(uint32_t region, uint32_t index) const { return prologue[region] && index >= prologue[region] ? 1 : 0; }

  void count_write(Reg r) {
    if (r != kNoReg && r < writes.size()) ++writes[r];
  }

  // First walk: writers, and where the Continues to each loop sit in its body.
  // `stack` holds the ids of the regions around the current statement.
  void scan(const Region& r, uint32_t id, std::vector<uint32_t>& stack) {
    stack.push_back(id);
    for (uint32_t i = 0; i < r.size(); ++i) {
      at[id] = i;
      const Stmt s = r[i];
      if (!s.is_node) {
        const Inst& in = p.insts[s.index];
        count_write(in.dst);
        if (in.op == Op::kImage && in.imm < p.images.size())
          for (Reg x : p.images[in.imm].result) count_write(x);
        if (in.op == Op::kAtomic64 && in.imm2 < p.atomics64.size())
          for (Reg x : p.atomics64[in.imm2].result) count_write(x);
        if (is_pure(in.op) && in.dst != kNoReg) writer[in.dst] = Pos{id, i, part(id, i)};
        const uint32_t loop = id ? loop_of_continue(id) : kNone;
        if (loop != kNone && is_pure(in.op) && in.dst < p.regs.size() && i < lockstep[loop].continue_exit) {
          loop_write[s.index] = 1;
          anchor[in.dst] = anchor[in.dst] == kNone || anchor[in.dst] == loop ? loop : kMany;
        }
        continue;
      }
      node_pos[s.index] = Pos{id, i, part(id, i)};
      const Node& n = p.nodes[s.index];
      if (n.kind == NodeKind::kContinue && n.target < p.nodes.size()) {
        // The enclosing region that is the target loop's body, and this
        // statement's index there; a Continue elsewhere (its continue
        // construct) counts as index 0: nothing in the body precedes it.
        uint32_t body = first_region[n.target], index = 0;
        for (uint32_t k : stack)
          if (k == body) index = at[k];
        if (index < first_continue[n.target]) first_continue[n.target] = index;
      }
      for (size_t k = 0; k < n.regions.size(); ++k) scan(n.regions[k], first_region[s.index] + uint32_t(k), stack);
    }
    at[id] = kNone;
    stack.pop_back();
  }

  bool visible_here(Reg r) const {
    const Pos& w = writer[r];
    const uint32_t i = at[w.region];
    if (i != kNone && i > w.index && part(w.region, i) == w.part) return true;
    const uint32_t loop = loop_of_body[w.region];
    if (loop == kNone || p.nodes[loop].regions.size() < 2) return false;
    return at[first_region[loop] + 1] != kNone && w.index < first_continue[loop];
  }

  // The lockstep loop whose continue construct is region `id`, or kNone.
  uint32_t loop_of_continue(uint32_t id) const {
    const uint32_t loop = loop_of_body[id - 1];
    return loop != kNone && p.nodes[loop].regions.size() > 1 && lockstep[loop].lockstep ? loop : kNone;
  }

  // The statement being walked is inside `loop`, or after it in its run of
  // the region holding it (visible_here with the loop's position).
  bool in_or_after(uint32_t loop) const {
    const uint32_t body = first_region[loop];
    if (at[body] != kNone || (p.nodes[loop].regions.size() > 1 && at[body + 1] != kNone)) return true;
    const Pos& w = node_pos[loop];
    const uint32_t i = at[w.region];
    if (i != kNone && i > w.index && part(w.region, i) == w.part) return true;
    const uint32_t outer = loop_of_body[w.region];
    if (outer == kNone || p.nodes[outer].regions.size() < 2) return false;
    return at[first_region[outer] + 1] != kNone && w.index < first_continue[outer];
  }

  void read(Reg r, bool cross_lane) {
    if (r == kNoReg || r >= p.regs.size() || p.regs[r].is_const) return;
    if (anchor[r] < kMany && !anchor_seen[r] && (cross_lane || !in_or_after(anchor[r]))) anchor_seen[r] = 1;
    if (keep_mask[r]) return;
    if (cross_lane || writer[r].region == kNone || !visible_here(r)) keep_mask[r] = 1;
  }

  // Second walk: every read, with `at` naming the statement of each enclosing region.
  void reads(const Region& r, uint32_t id) {
    for (uint32_t i = 0; i < r.size(); ++i) {
      at[id] = i;
      const Stmt s = r[i];
      if (s.is_node) {
        const Node& n = p.nodes[s.index];
        read(n.cond, false);
        for (size_t k = 0; k < n.regions.size(); ++k) reads(n.regions[k], first_region[s.index] + uint32_t(k));
        continue;
      }
      const Inst& in = p.insts[s.index];
      const bool cross = in.op == Op::kDeriv || in.op == Op::kSubgroup || in.op == Op::kImage;
      for (Reg x : in.src) read(x, cross);
      if (!is_pure(in.op)) read(in.dst, false);  // runtime paths pass the old value through
      if (in.op == Op::kImage && in.imm < p.images.size()) {
        const ImageInst& ii = p.images[in.imm];
        ii.for_each_src([&](Reg x) { read(x, true); });
        for (Reg x : ii.result) read(x, true);
      }
      if (in.op == Op::kAtomic64 && in.imm2 < p.atomics64.size())
        for (int k = 0; k < 2; ++k) {
          read(p.atomics64[in.imm2].value[k], false);
          read(p.atomics64[in.imm2].cmp[k], false);
          read(p.atomics64[in.imm2].result[k], false);
        }
    }
    at[id] = kNone;
  }
};

}  // namespace

uint32_t mark_unmasked_writes(Program& p) {
  Marker m(p);
  std::vector<uint32_t> stack;
  m.scan(p.body, 0, stack);
  m.reads(p.body, 0);
  uint32_t marked = 0;
  for (uint32_t i = 0; i < p.insts.size(); ++i) {
    Inst& in = p.insts[i];
    if (!is_pure(in.op)) continue;
    in.imm &= ~kUnmaskedWrite;
    const Reg r = in.dst;
    if (r == kNoReg || r >= p.regs.size() || p.regs[r].is_const) continue;
    const bool single = m.writes[r] == 1 && !m.keep_mask[r] && m.writer[r].region != kNone;  // kNone: never run
    const bool in_lockstep =
        m.loop_write[i] && m.anchor[r] < kMany && !m.anchor_seen[r] && m.written_before(m.anchor[r], r);
    if (!single && !in_lockstep) continue;
    in.imm |= kUnmaskedWrite;
    ++marked;
  }
  return marked;
}

}  // namespace mosaic::ir
