#include "random_program.h"

#include <random>
#include <vector>

#include "compiler/subgroup.h"

namespace mosaic::test {
using namespace ir;

namespace {

const uint32_t kSpecial[] = {0u, 1u, 2u, 0xffffffffu, 0x80000000u, 0x7fffffffu, 31u, 32u, 33u,
                             0x3f800000u /*1.0*/, 0xbf800000u /*-1.0*/, 0x80000000u /*-0.0*/, 0x7f800000u /*inf*/,
                             0xff800000u, 0x7fc00000u /*qNaN*/, 0x7f800001u /*sNaN*/, 0xffc00001u, 0x00000001u /*denorm*/,
                             0x807fffffu, 0x00800000u /*min normal*/, 0x7f7fffffu /*max*/, 0x3f000000u /*0.5*/,
                             0x4f000000u /*2^31*/, 0xcf000000u, 0x4f800000u /*2^32*/, 0x40490fdbu /*pi*/,
                             0x3effffffu, 0x4b000001u, 0xc0200000u /*-2.5*/, 0x3fc00000u /*1.5*/,
                             // high words of doubles (the D* ops): 1.0, -2.5, inf, qNaN, 2^31, 2^63, 2^64, denormal
                             0x3ff00000u, 0xc0040000u, 0x7ff00000u, 0x7ff80000u, 0x41e00000u, 0x43e00000u, 0x43f00000u,
                             0x000fffffu};

struct Gen {
  Program p;
  std::mt19937 rng;
  std::vector<Reg> pool;  // registers readable at the current point (dominating writes)
  std::vector<Reg> last_defs;  // what the last region() defined at its top level
  std::vector<uint8_t> hidden;  // registers not stored at the end: temporaries seen only through their uses
  Reg last_pure = kNoReg;
  Reg gid = kNoReg;
  uint32_t insts_left = 160;

  explicit Gen(uint32_t seed) : rng(seed) {}
  uint32_t pick(uint32_t n) { return static_cast<uint32_t>(rng() % n); }
  bool chance(uint32_t percent) { return pick(100) < percent; }

  Reg constant(uint32_t v, Type t = Type::kI32) {
    Reg r = p.new_reg(t);
    p.regs[r].is_const = true;
    p.regs[r].value = v;
    return r;
  }
  Reg random_constant() {
    if (chance(60)) return constant(kSpecial[pick(sizeof(kSpecial) / 4)]);
    if (chance(50)) return constant(pick(64));
    return constant(static_cast<uint32_t>(rng()));
  }
  Reg operand() {
    if (pool.empty() || chance(15)) return random_constant();
    return pool[pick(static_cast<uint32_t>(pool.size()))];
  }
  void emit(Region& r, const Inst& in) {
    r.push_back(Stmt{static_cast<uint32_t>(p.insts.size()), 0});
    p.insts.push_back(in);
    if (insts_left) --insts_left;
  }
  Reg op(Region& r, Op o, Reg a, Reg b = kNoReg, Reg c = kNoReg, Reg d = kNoReg) {
    Inst in;
    in.op = o;
    in.dst = p.new_reg(Type::kI32);
    in.src[0] = a; in.src[1] = b; in.src[2] = c; in.src[3] = d;
    emit(r, in);
    return in.dst;
  }
  uint32_t node(NodeKind k) {
    Node n;
    n.kind = k;
    p.nodes.push_back(n);
    return static_cast<uint32_t>(p.nodes.size() - 1);
  }
  void put_node(Region& r, uint32_t idx) { r.push_back(Stmt{idx, 1}); }

