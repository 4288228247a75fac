// ir::unobserved_nan_payloads (compiler/nan_payloads.cpp) on small hand-written
// programs: a register is free of the canonical NaN only when every reader
// either gives a NaN or the same result for any NaN in it, or passes it on to
// a register that is free itself. Each expectation is that rule by hand.
#include <gtest/gtest.h>

#include "compiler/passes.h"

namespace mosaic::test {
namespace {
using namespace ir;

struct Builder {
  Program p;
  Reg reg() { return p.new_reg(Type::kF32); }
  void op(Op o, Reg dst, Reg a, Reg b = kNoReg, Reg c = kNoReg) {
    Inst in;
    in.op = o;
    in.dst = dst;
    in.src[0] = a;
    in.src[1] = b;
    in.src[2] = c;
    p.body.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(in);
  }
  void store(Reg v) {
    Inst in;
    in.op = Op::kStore;
    in.space = Space::kOutput;
    in.src[2] = v;
    p.body.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(in);
  }
  std::vector<uint8_t> run() {
    EXPECT_EQ(verify(p), "");
    return unobserved_nan_payloads(p);
  }
};

TEST(NanPayloads, ArithmeticReadersAreBlindAndStoresSee) {
  // t = x + y; u = t * x (stored); s = x - y (stored); c = t < x (stored)
  Builder b;
  Reg x = b.reg(), y = b.reg(), t = b.reg(), u = b.reg(), s = b.reg(), c = b.reg();
  b.op(Op::kFAdd, t, x, y);
  b.op(Op::kFMul, u, t, x);
  b.op(Op::kFSub, s, x, y);
  b.op(Op::kFOrdLt, c, t, x);
  b.store(u);
  b.store(s);
  b.store(c);
  auto f = b.run();
  EXPECT_TRUE(f[t]);   // read by FMul (NaN in, canonical NaN out) and a compare only
  EXPECT_FALSE(f[u]);  // stored
  EXPECT_FALSE(f[s]);
  EXPECT_TRUE(f[x]);   // read by blind ops only (nothing writes it: no op would skip anything)
}

TEST(NanPayloads, PassThroughReadersFollowTheirResult) {
  // t = x + y; n = -t; m = min(n, x); w = m * y (stored)     -> t, n, m free
  // a = x + y; k = copy a (stored)                           -> a, k observed
  // e = x * y; g = abs(e); h = g + x as integers (stored)  -> e, g observed
  Builder b;
  Reg x = b.reg(), y = b.reg(), t = b.reg(), n = b.reg(), m = b.reg(), w = b.reg();
  Reg a = b.reg(), k = b.reg(), e = b.reg(), g = b.reg(), h = b.reg();
  b.op(Op::kFAdd, t, x, y);
  b.op(Op::kFNegate, n, t);
  b.op(Op::kFMin, m, n, x);
  b.op(Op::kFMul, w, m, y);
  b.store(w);
  b.op(Op::kFAdd, a, x, y);
  b.op(Op::kCopy, k, a);
  b.store(k);
  b.op(Op::kFMul, e, x, y);
  b.op(Op::kFAbs, g, e);
  b.op(Op::kIAdd, h, g, x);
  b.store(h);
  auto f = b.run();
  EXPECT_TRUE(f[t]);
  EXPECT_TRUE(f[n]);
  EXPECT_TRUE(f[m]);
  EXPECT_FALSE(f[a]);
  EXPECT_FALSE(f[k]);
  EXPECT_FALSE(f[e]);
  EXPECT_FALSE(f[g]);
}

TEST(NanPayloads, SelectConditionsAndConstructConditionsSee) {
  // s = select(t, x, y) with t = x * y as the condition; if (u) {} with u = x + y
  Builder b;
  Reg x = b.reg(), y = b.reg(), t = b.reg(), s = b.reg(), u = b.reg(), v = b.reg(), z = b.reg();
  b.op(Op::kFMul, t, x, y);
  b.op(Op::kSelect, s, t, x, y);
  b.op(Op::kFMul, z, s, x);  // s itself is free: read by FMul only
  b.store(z);
  b.op(Op::kFAdd, u, x, y);
  b.op(Op::kFAdd, v, x, y);  // read by nothing: free
  Node n;
  n.kind = NodeKind::kIf;
  n.cond = u;
  n.regions.resize(2);
  b.p.nodes.push_back(n);
  b.p.body.push_back(Stmt{0, 1});
  auto f = b.run();
  EXPECT_FALSE(f[t]);
  EXPECT_TRUE(f[s]);
  EXPECT_FALSE(f[u]);
  EXPECT_TRUE(f[v]);
}

TEST(NanPayloads, APhiStoredAfterItsLoopKeepsEveryCopyCanonical) {
  // phi = x; loop { t = phi + y; next = t * y; continue { phi = next } }  store phi
  // The copy into phi passes next on, so next, and nothing that only feeds
  // FMul (t), must keep canonical NaNs.
  Builder b;
  Reg x = b.reg(), y = b.reg(), phi = b.reg(), t = b.reg(), next = b.reg();
  b.op(Op::kCopy, phi, x);
  Node loop;
  loop.kind = NodeKind::kLoop;
  loop.regions.resize(2);
  b.p.nodes.push_back(loop);
  b.p.body.push_back(Stmt{0, 1});
  auto put = [&](size_t region, Op o, Reg d, Reg a, Reg c) {
    Inst in;
    in.op = o;
    in.dst = d;
    in.src[0] = a;
    in.src[1] = c;
    b.p.nodes[0].regions[region].push_back(Stmt{uint32_t(b.p.insts.size()), 0});
    b.p.insts.push_back(in);
  };
  put(0, Op::kFAdd, t, phi, y);
  put(0, Op::kFMul, next, t, y);
  put(1, Op::kCopy, phi, next, kNoReg);
  b.store(phi);
  auto f = b.run();
  EXPECT_FALSE(f[phi]);
  EXPECT_FALSE(f[next]);
  EXPECT_TRUE(f[t]);
}

}  // namespace
}  // namespace mosaic::test
