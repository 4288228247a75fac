// Differential tests of the JIT against the reference interpreter (DESIGN §2):
// random programs (random_program.h) run on both and at SIMD widths 8 and 16
// must write the same bits. A failure prints the seed, the first differing
// word and the program (ir::dump). Mutating one inlined op (FMin's NaN rule)
// makes the random test fail, so it sees the values the programs compute.
// The programs carry the write masks the compiler computes (mark_unmasked_writes),
// and UnmaskedWritesChangeNoResult checks those against programs without them.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "compiler/interp.h"
#include "compiler/jit/jit.h"
#include "compiler/passes.h"
#include "random_program.h"

namespace mosaic::test {
namespace {

struct Buffers {
  std::vector<uint32_t> in, out;
  abi::Descriptor d[2];
  abi::DescriptorBinding b[2];
  abi::DescriptorSet set;
  abi::Resources res;
  std::vector<uint8_t> shared;  // the workgroup memory of barrier exchanges (random_program.h)
  abi::ComputeWorkgroup wg;
  explicit Buffers(uint32_t invocations, uint32_t seed)
      : in(kInputWords), out(size_t(invocations) * kOutputSlots, 0), shared(size_t(invocations) * 8, 0) {
    wg.shared_memory = shared.data();
    wg.shared_memory_size = static_cast<uint32_t>(shared.size());
    std::mt19937 rng(seed ^ 0x9e3779b9u);
    for (uint32_t& w : in) {
      switch (rng() % 4) {
        case 0: w = rng(); break;
        case 1: w = rng() % 100; break;
        case 2: { float f = float(int(rng() % 2000) - 1000) / 16.0f; std::memcpy(&w, &f, 4); break; }
        default: w = (rng() % 2 ? 0x7fc00000u : 0x80000000u) | (rng() % 3); break;
      }
    }
    d[0].buffer = {reinterpret_cast<uint8_t*>(in.data()), in.size() * 4};
    d[1].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
    b[0] = {&d[0], 1};
    b[1] = {&d[1], 1};
    set = {b, 2};
    res.sets = &set;
    res.set_count = 1;
  }
};

constexpr uint32_t kInvocations = 32;  // two or four SIMD groups
constexpr uint64_t kSteps = uint64_t(1) << 24;

// A random program as the compiler hands it to the backends: writes marked.
ir::Program marked_program(uint32_t seed) {
  ir::Program p = random_program(seed, kInvocations);
  ir::mark_unmasked_writes(p);
  return p;
}

std::vector<uint32_t> run_interp(const ir::Program& p, uint32_t width, uint32_t seed) {
  Buffers bufs(kInvocations, seed);
  interp::Limits lim;
  lim.max_steps = kSteps;
  Status st = interp::run_workgroup(p, width, bufs.res, bufs.wg, lim);
  EXPECT_TRUE(st.is_ok()) << "seed " << seed << ": " << st.message;
  return bufs.out;
}

std::vector<uint32_t> run_jit(const ir::Program& p, uint32_t width, uint32_t seed) {
  std::shared_ptr<const jit::Code> code;
  Status st = jit::compile(p, width, code);
  EXPECT_TRUE(st.is_ok()) << "seed " << seed << ": " << st.message;
  if (!code) return {};
  Buffers bufs(kInvocations, seed);
  st = jit::run_workgroup(*code, p, bufs.res, bufs.wg, kSteps);
  EXPECT_TRUE(st.is_ok()) << "seed " << seed << ": " << st.message;
  return bufs.out;
}

// A quiet NaN of either sign with any payload.
bool is_nan_bits(uint32_t w) { return (w & 0x7f800000u) == 0x7f800000u && (w & 0x007fffffu) != 0; }

// The first differing word, for the failure message. Two NaNs are equal: when
// both operands of an arithmetic op are NaNs, which payload the result carries
// is unspecified in IEEE 754 and in LLVM IR (it may commute the operands), and
// no Vulkan rule depends on it; every other bit must match.
std::string first_difference(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  if (a.size() != b.size()) return "sizes differ";
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i] && !(is_nan_bits(a[i]) && is_nan_bits(b[i]))) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "invocation %zu word %zu: 0x%08x vs 0x%08x", i / kOutputSlots, i % kOutputSlots,
                    a[i], b[i]);
      return buf;
    }
  return "";
}

