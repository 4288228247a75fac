// mark_unmasked_writes (compiler/write_masks.cpp) on small hand-written
// programs: which pure writes may ignore the execution mask. Each expectation
// is the rule worked out by hand for that program: a write is unmasked only
// when every read of its register comes later in the same run of its region
// (or in the continue construct of its loop with no Continue before it) and
// no cross-lane operation reads it.
#include <gtest/gtest.h>

#include "compiler/passes.h"

namespace mosaic::test {
namespace {
using namespace ir;

struct Builder {
  Program p;
  Builder() { p.stage = abi::Stage::kFragment; }
  Reg reg() { return p.new_reg(Type::kF32); }
  Reg konst(uint32_t v) {
    Reg r = p.new_reg(Type::kI32);
    p.regs[r].is_const = true;
    p.regs[r].value = v;
    return r;
  }
  // dst = op(a, b) at the end of `r`; returns the instruction's index.
  uint32_t op(Region& r, Op o, Reg dst, Reg a, Reg b = kNoReg) {
    Inst in;
    in.op = o;
    in.dst = dst;
    in.src[0] = a;
    in.src[1] = b;
    r.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(in);
    return uint32_t(p.insts.size() - 1);
  }
  uint32_t special(Region& r, Inst in) {
    r.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(in);
    return uint32_t(p.insts.size() - 1);
  }
  // An output store of `v` (a read at this point).
  void store(Region& r, Reg v) {
    Inst in;
    in.op = Op::kStore;
    in.space = Space::kOutput;
    in.src[2] = v;
    special(r, in);
  }
  uint32_t node(NodeKind k, size_t regions = 0) {
    Node n;
    n.kind = k;
    n.regions.resize(regions);
    p.nodes.push_back(n);
    return uint32_t(p.nodes.size() - 1);
  }
  // Regions are appended to after their node is placed, so refer to them by node.
  Region& in(uint32_t node, size_t k) { return p.nodes[node].regions[k]; }
  void put(Region& r, uint32_t node) { r.push_back(Stmt{node, 1}); }
  // if (cond) { jump to `target` }, at the end of `r`.
  void jump_if(Region& r, Reg cond, NodeKind kind, uint32_t target) {
    uint32_t n = node(NodeKind::kIf, 2);
    p.nodes[n].cond = cond;
    uint32_t j = node(kind);
    p.nodes[j].target = target;
    put(in(n, 0), j);
    put(r, n);
  }
  bool unmasked(uint32_t inst) const { return (p.insts[inst].imm & kUnmaskedWrite) != 0; }
  uint32_t mark() {
    EXPECT_EQ(verify(p), "");
    return mark_unmasked_writes(p);
  }
};

TEST(WriteMasks, TemporariesInStraightLineCodeAreUnmasked) {
  Builder b;
  Reg x = b.reg(), t = b.reg(), u = b.reg();
  uint32_t i0 = b.op(b.p.body, Op::kFMul, t, x, x);
  uint32_t i1 = b.op(b.p.body, Op::kFAdd, u, t, x);
  b.store(b.p.body, u);
  EXPECT_EQ(b.mark(), 2u);
  EXPECT_TRUE(b.unmasked(i0));
  EXPECT_TRUE(b.unmasked(i1));
}

TEST(WriteMasks, ReadsBeforeTheWriteOrOfItselfKeepTheMask) {
  Builder b;
  Reg x = b.reg(), early = b.reg(), self = b.reg();
  b.store(b.p.body, early);  // reads the register before its only write
  uint32_t i0 = b.op(b.p.body, Op::kFMul, early, x, x);
  uint32_t i1 = b.op(b.p.body, Op::kFAdd, self, self, x);  // reads its own old value
  b.store(b.p.body, self);
  b.mark();
  EXPECT_FALSE(b.unmasked(i0));
  EXPECT_FALSE(b.unmasked(i1));
}

TEST(WriteMasks, ValuesReadAfterTheirIfKeepTheMask) {
  // if (c) { t = x * x; inner = t + x; if (c2) { store inner } }  store t
  Builder b;
  Reg c = b.reg(), c2 = b.reg(), x = b.reg(), t = b.reg(), inner = b.reg();
  uint32_t n = b.node(NodeKind::kIf, 2);
  b.p.nodes[n].cond = c;
  b.put(b.p.body, n);
  uint32_t i0 = b.op(b.in(n, 0), Op::kFMul, t, x, x);
  uint32_t i1 = b.op(b.in(n, 0), Op::kFAdd, inner, t, x);
  uint32_t nested = b.node(NodeKind::kIf, 2);
  b.p.nodes[nested].cond = c2;
  b.put(b.in(n, 0), nested);
  b.store(b.in(nested, 0), inner);  // inside a construct after the write: same run of the region
  b.store(b.p.body, t);             // after the If: the else lanes would see the write
  b.mark();
  EXPECT_FALSE(b.unmasked(i0));
  EXPECT_TRUE(b.unmasked(i1));
}

TEST(WriteMasks, LoopCarriedAndLiveOutValuesKeepTheMask) {
  // phi = 0; loop { if (c) break; tmp = phi * x; next = tmp + x; out = next * x }
  //           continue { phi = next }   store out; store phi
  Builder b;
  Reg c = b.reg(), x = b.reg(), phi = b.reg(), tmp = b.reg(), next = b.reg(), out = b.reg();
  uint32_t init = b.op(b.p.body, Op::kCopy, phi, b.konst(0));
  uint32_t loop = b.node(NodeKind::kLoop, 2);
  b.put(b.p.body, loop);
  b.jump_if(b.in(loop, 0), c, NodeKind::kBreak, loop);
  uint32_t i_tmp = b.op(b.in(loop, 0), Op::kFMul, tmp, phi, x);
  uint32_t i_next = b.op(b.in(loop, 0), Op::kFAdd, next, tmp, x);
  uint32_t i_out = b.op(b.in(loop, 0), Op::kFMul, out, next, x);
  uint32_t back = b.op(b.in(loop, 1), Op::kCopy, phi, next);
  b.store(b.p.body, out);
  b.store(b.p.body, phi);
  b.mark();
  EXPECT_TRUE(b.unmasked(i_tmp));    // read later in the same iteration only
  EXPECT_TRUE(b.unmasked(i_next));   // read in the continue construct, no Continue before it
  EXPECT_FALSE(b.unmasked(i_out));   // read after the loop: lanes that left keep their value
  EXPECT_FALSE(b.unmasked(init));    // two writers (a phi)
  EXPECT_FALSE(b.unmasked(back));
}

TEST(WriteMasks, AContinueBeforeTheWriteKeepsItsMaskForTheContinueConstruct) {
  // loop { if (c) break; a = x * x; if (c2) continue; b = x + x } continue { s = a + b; store s }
  Builder b;
  Reg c = b.reg(), c2 = b.reg(), x = b.reg(), a = b.reg(), bb = b.reg(), s = b.reg();
  uint32_t loop = b.node(NodeKind::kLoop, 2);
  b.put(b.p.body, loop);
  b.jump_if(b.in(loop, 0), c, NodeKind::kBreak, loop);
  uint32_t i_a = b.op(b.in(loop, 0), Op::kFMul, a, x, x);
  b.jump_if(b.in(loop, 0), c2, NodeKind::kContinue, loop);
  uint32_t i_b = b.op(b.in(loop, 0), Op::kFAdd, bb, x, x);
  uint32_t i_s = b.op(b.in(loop, 1), Op::kFAdd, s, a, bb);
  b.store(b.in(loop, 1), s);
  b.mark();
  EXPECT_TRUE(b.unmasked(i_a));   // every lane re-joining at the continue construct passed it
  EXPECT_FALSE(b.unmasked(i_b));  // lanes that continued did not
  EXPECT_TRUE(b.unmasked(i_s));
}

TEST(WriteMasks, ACrossLaneReadKeepsTheMask) {
  Builder b;
  Reg x = b.reg(), for_deriv = b.reg(), d = b.reg(), for_subgroup = b.reg(), g = b.reg(), coord = b.reg();
  uint32_t i0 = b.op(b.p.body, Op::kFMul, for_deriv, x, x);
  Inst dx;
  dx.op = Op::kDeriv;
  dx.dst = d;
  dx.src[0] = for_deriv;
  b.special(b.p.body, dx);
  uint32_t i1 = b.op(b.p.body, Op::kFAdd, for_subgroup, x, x);
  Inst sg;
  sg.op = Op::kSubgroup;
  sg.dst = g;
  sg.src[0] = for_subgroup;
  sg.src[1] = b.konst(0);
  b.special(b.p.body, sg);
  uint32_t i2 = b.op(b.p.body, Op::kFSub, coord, x, x);
  ImageInst ii;
  ii.image_slot = 0;
  ii.coord[0] = coord;
  for (Reg& r : ii.result) r = b.reg();
  b.p.images.push_back(ii);
  b.p.bindings.push_back(Binding{Space::kImage});
  Inst im;
  im.op = Op::kImage;
  im.imm = 0;
  b.special(b.p.body, im);
  b.store(b.p.body, d);
  b.store(b.p.body, g);
  b.store(b.p.body, ii.result[0]);
  b.mark();
  EXPECT_FALSE(b.unmasked(i0));  // a derivative reads the quad's other lanes
  EXPECT_FALSE(b.unmasked(i1));
  EXPECT_FALSE(b.unmasked(i2));  // implicit LOD reads the quad's coordinates
}

TEST(WriteMasks, LanesFallingThroughJoinAfterTheCasePrologue) {
  // switch (sel) { case 0: [prologue: e = x * x] f = x + x; store e; store f; fallthrough
  //                default: store f }   (f read in the next case: another region)
  Builder b;
  Reg sel = b.p.new_reg(Type::kI32), x = b.reg(), e = b.reg(), f = b.reg(), h = b.reg();
  uint32_t sw = b.node(NodeKind::kSwitch, 2);
  b.p.nodes[sw].cond = sel;
  b.p.nodes[sw].cases.resize(2);
  b.p.nodes[sw].cases[0].values = {0};
  b.p.nodes[sw].cases[0].prologue = 1;
  b.p.nodes[sw].cases[1].is_default = true;
  b.put(b.p.body, sw);
  uint32_t i_e = b.op(b.in(sw, 0), Op::kFMul, e, x, x);
  uint32_t i_f = b.op(b.in(sw, 0), Op::kFAdd, f, x, x);
  uint32_t i_h = b.op(b.in(sw, 0), Op::kFAdd, h, f, x);
  b.store(b.in(sw, 0), e);
  b.store(b.in(sw, 0), h);
  uint32_t ft = b.node(NodeKind::kFallThrough);
  b.p.nodes[ft].target = sw;
  b.put(b.in(sw, 0), ft);
  b.store(b.in(sw, 1), f);
  b.mark();
  EXPECT_FALSE(b.unmasked(i_e));  // read after the prologue, where lanes fall in
  EXPECT_FALSE(b.unmasked(i_f));  // read in the next case
  EXPECT_TRUE(b.unmasked(i_h));
}

// for (i = 0; i < 64; ++i) { c = c * x } with i and c phis, stored after the
// loop; `divergent` adds `if (lane_value) break;` to the body. Returns the
// loop node; the continue construct's writes are in `back`.
struct CountedLoop {
  Builder b;
  Reg i, c, x, inext, cnext, lt, lane;
  uint32_t loop, init_i, init_c;
  std::vector<uint32_t> back;
  explicit CountedLoop(bool divergent, bool exit_in_continue = false) {
    i = b.p.new_reg(Type::kI32);
    c = b.reg();
    x = b.reg();
    inext = b.p.new_reg(Type::kI32);
    cnext = b.reg();
    lt = b.p.new_reg(Type::kBool);
    lane = b.p.new_reg(Type::kBool);
    init_i = b.op(b.p.body, Op::kCopy, i, b.konst(0));
    init_c = b.op(b.p.body, Op::kCopy, c, x);
    loop = b.node(NodeKind::kLoop, 2);
    b.put(b.p.body, loop);
    b.op(b.in(loop, 0), Op::kSLt, lt, i, b.konst(64));
    uint32_t test = b.node(NodeKind::kIf, 2);
    b.p.nodes[test].cond = lt;
    uint32_t brk = b.node(NodeKind::kBreak);
    b.p.nodes[brk].target = loop;
    b.put(b.in(test, 1), brk);
    b.put(b.in(loop, 0), test);
    if (divergent) b.jump_if(b.in(loop, 0), lane, NodeKind::kBreak, loop);
    b.op(b.in(loop, 0), Op::kFMul, cnext, c, x);
    if (exit_in_continue) {  // the test again, on a value of the continue construct's own
      Reg again = b.p.new_reg(Type::kBool);
      b.op(b.in(loop, 1), Op::kSLt, again, i, b.konst(63));
      b.jump_if(b.in(loop, 1), again, NodeKind::kBreak, loop);
    }
    back.push_back(b.op(b.in(loop, 1), Op::kIAdd, inext, i, b.konst(1)));
    back.push_back(b.op(b.in(loop, 1), Op::kCopy, c, cnext));
    back.push_back(b.op(b.in(loop, 1), Op::kCopy, i, inext));
  }
};

TEST(WriteMasks, ALoopOfAConstantTripCountRunsInLockstep) {
  CountedLoop l(false);
  EXPECT_TRUE(lockstep_loops(l.b.p)[l.loop].lockstep);
  EXPECT_EQ(lockstep_loops(l.b.p)[l.loop].continue_exit, 3u);
  CountedLoop d(true);  // a lane may leave before the others
  EXPECT_FALSE(lockstep_loops(d.b.p)[d.loop].lockstep);
  CountedLoop e(false, true);  // the same condition again in the continue construct
  EXPECT_TRUE(lockstep_loops(e.b.p)[e.loop].lockstep);
  EXPECT_EQ(lockstep_loops(e.b.p)[e.loop].continue_exit, 1u);
}

TEST(WriteMasks, ATripCountOfALaneValueIsNotLockstep) {
  // i < n with n per lane; and i < 64 where i also steps by a lane value.
  CountedLoop l(false);
  Reg n = l.b.p.new_reg(Type::kI32);
  l.b.p.insts[l.b.p.nodes[l.loop].regions[0][0].index].src[1] = n;
  EXPECT_FALSE(lockstep_loops(l.b.p)[l.loop].lockstep);
  CountedLoop s(false);
  s.b.p.insts[s.back[0]].src[1] = s.b.p.new_reg(Type::kI32);
  EXPECT_FALSE(lockstep_loops(s.b.p)[s.loop].lockstep);
  CountedLoop u(false);  // ... unless that value is uniform
  Reg step = u.b.p.new_reg(Type::kI32);
  u.b.p.regs[step].uniform = true;
  u.b.p.insts[u.back[0]].src[1] = step;
  EXPECT_TRUE(lockstep_loops(u.b.p)[u.loop].lockstep);
}

TEST(WriteMasks, LockstepLoopsWriteTheirPhisToEveryLane) {
  CountedLoop l(false);
  l.b.store(l.b.p.body, l.c);  // after the loop: every lane that reads it ran every iteration
  l.b.mark();
  for (uint32_t k : l.back) EXPECT_TRUE(l.b.unmasked(k)) << k;
  EXPECT_FALSE(l.b.unmasked(l.init_c));  // before the loop: the mask of whoever gets there
  EXPECT_FALSE(l.b.unmasked(l.init_i));
  CountedLoop d(true);
  d.b.store(d.b.p.body, d.c);
  d.b.mark();
  EXPECT_FALSE(d.b.unmasked(d.back[1]));  // lanes that broke out early keep their c
  EXPECT_TRUE(d.b.unmasked(d.back[0]));   // a temporary, read in the continue construct only
}

TEST(WriteMasks, LockstepPhisReadOutsideTheirLoopsRunKeepTheMask) {
  // The phi read before the loop (at the next run of the region), by a
  // derivative, or after an exit in the continue construct.
  CountedLoop before(false);
  before.b.store(before.b.in(before.loop, 0), before.c);
  Builder& bb = before.b;
  uint32_t outer = bb.node(NodeKind::kLoop, 2);
  // Move everything into an outer loop whose body reads c first.
  Region inner = bb.p.body;
  bb.p.body.clear();
  bb.put(bb.p.body, outer);
  bb.store(bb.in(outer, 0), before.c);
  for (Stmt s : inner) bb.in(outer, 0).push_back(s);
  bb.mark();
  EXPECT_FALSE(bb.unmasked(before.back[1]));  // c is read at the top of the outer body
  EXPECT_TRUE(bb.unmasked(before.back[2]));   // i is not

  CountedLoop cross(false);
  Inst dx;
  dx.op = Op::kDeriv;
  dx.dst = cross.b.reg();
  dx.src[0] = cross.c;
  cross.b.special(cross.b.p.body, dx);
  cross.b.store(cross.b.p.body, dx.dst);
  cross.b.mark();
  EXPECT_FALSE(cross.b.unmasked(cross.back[1]));  // the derivative reads lanes that never entered

  CountedLoop fresh(false);  // no entry copy: a lane skipping an earlier run would read the other lanes' value
  fresh.b.p.body.erase(fresh.b.p.body.begin() + 1);
  fresh.b.store(fresh.b.p.body, fresh.c);
  fresh.b.mark();
  EXPECT_FALSE(fresh.b.unmasked(fresh.back[1]));
  EXPECT_TRUE(fresh.b.unmasked(fresh.back[2]));

  CountedLoop late(false, true);
  late.b.store(late.b.p.body, late.c);
  late.b.mark();
  EXPECT_FALSE(late.b.unmasked(late.back[1]));  // after the exit: may run for no lane
  EXPECT_FALSE(late.b.unmasked(late.back[2]));
}

TEST(WriteMasks, MarkingTwiceGivesTheSameMarks) {
  Builder b;
  Reg x = b.reg(), t = b.reg(), self = b.reg();
  uint32_t i0 = b.op(b.p.body, Op::kFMul, t, x, x);
  uint32_t i1 = b.op(b.p.body, Op::kFAdd, self, self, t);
  b.store(b.p.body, self);
  EXPECT_EQ(b.mark(), 1u);
  EXPECT_EQ(b.mark(), 1u);
  EXPECT_TRUE(b.unmasked(i0));
  EXPECT_FALSE(b.unmasked(i1));
}

}  // namespace
}  // namespace mosaic::test