  void pure(Region& r) {
    static const Op kOps[] = {
#define MOSAIC_X(n, ar) Op::k##n,
        MOSAIC_IR_PURE_OPS(MOSAIC_X)
#undef MOSAIC_X
    };
    Op o = kOps[pick(sizeof(kOps) / sizeof(kOps[0]))];
    Inst in;
    in.op = o;
    in.dst = p.new_reg(Type::kI32);
    for (int k = 0; k < op_arity(o); ++k) in.src[k] = operand();
    emit(r, in);
    pool.push_back(in.dst);
    last_pure = in.dst;
    // Temporaries read only where they are defined are the writes that
    // may ignore the mask (compiler/write_masks.cpp).
    if (chance(40)) hide(in.dst);
  }
  void hide(Reg r) {
    if (hidden.size() <= r) hidden.resize(r + 1, 0);
    hidden[r] = 1;
  }
  // A derivative (it reads the quad's other lanes, active or not).
  void deriv(Region& r) {
    Inst in;
    in.op = Op::kDeriv;
    in.type = Type::kF32;
    in.imm = pick(2);
    in.imm2 = pick(2);
    // Mostly a value just computed: a write whose mask the derivative depends on.
    in.src[0] = last_pure != kNoReg && chance(70) ? last_pure : operand();
    in.dst = p.new_reg(Type::kI32);
    emit(r, in);
    pool.push_back(in.dst);
  }
  // A cross-lane op of any kind on random operands, lane operands mostly in 0..7.
  void subgroup(Region& r) {
    static const Op kCombine[] = {Op::kIAdd, Op::kIMul, Op::kSMin, Op::kUMin, Op::kSMax, Op::kUMax, Op::kBitAnd,
                                  Op::kBitOr, Op::kBitXor, Op::kFAdd, Op::kFMul, Op::kFMin, Op::kFMax, Op::kLAnd,
                                  Op::kLOr, Op::kLNe};
    const auto kind = static_cast<SubgroupKind>(pick(uint32_t(SubgroupKind::kCount_)));
    Op combine = Op::kCopy;
    if (kind == SubgroupKind::kAllEqual) combine = chance(50) ? Op::kIEq : Op::kFOrdEq;
    if (kind >= SubgroupKind::kReduce) combine = kCombine[pick(sizeof(kCombine) / sizeof(kCombine[0]))];
    Inst in;
    in.op = Op::kSubgroup;
    in.imm = subgroup_imm(kind, combine);
    in.imm2 = 1u << pick(4);
    in.src[0] = operand();
    in.src[1] = chance(70) ? op(r, Op::kBitAnd, operand(), constant(7)) : operand();
    in.dst = p.new_reg(Type::kI32);
    emit(r, in);
    pool.push_back(in.dst);
  }
  // Top level only (workgroup-uniform control flow, which barriers need):
  // each invocation writes its word of one half of shared memory, a barrier,
  // then it reads another invocation's word of that half. Halves alternate,
  // so no read races with a write: both backends must read the same values.
  uint32_t invocations = 0;
  uint32_t exchanges = 0;
  void exchange(Region& r) {
    Inst bi;
    bi.op = Op::kBuiltin;
    bi.imm = static_cast<uint32_t>(Builtin::kLocalInvocationIndex);
    bi.dst = p.new_reg(Type::kI32);
    emit(r, bi);
    const Reg lid = bi.dst;
    const uint32_t half = (exchanges++ % 2) * invocations * 4;
    Inst st;
    st.op = Op::kStore;
    st.space = Space::kWorkgroup;
    st.src[0] = op(r, Op::kShl, lid, constant(2));
    st.imm2 = half;
    st.src[2] = operand();
    emit(r, st);
    Inst bar;
    bar.op = Op::kBarrier;
    emit(r, bar);
    p.uses_barrier = true;
    // another invocation: (lid * odd + k) mod invocations, invocations a power of two
    Reg other = op(r, Op::kBitAnd, op(r, Op::kIAdd, op(r, Op::kIMul, lid, constant(pick(16) * 2 + 1)), constant(pick(64))),
                   constant(invocations - 1));
    Inst ld;
    ld.op = Op::kLoad;
    ld.space = Space::kWorkgroup;
    ld.src[0] = op(r, Op::kShl, other, constant(2));
    ld.imm2 = half;
    ld.dst = p.new_reg(Type::kI32);
    emit(r, ld);
    pool.push_back(ld.dst);
  }
  Reg own_slot(Region& r) {  // byte offset of one of this invocation's output words
    Reg base = op(r, Op::kIMul, gid, constant(kOutputSlots * 4));
    return op(r, Op::kIAdd, base, constant(pick(kOutputSlots) * 4));
  }
  void memory(Region& r) {
    Inst in;
    in.type = Type::kI32;
    switch (pick(6)) {
      case 0:
      case 1: {  // input buffer: in range, out of range, or a descriptor index beyond the binding
        in.op = Op::kLoad;
        in.space = Space::kStorageBuffer;
        in.imm = 0;
        in.src[0] = chance(80) ? op(r, Op::kBitAnd, operand(), constant(0x3fc)) : operand();
        if (chance(20)) {  // 8/16-bit loads at any byte, the last ones partly past the end
          in.op = chance(50) ? Op::kLoad8 : Op::kLoad16;
          in.src[0] = op(r, Op::kBitAnd, operand(), constant(0x3ff));
        }
        if (chance(15)) in.src[1] = op(r, Op::kBitAnd, operand(), constant(1));
        in.imm2 = chance(20) ? pick(8) * 4 : 0;
        in.dst = p.new_reg(Type::kI32);
        emit(r, in);
        pool.push_back(in.dst);
        return;
      }
      case 2: {  // own output words, sometimes redirected out of range (dropped)
        in.op = chance(80) ? Op::kStore : static_cast<Op>(uint32_t(Op::kAtomicAdd) + pick(11));
        in.space = Space::kStorageBuffer;
        in.imm = 1;
        Reg slot = own_slot(r);
        in.src[0] = chance(85) ? slot : op(r, Op::kIAdd, slot, constant(0x7ffffff0u));
        in.src[2] = operand();
        in.src[3] = operand();
        if (in.op == Op::kStore && chance(25)) {  // 8/16-bit stores into the own word's bytes
          in.op = chance(50) ? Op::kStore8 : Op::kStore16;
          in.imm2 = in.op == Op::kStore8 ? pick(4) : pick(2) * 2;
        }
        if (!is_store(in.op)) {
          in.dst = p.new_reg(Type::kI32);
          pool.push_back(in.dst);
        }
        emit(r, in);
        return;
      }
      case 3: {  // private: constant or dynamic word, sometimes past the end
        in.op = Op::kStore;
        in.space = Space::kPrivate;
        in.src[0] = chance(50) ? constant(pick(20) * 4) : op(r, Op::kBitAnd, operand(), constant(0x7c));
        in.src[2] = operand();
        emit(r, in);
        return;
      }
      case 4: {
        in.op = Op::kLoad;
        in.space = Space::kPrivate;
        in.src[0] = chance(50) ? constant(pick(20) * 4) : op(r, Op::kBitAnd, operand(), constant(0x7c));
        in.dst = p.new_reg(Type::kI32);
        emit(r, in);
        pool.push_back(in.dst);
        return;
      }
      default: {
        in.op = Op::kBuiltin;
        static const Builtin kB[] = {Builtin::kGlobalInvocationId, Builtin::kLocalInvocationId,
                                     Builtin::kLocalInvocationIndex, Builtin::kWorkgroupId, Builtin::kNumWorkgroups,
                                     Builtin::kWorkgroupSize};
        in.imm = static_cast<uint32_t>(kB[pick(6)]);
        in.imm2 = pick(3);
        in.dst = p.new_reg(Type::kI32);
        emit(r, in);
        pool.push_back(in.dst);
        return;
      }
    }
  }