// Every bit, NaN payloads included: the words where the two differ, or "".
std::string first_exact_difference(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  if (a.size() != b.size()) return "sizes differ";
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "invocation %zu word %zu: 0x%08x vs 0x%08x", i / kOutputSlots, i % kOutputSlots,
                    a[i], b[i]);
      return buf;
    }
  return "";
}

// A program of NaN chains: per lane t = FAdd(a, b) of input words (a quarter
// of them NaNs with payloads 0, 1 or 2: Buffers), read only by one op of
// every kind the payload analysis knows (ops blind to payloads, ops passing
// their operand on, and ops that see the bits), and for one of each kind
// also through FNegate, Select or FMin first; each result is stored.
ir::Program nan_chain_program() {
  using namespace ir;
  Program p = random_program(1, kInvocations);  // its bindings, ids and stores are reused below
  p.insts.clear();
  p.nodes.clear();
  p.body.clear();
  p.regs.clear();
  p.uses_barrier = false;
  auto konst = [&](uint32_t v) {
    Reg r = p.new_reg(Type::kI32);
    p.regs[r].is_const = true;
    p.regs[r].value = v;
    return r;
  };
  auto emit = [&](Op op, Reg a, Reg b = kNoReg, Reg c = kNoReg, Reg d = kNoReg) {
    Inst in;
    in.op = op;
    in.dst = p.new_reg(Type::kI32);
    in.src[0] = a; in.src[1] = b; in.src[2] = c; in.src[3] = d;
    p.body.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(in);
    return in.dst;
  };
  Inst gi;
  gi.op = Op::kBuiltin;
  gi.imm = uint32_t(Builtin::kGlobalInvocationId);
  gi.dst = p.new_reg(Type::kI32);
  p.body.push_back(Stmt{uint32_t(p.insts.size()), 0});
  p.insts.push_back(gi);
  std::vector<Reg> in;
  for (uint32_t k = 0; k < 6; ++k) {
    Inst ld;
    ld.op = Op::kLoad;
    ld.space = Space::kStorageBuffer;
    ld.src[0] = emit(Op::kShl, emit(Op::kIAdd, gi.dst, konst(k * 41)), konst(2));
    ld.dst = p.new_reg(Type::kI32);
    p.body.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(ld);
    in.push_back(ld.dst);
  }
  const Op readers[] = {Op::kFAdd, Op::kFMul, Op::kFDiv, Op::kFMix, Op::kFma, Op::kSqrt, Op::kFloor, Op::kRound,
                        Op::kFract, Op::kExp, Op::kLog2, Op::kPow, Op::kSin, Op::kCos, Op::kAtan2, Op::kTanh,
                        Op::kFOrdLt, Op::kFUnordNe, Op::kIsNan, Op::kIsInf, Op::kFToS, Op::kFToU, Op::kStep,
                        Op::kCopy, Op::kFNegate, Op::kFAbs, Op::kFMin, Op::kFMax, Op::kFClamp, Op::kFSign,
                        Op::kSelect, Op::kIAdd, Op::kBitAnd, Op::kFRem, Op::kSmoothStep, Op::kLdexp, Op::kIEq};
  std::vector<Reg> stored;
  for (uint32_t via = 0; via < 4; ++via)
    for (Op op : readers)
      for (int pos = 0; pos < op_arity(op); ++pos) {
        if (via && op != Op::kFMul && op != Op::kFMin && op != Op::kCopy && op != Op::kIAdd) continue;
        Reg t = emit(Op::kFAdd, in[(pos + via) % 6], in[(pos + via + 1) % 6]);
        if (via == 1) t = emit(Op::kFNegate, t);
        if (via == 2) t = emit(Op::kSelect, emit(Op::kFOrdLt, in[2], in[3]), t, in[4]);
        if (via == 3) t = emit(Op::kFMin, t, in[5]);
        Reg ops[4] = {in[3], in[4], in[5], in[0]};
        if (op == Op::kSelect && pos == 0) ops[0] = emit(Op::kFOrdLt, in[1], in[2]);
        ops[pos] = t;
        stored.push_back(emit(op, ops[0], ops[1], ops[2], ops[3]));
      }
  Reg base = emit(Op::kIMul, gi.dst, konst(kOutputSlots * 4));
  for (uint32_t k = 0; k < kOutputSlots && k < stored.size(); ++k) {
    Inst st;
    st.op = Op::kStore;
    st.space = Space::kStorageBuffer;
    st.imm = 1;
    st.src[0] = base;
    st.imm2 = k * 4;
    st.src[2] = stored[k];
    p.body.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(st);
  }
  ir::mark_unmasked_writes(p);
  return p;
}

