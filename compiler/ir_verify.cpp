// IR verifier: catches lowering and pass bugs before a backend runs the IR.
#include <vector>

#include "compiler/ir.h"
#include "compiler/subgroup.h"

namespace mosaic::ir {

namespace {
struct Verifier {
  const Program& p;
  std::string err;
  std::vector<uint8_t> seen_inst, seen_node;
  std::vector<uint32_t> stack;  // enclosing construct nodes

  void fail(const std::string& m) {
    if (err.empty()) err = m;
  }
  bool reg_ok(Reg r) const { return r == kNoReg || r < p.regs.size(); }

  void inst(uint32_t i) {
    if (i >= p.insts.size()) return fail("statement refers to a missing instruction");
    if (seen_inst[i]++) return fail("instruction " + std::to_string(i) + " appears twice");
    const Inst& in = p.insts[i];
    for (Reg s : in.src)
      if (!reg_ok(s)) return fail("instruction " + std::to_string(i) + " reads a bad register");
    if (!reg_ok(in.dst)) return fail("bad destination");
    if (in.dst != kNoReg && p.regs[in.dst].is_const) return fail("instruction writes a constant register");
    if (is_pure(in.op)) {
      for (int k = 0; k < op_arity(in.op); ++k)
        if (in.src[k] == kNoReg) return fail(std::string(op_name(in.op)) + " is missing an operand");
      if (in.dst == kNoReg) return fail("pure instruction without a result");
    } else if (is_load(in.op) || is_store(in.op) || is_atomic(in.op) || in.op == Op::kArrayLength) {
      if (in.space == Space::kNone) return fail("memory access without a space");
      if (is_narrow_access(in.op) && in.space != Space::kStorageBuffer && in.space != Space::kUniform &&
          in.space != Space::kPushConstant && in.space != Space::kPhysical)
        return fail("8/16-bit access outside an explicitly laid out space");
      if ((in.space == Space::kStorageBuffer || in.space == Space::kUniform) && in.imm >= p.bindings.size())
        return fail("memory access to a missing binding");
      if (is_store(in.op) && in.src[2] == kNoReg) return fail("store without a value");
    } else if (in.op == Op::kAtomic64) {
      if (in.imm2 >= p.atomics64.size()) return fail("Atomic64 without operands");
      const Atomic64& w = p.atomics64[in.imm2];
      bool ok = in.space == Space::kStorageBuffer || in.space == Space::kWorkgroup || in.space == Space::kPhysical;
      ok = ok && (in.space != Space::kStorageBuffer || in.imm < p.bindings.size());
      for (int k = 0; k < 2; ++k) ok = ok && w.value[k] != kNoReg && reg_ok(w.value[k]) && w.cmp[k] != kNoReg && reg_ok(w.cmp[k]);
      if (w.op != Op::kStore)
        for (Reg r : w.result) ok = ok && r != kNoReg && r < p.regs.size() && !p.regs[r].is_const;
      if (!ok) return fail("Atomic64 instruction " + std::to_string(i) + " has bad operands");
    } else if (in.op == Op::kImage) {
      if (in.imm >= p.images.size()) return fail("image instruction without operands");
      const ImageInst& ii = p.images[in.imm];
      bool ok = ii.image_slot < p.bindings.size() && (ii.sampler_slot == ~0u || ii.sampler_slot < p.bindings.size());
      ii.for_each_src([&](Reg r) { ok = ok && reg_ok(r); });
      for (Reg r : ii.result) ok = ok && r != kNoReg && r < p.regs.size() && !p.regs[r].is_const;
      if (!ok) return fail("image instruction " + std::to_string(i) + " has bad operands");
    } else if (in.op == Op::kSubgroup) {
      const SubgroupKind k = subgroup_kind(in.imm);
      uint32_t id;
      const bool arith = k >= SubgroupKind::kReduce;
      if (k >= SubgroupKind::kCount_ || in.dst == kNoReg || (k != SubgroupKind::kElect && in.src[0] == kNoReg) ||
          (arith && !subgroup_identity(subgroup_op(in.imm), id)))
        return fail("malformed subgroup instruction " + std::to_string(i));
    } else if (in.op == Op::kEmit && (in.imm > 1 || p.stage != abi::Stage::kGeometry)) {
      return fail("emit outside a geometry stage");
    } else if (in.op == Op::kBuiltin && in.imm >= static_cast<uint32_t>(Builtin::kCount_)) {
      return fail("unknown built-in");
    }
  }

  bool encloses(uint32_t target, NodeKind want_any_of_loop_only) const {
    for (uint32_t n : stack)
      if (n == target) return want_any_of_loop_only != NodeKind::kLoop || p.nodes[n].kind == NodeKind::kLoop;
    return false;
  }

  void region(const Region& r) {
    for (Stmt s : r) {
      if (!err.empty()) return;
      if (!s.is_node) { inst(s.index); continue; }
      if (s.index >= p.nodes.size()) return fail("statement refers to a missing node");
      if (seen_node[s.index]++) return fail("node appears twice");
      const Node& n = p.nodes[s.index];
      switch (n.kind) {
        case NodeKind::kIf:
          if (n.regions.size() != 2 || !reg_ok(n.cond) || n.cond == kNoReg) return fail("malformed if");
          break;
        case NodeKind::kLoop:
          if (n.regions.size() != 2) return fail("malformed loop");
          break;
        case NodeKind::kSwitch:
          if (n.cases.size() != n.regions.size() || n.cond == kNoReg) return fail("malformed switch");
          break;
        case NodeKind::kBreak:
          if (!encloses(n.target, NodeKind::kBreak)) return fail("break to a construct that does not enclose it");
          break;
        case NodeKind::kContinue:
          if (!encloses(n.target, NodeKind::kLoop)) return fail("continue outside its loop");
          break;
        case NodeKind::kFallThrough:
          if (!encloses(n.target, NodeKind::kBreak) || p.nodes[n.target].kind != NodeKind::kSwitch)
            return fail("fall-through outside a switch");
          break;
        default: break;
      }
      stack.push_back(s.index);
      for (const Region& sub : n.regions) region(sub);
      stack.pop_back();
    }
  }
};
}  // namespace

std::string verify(const Program& p) {
  Verifier v{p, {}, std::vector<uint8_t>(p.insts.size(), 0), std::vector<uint8_t>(p.nodes.size(), 0), {}};
  v.region(p.body);
  return v.err;
}

}  // namespace mosaic::ir