  // `open`: enclosing constructs (targets for Break), `loops`: enclosing loops.
  Region region(int depth, std::vector<uint32_t>& open, std::vector<uint32_t>& loops) {
    Region r;
    const size_t pool_mark = pool.size();
    uint32_t n = 1 + pick(6);
    for (uint32_t i = 0; i < n && insts_left; ++i) {
      uint32_t k = pick(100);
      if (k < 50) pure(r);
      else if (k < 68) memory(r);
      else if (k < 76 && depth < 3) if_node(r, depth, open, loops);
      else if (k < 83 && depth < 3) loop_node(r, depth, open, loops);
      else if (k < 88 && depth < 3) switch_node(r, depth, open, loops);
      else if (k < 93 && !open.empty()) {  // Break or Continue to any enclosing construct, under a condition
        uint32_t jump = loops.empty() || chance(50) ? node(NodeKind::kBreak) : node(NodeKind::kContinue);
        p.nodes[jump].target = p.nodes[jump].kind == NodeKind::kBreak ? open[pick(uint32_t(open.size()))]
                                                                     : loops[pick(uint32_t(loops.size()))];
        conditional(r, jump, open);
      } else if (k < 95) {
        conditional(r, node(NodeKind::kReturn), open);
      } else if (k < 96) {
        subgroup(r);
      } else if (k < 99) {
        deriv(r);
      } else if (depth == 0) {
        exchange(r);
      } else {
        pure(r);
      }
    }
    last_defs.assign(pool.begin() + std::ptrdiff_t(pool_mark), pool.end());
    pool.resize(pool_mark);  // values defined here do not dominate what follows the construct
    return r;
  }
  // if (operand) { jump }
  void conditional(Region& r, uint32_t jump, std::vector<uint32_t>& open) {
    uint32_t n = node(NodeKind::kIf);
    p.nodes[n].cond = op(r, Op::kIEq, op(r, Op::kBitAnd, operand(), constant(3)), constant(pick(4)));
    p.nodes[n].regions.resize(2);
    open.push_back(n);
    Region then;
    put_node(then, jump);
    open.pop_back();
    p.nodes[n].regions[0] = then;
    put_node(r, n);
  }
  void if_node(Region& r, int depth, std::vector<uint32_t>& open, std::vector<uint32_t>& loops) {
    uint32_t n = node(NodeKind::kIf);
    p.nodes[n].cond = chance(70) ? op(r, Op::kULt, op(r, Op::kBitAnd, operand(), constant(7)), constant(pick(8))) : operand();
    open.push_back(n);
    Region a = region(depth + 1, open, loops);
    Region b = chance(60) ? region(depth + 1, open, loops) : Region{};
    open.pop_back();
    p.nodes[n].regions = {a, b};
    put_node(r, n);
  }
  void loop_node(Region& r, int depth, std::vector<uint32_t>& open, std::vector<uint32_t>& loops) {
    // counter = 0; limit = x & 7; [acc = y;]
    // loop { if (counter >= limit) break; body } continue { [acc = acc op z;] counter += 1 }
    // counter and acc (phis) are readable after the loop.
    Reg counter = op(r, Op::kCopy, constant(0));
    const Reg acc = chance(50) ? op(r, Op::kCopy, operand()) : kNoReg;
    // A constant limit now and then: the trip count is then the same in every
    // lane, and the loop runs in lockstep unless a lane leaves it early
    // (ir::lockstep_loops: its continue construct's writes take every lane).
    Reg limit = op(r, Op::kBitAnd, chance(50) ? random_constant() : operand(), constant(7));
    uint32_t n = node(NodeKind::kLoop);
    open.push_back(n);
    loops.push_back(n);
    Region body;
    uint32_t exit = node(NodeKind::kIf);
    p.nodes[exit].cond = op(body, Op::kUGe, counter, limit);
    uint32_t brk = node(NodeKind::kBreak);
    p.nodes[brk].target = n;
    p.nodes[exit].regions = {Region{Stmt{brk, 1}}, Region{}};
    put_node(body, exit);
    if (chance(30)) {  // lanes that skip the body's values, then run the continue construct
      uint32_t cont = node(NodeKind::kContinue);
      p.nodes[cont].target = n;
      conditional(body, cont, open);
    }
    pool.push_back(counter);
    if (acc != kNoReg) pool.push_back(acc);
    Region rest = region(depth + 1, open, loops);
    const std::vector<Reg> body_defs = last_defs;
    body.insert(body.end(), rest.begin(), rest.end());
    if (acc != kNoReg) pool.pop_back();
    pool.pop_back();
    Region cont;
    if (!body_defs.empty() && chance(60))  // a body value read in the continue construct
      op(cont, Op::kBitXor, body_defs[pick(uint32_t(body_defs.size()))], operand());
    if (acc != kNoReg) {
      Inst step;
      step.op = chance(50) ? Op::kIAdd : Op::kFMul;
      step.dst = acc;
      step.src[0] = acc;
      step.src[1] = !body_defs.empty() && chance(50) ? body_defs[pick(uint32_t(body_defs.size()))] : operand();
      emit(cont, step);
    }
    Inst inc;
    inc.op = Op::kIAdd;
    inc.dst = counter;
    inc.src[0] = counter;
    inc.src[1] = constant(1);
    emit(cont, inc);
    loops.pop_back();
    open.pop_back();
    p.nodes[n].regions = {body, cont};
    put_node(r, n);
    pool.push_back(counter);
    if (acc != kNoReg) pool.push_back(acc);
    if (chance(50)) {  // seen only through what reads them after the loop (not stored at the end)
      hide(counter);
      if (acc != kNoReg) hide(acc);
    }
  }
  void switch_node(Region& r, int depth, std::vector<uint32_t>& open, std::vector<uint32_t>& loops) {
    uint32_t n = node(NodeKind::kSwitch);
    p.nodes[n].cond = op(r, Op::kBitAnd, operand(), constant(3));
    open.push_back(n);
    std::vector<SwitchCase> cases(3);
    cases[0].values = {0};
    cases[1].values = {1, 2};
    cases[2].is_default = true;
    if (chance(50)) std::swap(cases[1], cases[2]);
    std::vector<Region> regions;
    for (size_t i = 0; i < cases.size(); ++i) {
      Region c;
      if (chance(40)) {  // an edge copy for direct entries only
        cases[i].prologue = 1;
        pure(c);
      }
      Region body = region(depth + 1, open, loops);
      c.insert(c.end(), body.begin(), body.end());
      if (i + 1 < cases.size() && chance(40)) {
        uint32_t ft = node(NodeKind::kFallThrough);
        p.nodes[ft].target = n;
        put_node(c, ft);
      }
      regions.push_back(c);
    }
    open.pop_back();
    p.nodes[n].cases = cases;
    p.nodes[n].regions = regions;
    put_node(r, n);
  }
};

}  // namespace

Program random_program(uint32_t seed, uint32_t invocations) {
  Gen g(seed);
  Program& p = g.p;
  p.stage = abi::Stage::kCompute;
  p.entry_name = "random";
  p.local_size[0] = invocations;
  p.private_bytes = 64;  // 16 words; offsets up to 19 words test the bounds
  p.has_side_effects = true;
  Binding in, out;
  in.space = out.space = Space::kStorageBuffer;
  out.binding = 1;
  out.written = true;
  p.bindings = {in, out};
  Region& body = p.body;
  Inst bi;
  bi.op = Op::kBuiltin;
  bi.imm = static_cast<uint32_t>(Builtin::kGlobalInvocationId);
  bi.dst = p.new_reg(Type::kI32);
  g.emit(body, bi);
  g.gid = bi.dst;
  g.pool.push_back(g.gid);
  for (int k = 0; k < 4; ++k) {  // per-lane varied inputs
    Inst ld;
    ld.op = Op::kLoad;
    ld.space = Space::kStorageBuffer;
    ld.src[0] = g.op(body, Op::kShl, g.op(body, Op::kIAdd, g.gid, g.constant(uint32_t(k) * 37)), g.constant(2));
    ld.dst = p.new_reg(Type::kI32);
    g.emit(body, ld);
    g.pool.push_back(ld.dst);
  }
  std::vector<uint32_t> open, loops;
  g.insts_left = 160;
  g.invocations = invocations;
  p.shared_bytes = 2 * invocations * 4;
  Region main = g.region(0, open, loops);
  body.insert(body.end(), main.begin(), main.end());
  if (g.chance(30)) g.exchange(body);
  // Every invocation stores every register an instruction wrote to its own
  // output words, so no wrong value can go unseen.
  std::vector<uint8_t> seen(p.regs.size(), 0);
  std::vector<Reg> written;
  for (const Inst& in : p.insts)
    if (in.dst != kNoReg && !seen[in.dst] && !(in.dst < g.hidden.size() && g.hidden[in.dst])) {
      seen[in.dst] = 1;
      written.push_back(in.dst);
    }
  Reg base = g.op(body, Op::kIMul, g.gid, g.constant(kOutputSlots * 4));
  for (uint32_t k = 0; k < kOutputSlots && k < written.size(); ++k) {
    Inst st;
    st.op = Op::kStore;
    st.space = Space::kStorageBuffer;
    st.imm = 1;
    st.src[0] = base;
    st.imm2 = k * 4;
    st.src[2] = written[k];
    g.emit(body, st);
  }
  return p;
}

}  // namespace mosaic::test