// The JIT leaves NaN results uncanonical where no result can see the payload
// (ir::unobserved_nan_payloads): the interpreter's canonical NaNs must still
// come out bit for bit, payload included, wherever a stored value carries one.
// Counting FMin as blind to payloads (it passes its NaN operand on) makes the
// chain program fail.
TEST(JitDiff, NanPayloadsMatchWhereResultsSeeThem) {
  const ir::Program chains = nan_chain_program();
  ASSERT_EQ(ir::verify(chains), "");
  const std::vector<uint8_t> free = ir::unobserved_nan_payloads(chains);
  uint32_t free_writes = 0;
  for (const ir::Inst& in : chains.insts) free_writes += ir::is_pure(in.op) && in.dst != ir::kNoReg && free[in.dst];
  EXPECT_GT(free_writes, 30u);
  for (uint32_t seed = 1; seed <= 4; ++seed)
    for (uint32_t width : {8u, 16u})
      ASSERT_EQ(first_exact_difference(run_interp(chains, width, seed), run_jit(chains, width, seed)), "")
          << "seed " << seed << " W=" << width << "\n" << ir::dump(chains);
  // Random programs: every stored word, NaNs included, except where doubles
  // (not made canonical, ir_eval_f64.h) may give either NaN operand's payload.
  for (uint32_t seed = 5000; seed < 5002; ++seed) {
    const ir::Program p = marked_program(seed);
    const uint32_t width = seed % 2 ? 8 : 16;
    const std::vector<uint32_t> ref = run_interp(p, width, seed), got = run_jit(p, width, seed);
    bool doubles = false;
    for (const ir::Inst& in : p.insts) doubles = doubles || (in.op >= ir::Op::kDAddLo && in.op <= ir::Op::kDToU64Hi);
    if (doubles) continue;
    ASSERT_EQ(first_exact_difference(ref, got), "") << "seed " << seed << " W=" << width;
  }
}

TEST(JitDiff, RandomProgramsMatchTheInterpreterBitForBit) {
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t seed = 1; seed <= 24; ++seed) {
    ir::Program p = marked_program(seed);
    ASSERT_EQ(ir::verify(p), "") << "generator produced an invalid program, seed " << seed;
    std::vector<uint32_t> ref = run_interp(p, 8, seed);
    std::vector<uint32_t> ref16 = run_interp(p, 16, seed);
    ASSERT_EQ(ref, ref16) << "interpreter differs between W=8 and W=16, seed " << seed;
    const uint32_t width = seed % 2 ? 8 : 16;
    std::vector<uint32_t> got = run_jit(p, width, seed);
    ASSERT_EQ(first_difference(ref, got), "") << "seed " << seed << " W=" << width << "\n" << ir::dump(p);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("24 random programs in %.2f s\n", s);
}

TEST(JitDiff, Simd8And16GiveIdenticalResults) {
  for (uint32_t seed = 1000; seed < 1006; ++seed) {
    ir::Program p = marked_program(seed);
    std::vector<uint32_t> w8 = run_jit(p, 8, seed), w16 = run_jit(p, 16, seed);
    ASSERT_EQ(first_difference(w8, w16), "") << "seed " << seed;
    ASSERT_EQ(first_difference(run_interp(p, 8, seed), w8), "") << "seed " << seed;
  }
}

// Shaders compile at their first use, on whichever raster worker or
// application thread gets there first: compiles on several threads at once
// must each give the interpreter's bits.
TEST(JitDiff, CompilesOnSeveralThreadsAtOnce) {
  constexpr uint32_t kThreads = 4, kPerThread = 3;
  std::vector<std::vector<uint32_t>> got(kThreads * kPerThread);
  std::vector<ir::Program> programs;
  for (uint32_t i = 0; i < kThreads * kPerThread; ++i) programs.push_back(marked_program(2000 + i));
  std::vector<std::thread> threads;
  for (uint32_t t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (uint32_t k = 0; k < kPerThread; ++k) {
        const uint32_t i = t * kPerThread + k;
        got[i] = run_jit(programs[i], 8, 2000 + i);
      }
    });
  for (std::thread& th : threads) th.join();
  for (uint32_t i = 0; i < kThreads * kPerThread; ++i)
    EXPECT_EQ(first_difference(run_interp(programs[i], 8, 2000 + i), got[i]), "") << "seed " << 2000 + i << "\n"
                                                                                  << ir::dump(programs[i]);
}

// The marks only drop masks no read can see: with and without them, every
// backend and width writes the same bits. A mark on a write read after its
// loop, or on a derivative's operand, makes this fail (mutations of
// compiler/write_masks.cpp), so the programs do reach those cases.
TEST(JitDiff, UnmaskedWritesChangeNoResult) {
  uint32_t marked = 0, nested = 0, phis = 0;
  // The interpreter honours the marks as the JIT does, and is quick: every
  // seed on it, one in eight on the JIT too.
  for (uint32_t seed = 4000; seed < 4400; ++seed) {
    ir::Program plain = random_program(seed, kInvocations);
    ir::Program p = plain;
    marked += ir::mark_unmasked_writes(p);
    std::vector<uint8_t> top(p.insts.size(), 0);
    for (ir::Stmt st : p.body)
      if (!st.is_node) top[st.index] = 1;
    for (size_t i = 0; i < p.insts.size(); ++i) nested += !top[i] && (p.insts[i].imm & ir::kUnmaskedWrite) && ir::is_pure(p.insts[i].op);
    // Registers of several writers: only a lockstep loop's continue construct marks those.
    std::vector<uint32_t> writers(p.regs.size(), 0);
    for (const ir::Inst& in : p.insts)
      if (in.dst != ir::kNoReg) ++writers[in.dst];
    for (const ir::Inst& in : p.insts) phis += ir::is_pure(in.op) && (in.imm & ir::kUnmaskedWrite) && writers[in.dst] > 1;
    ASSERT_EQ(ir::verify(p), "") << "seed " << seed;
    const std::vector<uint32_t> ref = run_interp(plain, 8, seed);
    ASSERT_EQ(first_difference(ref, run_interp(p, 8, seed)), "") << "seed " << seed << "\n" << ir::dump(p);
    ASSERT_EQ(first_difference(ref, run_interp(p, 16, seed)), "") << "seed " << seed << "\n" << ir::dump(p);
    if (seed % 8) continue;
    const uint32_t width = seed % 16 ? 8 : 16;
    ASSERT_EQ(first_difference(ref, run_jit(p, width, seed)), "") << "seed " << seed << " W=" << width << "\n"
                                                                   << ir::dump(p);
  }
  EXPECT_GT(nested, 1000u);  // writes inside constructs, where the mask matters
  EXPECT_GT(phis, 20u);      // lockstep loops' phis
  std::printf("%u writes marked, %u of them inside constructs, %u of registers with several writers\n", marked, nested,
              phis);
}

// if (gid odd) { acc = x; for (i = 0; i < 5; ++i) acc = acc + x;  out = acc * 3, i }
// The loop runs in lockstep, so its phi copies are written to every lane
// (write_masks.cpp); the lanes that never entered it and the last iteration,
// whose continue construct no lane reaches, must still leave the values
// computed here in C++. Running the continue construct without a lane
// (jit_codegen.cpp's guard removed) makes this fail.
TEST(JitDiff, LockstepLoopPhisHoldTheirLastValue) {
  using namespace ir;
  Program p = random_program(1, kInvocations);  // its bindings
  p.insts.clear();
  p.nodes.clear();
  p.body.clear();
  p.regs.clear();
  p.uses_barrier = false;
  auto konst = [&](uint32_t v) {
    Reg r = p.new_reg(Type::kI32);
    p.regs[r].is_const = true;
    p.regs[r].value = v;
    return r;
  };
  auto put = [&](Region& r, Inst in) {
    r.push_back(Stmt{uint32_t(p.insts.size()), 0});
    p.insts.push_back(in);
    return in.dst;
  };
  auto op = [&](Region& r, Op o, Reg dst, Reg a, Reg b = kNoReg) {
    Inst in;
    in.op = o;
    in.dst = dst == kNoReg ? p.new_reg(Type::kI32) : dst;
    in.src[0] = a;
    in.src[1] = b;
    return put(r, in);
  };
  auto node = [&](NodeKind k, size_t regions) {
    Node n;
    n.kind = k;
    n.regions.resize(regions);
    p.nodes.push_back(n);
    return uint32_t(p.nodes.size() - 1);
  };
  Inst gi;
  gi.op = Op::kBuiltin;
  gi.imm = uint32_t(Builtin::kGlobalInvocationId);
  gi.dst = p.new_reg(Type::kI32);
  const Reg gid = put(p.body, gi);
  Inst ld;
  ld.op = Op::kLoad;
  ld.space = Space::kStorageBuffer;
  ld.src[0] = op(p.body, Op::kShl, kNoReg, gid, konst(2));
  ld.dst = p.new_reg(Type::kI32);
  const Reg x = put(p.body, ld);
  const uint32_t odd = node(NodeKind::kIf, 2);
  p.nodes[odd].cond = op(p.body, Op::kBitAnd, kNoReg, gid, konst(1));
  p.body.push_back(Stmt{odd, 1});
  const Reg acc = p.new_reg(Type::kI32), i = p.new_reg(Type::kI32);
  op(p.nodes[odd].regions[0], Op::kCopy, acc, x);
  op(p.nodes[odd].regions[0], Op::kCopy, i, konst(0));
  const uint32_t loop = node(NodeKind::kLoop, 2);
  p.nodes[odd].regions[0].push_back(Stmt{loop, 1});
  const uint32_t test = node(NodeKind::kIf, 2), brk = node(NodeKind::kBreak, 0);
  p.nodes[brk].target = loop;
  p.nodes[test].cond = op(p.nodes[loop].regions[0], Op::kSLt, kNoReg, i, konst(5));
  p.nodes[test].regions[1].push_back(Stmt{brk, 1});
  p.nodes[loop].regions[0].push_back(Stmt{test, 1});
  const Reg t = op(p.nodes[loop].regions[0], Op::kIAdd, kNoReg, acc, x);
  const Reg next = op(p.nodes[loop].regions[1], Op::kIAdd, kNoReg, i, konst(1));
  const uint32_t copy_acc = uint32_t(p.insts.size());
  op(p.nodes[loop].regions[1], Op::kCopy, acc, t);
  const uint32_t copy_i = uint32_t(p.insts.size());
  op(p.nodes[loop].regions[1], Op::kCopy, i, next);
  Region& after = p.nodes[odd].regions[0];
  const Reg out = op(after, Op::kIMul, kNoReg, acc, konst(3));
  const Reg base = op(after, Op::kIMul, kNoReg, gid, konst(kOutputSlots * 4));
  for (uint32_t k = 0; k < 2; ++k) {
    Inst st;
    st.op = Op::kStore;
    st.space = Space::kStorageBuffer;
    st.imm = 1;
    st.src[0] = base;
    st.imm2 = k * 4;
    st.src[2] = k ? i : out;
    put(after, st);
  }
  ASSERT_EQ(verify(p), "");
  mark_unmasked_writes(p);
  EXPECT_TRUE(p.insts[copy_acc].imm & kUnmaskedWrite);
  EXPECT_TRUE(p.insts[copy_i].imm & kUnmaskedWrite);
  const Buffers inputs(kInvocations, 7);
  std::vector<uint32_t> want(size_t(kInvocations) * kOutputSlots, 0);
  for (uint32_t l = 1; l < kInvocations; l += 2) {
    want[size_t(l) * kOutputSlots] = inputs.in[l] * 6u * 3u;
    want[size_t(l) * kOutputSlots + 1] = 5;
  }
  for (uint32_t width : {8u, 16u}) {
    EXPECT_EQ(first_exact_difference(want, run_interp(p, width, 7)), "") << "W=" << width;
    EXPECT_EQ(first_exact_difference(want, run_jit(p, width, 7)), "") << "W=" << width;
  }
}

// The watchdog: an endless loop returns the runtime-limit status instead of hanging.
TEST(JitDiff, EndlessLoopStopsAtTheBudget) {
  ir::Program p;
  p.stage = abi::Stage::kCompute;
  p.local_size[0] = 8;
  ir::Reg one = p.new_reg(ir::Type::kI32);
  p.regs[one].is_const = true;
  p.regs[one].value = 1;
  ir::Reg x = p.new_reg(ir::Type::kI32);
  ir::Inst inc;
  inc.op = ir::Op::kIAdd;
  inc.dst = x;
  inc.src[0] = x;
  inc.src[1] = one;
  p.insts.push_back(inc);
  ir::Node loop;
  loop.kind = ir::NodeKind::kLoop;
  loop.regions = {ir::Region{ir::Stmt{0, 0}}, ir::Region{}};
  p.nodes.push_back(loop);
  p.body.push_back(ir::Stmt{0, 1});
  std::shared_ptr<const jit::Code> code;
  ASSERT_TRUE(jit::compile(p, 8, code).is_ok());
  abi::Resources res;
  abi::ComputeWorkgroup wg;
  Status st = jit::run_workgroup(*code, p, res, wg, 100000);
  EXPECT_EQ(st.code, StatusCode::kRuntimeLimit);
}

// Identical programs share code; a different width does not.
TEST(JitDiff, CompiledCodeIsCachedByProgramAndWidth) {
  ir::Program a = random_program(7, kInvocations), b = random_program(7, kInvocations);
  std::shared_ptr<const jit::Code> ca, cb, c16;
  ASSERT_TRUE(jit::compile(a, 8, ca).is_ok());
  ASSERT_TRUE(jit::compile(b, 8, cb).is_ok());
  ASSERT_TRUE(jit::compile(b, 16, c16).is_ok());
  EXPECT_EQ(ca.get(), cb.get());
  EXPECT_NE(ca.get(), c16.get());
  EXPECT_EQ(c16->width, 16u);
}

// Random programs with barriers between shared-memory writes and reads of
// other invocations' words: the JIT's coroutines (one per SIMD group) see
// every group's writes after the barrier, as the interpreter's lockstep does.
TEST(JitDiff, RandomProgramsWithBarriersMatch) {
  uint32_t with_barriers = 0;
  for (uint32_t seed = 3000; seed < 3200 && with_barriers < 12; ++seed) {
    ir::Program p = marked_program(seed);
    if (!p.uses_barrier) continue;
    ++with_barriers;
    ASSERT_EQ(ir::verify(p), "") << "seed " << seed;
    std::vector<uint32_t> ref = run_interp(p, 8, seed);
    for (uint32_t width : {8u, 16u})
      ASSERT_EQ(first_difference(ref, run_jit(p, width, seed)), "") << "seed " << seed << " W=" << width << "\n"
                                                                    << ir::dump(p);
  }
  EXPECT_EQ(with_barriers, 12u);
}

// Programs the JIT does not take are refused with a status, not a crash:
// barriers outside compute programs.
TEST(JitDiff, BarriersOutsideComputeAreRefused) {
  ir::Program p = random_program(3, kInvocations);
  p.stage = abi::Stage::kFragment;
  p.uses_barrier = true;
  std::shared_ptr<const jit::Code> code;
  Status st = jit::compile(p, 8, code);
  EXPECT_EQ(st.code, StatusCode::kUnsupported);
  EXPECT_EQ(code, nullptr);
}

}  // namespace
}  // namespace mosaic::test
