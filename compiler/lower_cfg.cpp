// Structurisation: SPIR-V's structured CFG (merge and continue annotations)
// becomes the IR's construct tree. Blocks are visited once each, dominators
// first, so SSA definitions precede their uses in the tree. Every branch is
// classified against the stack of enclosing constructs: to a loop's continue
// target (Continue), to a construct's merge (Break), to a switch case (case
// fall-through), back to a loop header (end of the continue construct), or to
// an ordinary block, which is walked in the same region. OpPhi becomes copies
// on each incoming edge, executed under the mask of the lanes taking it.
#include <algorithm>
#include <spirv/unified1/spirv.hpp11>

#include "compiler/lower.h"
#include "compiler/spirv_tables.h"

namespace mosaic::lower {
using spv::Op;

namespace {

struct Exit {
  bool is_exit = false;
  bool back_edge = false;
  ir::NodeKind kind = ir::NodeKind::kBreak;
  uint32_t node = 0;
};

struct Walker {
  Ctx& c;

  const spirv::Instruction& inst(uint32_t i) const { return c.m.insts[i]; }

  Exit classify(uint32_t target) const {
    for (size_t i = c.stack.size(); i-- > 0;) {
      const Construct& k = c.stack[i];
      if (k.kind == ir::NodeKind::kLoop) {
        if (target == k.cont) return {true, false, ir::NodeKind::kContinue, k.node};
        if (target == k.header) return {true, true, ir::NodeKind::kBreak, 0};
      }
      if (target == k.merge) return {true, false, ir::NodeKind::kBreak, k.node};
      if (k.kind == ir::NodeKind::kSwitch &&
          std::find(k.case_labels.begin(), k.case_labels.end(), target) != k.case_labels.end())
        return {true, false, ir::NodeKind::kFallThrough, k.node};
    }
    return {};
  }

  void emit_exit(const Exit& e) {
    if (e.back_edge) return;  // falling off the continue construct loops again
    uint32_t n = c.new_node(e.kind, 0);
    c.p.nodes[n].target = e.node;
  }

  // OpPhi copies for the edge from -> to. Two-phase when several phis of the
  // block are assigned together (they read each other's old values).
  void emit_edge(uint32_t from, uint32_t to) {
    auto it = c.blocks.find(to);
    if (it == c.blocks.end()) return;
    std::vector<std::pair<std::vector<Reg>, std::vector<Reg>>> copies;  // dst, src
    for (uint32_t i = it->second.first; i < c.m.insts.size() && inst(i).opcode == static_cast<uint16_t>(Op::OpPhi); ++i) {
      const spirv::Instruction& phi = inst(i);
      for (uint32_t k = 2; k + 1 < c.m.operand_count(phi); k += 2) {
        if (c.m.operand(phi, k + 1) != from) continue;
        copies.emplace_back(c.vals[phi.result_id], c.val(c.m.operand(phi, k)));
        break;
      }
    }
    if (c.failed()) return;
    auto copy = [&](Reg dst, Reg src) {
      ir::Inst in;
      in.op = ir::Op::kCopy;
      in.type = c.p.regs[dst].type;
      in.dst = dst;
      in.src[0] = src;
      c.emit_inst(in);
    };
    if (copies.size() == 1) {
      for (size_t k = 0; k < copies[0].first.size() && k < copies[0].second.size(); ++k) copy(copies[0].first[k], copies[0].second[k]);
      return;
    }
    std::vector<std::vector<Reg>> temps;
    for (auto& [dst, src] : copies) {
      std::vector<Reg> t;
      for (Reg s : src) t.push_back(c.emit(ir::Op::kCopy, c.p.regs[s].type, s));
      temps.push_back(std::move(t));
    }
    for (size_t i = 0; i < copies.size(); ++i)
      for (size_t k = 0; k < copies[i].first.size() && k < temps[i].size(); ++k) copy(copies[i].first[k], temps[i][k]);
  }

  uint32_t go(uint32_t from, uint32_t to) {
    emit_edge(from, to);
    Exit e = classify(to);
    if (e.is_exit) { emit_exit(e); return 0; }
    return to;
  }
  uint32_t proceed(uint32_t merge) {
    Exit e = classify(merge);
    if (e.is_exit) { emit_exit(e); return 0; }
    return merge;
  }

  void walk(uint32_t label) {
    while (label && !c.failed()) {
      auto it = c.blocks.find(label);
      if (it == c.blocks.end()) { c.fail(StatusCode::kInvalidSpirv, "branch to an unknown block"); return; }
      if (it->second.visited) { c.unsupported("unstructured control flow (block %" + std::to_string(label) + " reached twice)"); return; }
      it->second.visited = true;
      label = block(it->second);
    }
  }

  void body(const Block& b) {
    for (uint32_t i = b.first; i < b.terminator && !c.failed(); ++i) {
      const spirv::Instruction& in = inst(i);
      auto op = static_cast<Op>(in.opcode);
      if (op == Op::OpPhi || op == Op::OpSelectionMerge || op == Op::OpLoopMerge || op == Op::OpLine ||
          op == Op::OpNoLine || op == Op::OpNop)
        continue;
      if (op == Op::OpExtInst && c.m.operand(in, 2) != c.glsl_set) continue;  // NonSemantic.* debug info
      if (op == Op::OpDemoteToHelperInvocation) {
        c.new_node(ir::NodeKind::kDemote, 0);
        c.p.discards = true;
        continue;
      }
      if (op == Op::OpEmitVertex || op == Op::OpEndPrimitive || op == Op::OpEmitStreamVertex ||
          op == Op::OpEndStreamPrimitive) {
        emit(in);
        continue;
      }
      if (lower_image_inst(c, in) || lower_float64_inst(c, in) || lower_int64_inst(c, in) || lower_small_int_inst(c, in) ||
          lower_float16_inst(c, in) || lower_memory_inst(c, in) || lower_arith_inst(c, in) ||
          lower_glsl_inst(c, in) || lower_matrix_inst(c, in) || lower_dot_inst(c, in) || lower_subgroup_inst(c, in))
        continue;
      c.unsupported(std::string("instruction ") + spirv::opcode_name(in.opcode));
    }
  }

  // Geometry EmitVertex / EndPrimitive: stream 0 only (no geometryStreams).
  void emit(const spirv::Instruction& in) {
    auto op = static_cast<Op>(in.opcode);
    if (c.p.stage != abi::Stage::kGeometry) { c.fail(StatusCode::kInvalidSpirv, "EmitVertex outside a geometry shader"); return; }
    uint32_t stream = 0;
    if ((op == Op::OpEmitStreamVertex || op == Op::OpEndStreamPrimitive) &&
        (!c.const_u32(c.m.operand(in, 0), stream) || stream != 0)) {
      c.unsupported("geometry stream other than 0");
      return;
    }
    ir::Inst e;
    e.op = ir::Op::kEmit;
    e.imm = op == Op::OpEmitVertex || op == Op::OpEmitStreamVertex ? 0 : 1;
    c.emit_inst(e);
  }

  struct Saved { int32_t node; uint32_t region; };
  Saved save() const { return {c.cur_node, c.cur_region}; }
  void restore(Saved s) { c.cur_node = s.node; c.cur_region = s.region; }
  void enter(uint32_t node, uint32_t region) { c.cur_node = static_cast<int32_t>(node); c.cur_region = region; }

  uint32_t block(const Block& b) {
    // Constructs nest through recursion here; bound it so no module can exhaust the stack.
    if (c.stack.size() > 200) { c.unsupported("control flow nested deeper than 200 constructs"); return 0; }
    const spirv::Instruction* merge = b.merge_inst != ~0u ? &inst(b.merge_inst) : nullptr;
    if (merge && merge->opcode == static_cast<uint16_t>(Op::OpLoopMerge)) {
      uint32_t m = c.m.operand(*merge, 0), cont = c.m.operand(*merge, 1);
      uint32_t node = c.new_node(ir::NodeKind::kLoop, 2);
      Saved s = save();
      c.stack.push_back(Construct{ir::NodeKind::kLoop, node, m, cont, b.label, {}});
      enter(node, 0);
      body(b);
      walk(terminator(b, 0));
      if (cont != b.label) {
        enter(node, 1);
        walk(cont);
      }
      c.stack.pop_back();
      restore(s);
      return proceed(m);
    }
    body(b);
    if (c.failed()) return 0;
    return terminator(b, merge ? c.m.operand(*merge, 0) : 0);
  }

  uint32_t terminator(const Block& b, uint32_t sel_merge) {
    if (c.failed()) return 0;
    const spirv::Instruction& t = inst(b.terminator);
    switch (static_cast<Op>(t.opcode)) {
      case Op::OpBranch: return go(b.label, c.m.operand(t, 0));
      case Op::OpBranchConditional: {
        Reg cond = c.scalar(c.m.operand(t, 0));
        uint32_t tt = c.m.operand(t, 1), ff = c.m.operand(t, 2);
        if (sel_merge) {
          uint32_t node = c.new_node(ir::NodeKind::kIf, 2);
          c.p.nodes[node].cond = cond;
          Saved s = save();
          c.stack.push_back(Construct{ir::NodeKind::kIf, node, sel_merge, 0, 0, {}});
          enter(node, 0);
          walk(go(b.label, tt));
          enter(node, 1);
          walk(go(b.label, ff));
          c.stack.pop_back();
          restore(s);
          return proceed(sel_merge);
        }
        if (tt == ff) return go(b.label, tt);
        bool te = classify(tt).is_exit, fe = classify(ff).is_exit;
        if (!te && !fe) { c.unsupported("conditional branch without a merge to two ordinary blocks"); return 0; }
        uint32_t node = c.new_node(ir::NodeKind::kIf, 2);
        c.p.nodes[node].cond = cond;
        Saved s = save();
        if (te) { enter(node, 0); walk(go(b.label, tt)); }
        if (fe) { enter(node, 1); walk(go(b.label, ff)); }
        restore(s);
        if (!te) return go(b.label, tt);
        if (!fe) return go(b.label, ff);
        return 0;
      }
      case Op::OpSwitch: return switch_(b, t, sel_merge);
      case Op::OpReturn: c.new_node(ir::NodeKind::kReturn, 0); return 0;
      case Op::OpKill:
      case Op::OpTerminateInvocation:
        c.new_node(ir::NodeKind::kKill, 0);
        c.p.discards = true;
        return 0;
      case Op::OpUnreachable: c.new_node(ir::NodeKind::kUnreachable, 0); return 0;
      default: c.unsupported(std::string("terminator ") + spirv::opcode_name(t.opcode)); return 0;
    }
  }

  uint32_t switch_(const Block& b, const spirv::Instruction& t, uint32_t merge) {
    if (!merge) { c.fail(StatusCode::kInvalidSpirv, "OpSwitch without OpSelectionMerge"); return 0; }
    Reg sel = c.scalar(c.m.operand(t, 0));
    uint32_t def = c.m.operand(t, 1);
    // Case regions: the merge (cases that just leave) first, then the case
    // blocks in function order, which is the order fall-through follows.
    std::vector<uint32_t> targets;
    std::vector<ir::SwitchCase> cases;
    auto add = [&](uint32_t target) -> size_t {
      auto it = std::find(targets.begin(), targets.end(), target);
      if (it != targets.end()) return static_cast<size_t>(it - targets.begin());
      targets.push_back(target);
      cases.emplace_back();
      return targets.size() - 1;
    };
    add(merge);
    cases[add(def)].is_default = true;
    // 8/16-bit selectors are zero-extended registers; signed literals come sign-extended.
    const spirv::Instruction* sel_def = c.m.def_of(c.m.operand(t, 0));
    const uint32_t sel_bits = sel_def ? narrow_bits(narrow_of(c, sel_def->result_type)) : 32;
    const uint32_t sel_mask = sel_bits < 32 ? (1u << sel_bits) - 1 : ~0u;
    for (uint32_t i = 2; i + 1 < c.m.operand_count(t); i += 2)
      cases[add(c.m.operand(t, i + 1))].values.push_back(c.m.operand(t, i) & sel_mask);
    std::vector<size_t> order(targets.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto order_of = [&](uint32_t label) { auto it = c.blocks.find(label); return it == c.blocks.end() ? 0u : it->second.order; };
    std::stable_sort(order.begin() + 1, order.end(), [&](size_t x, size_t y) { return order_of(targets[x]) < order_of(targets[y]); });
    uint32_t node = c.new_node(ir::NodeKind::kSwitch, targets.size());
    c.p.nodes[node].cond = sel;
    Construct k{ir::NodeKind::kSwitch, node, merge, 0, 0, {}};
    for (size_t i = 1; i < order.size(); ++i) k.case_labels.push_back(targets[order[i]]);
    for (size_t i : order) c.p.nodes[node].cases.push_back(cases[i]);
    Saved s = save();
    c.stack.push_back(k);
    for (size_t r = 0; r < order.size(); ++r) {
      enter(node, static_cast<uint32_t>(r));
      uint32_t target = targets[order[r]];
      emit_edge(b.label, target);
      c.p.nodes[node].cases[r].prologue = static_cast<uint32_t>(c.region().size());
      if (target == merge) {
        uint32_t br = c.new_node(ir::NodeKind::kBreak, 0);
        c.p.nodes[br].target = node;
      } else {
        walk(target);
      }
    }
    c.stack.pop_back();
    restore(s);
    return proceed(merge);
  }
};

bool is_terminator(uint16_t op) {
  switch (static_cast<Op>(op)) {
    case Op::OpBranch: case Op::OpBranchConditional: case Op::OpSwitch: case Op::OpReturn:
    case Op::OpReturnValue: case Op::OpKill: case Op::OpUnreachable: case Op::OpTerminateInvocation:
      return true;
    default: return false;
  }
}

}  // namespace

void lower_function(Ctx& c, uint32_t function_id) {
  const spirv::Instruction* f = c.m.def_of(function_id);
  if (!f || f->opcode != static_cast<uint16_t>(Op::OpFunction)) { c.fail(StatusCode::kInvalidSpirv, "entry point is not a function"); return; }
  uint32_t i = static_cast<uint32_t>(c.m.def[function_id]) + 1;
  uint32_t entry = 0, order = 0;
  Block* cur = nullptr;
  for (; i < c.m.insts.size(); ++i) {
    const spirv::Instruction& in = c.m.insts[i];
    auto op = static_cast<Op>(in.opcode);
    if (op == Op::OpFunctionEnd) break;
    if (op == Op::OpFunctionParameter) { c.unsupported("entry point with parameters"); return; }
    if (op == Op::OpLabel) {
      Block b;
      b.label = in.result_id;
      b.first = i + 1;
      b.order = order++;
      if (!entry) entry = b.label;
      cur = &(c.blocks[b.label] = b);
      continue;
    }
    if (!cur) continue;
    if (op == Op::OpSelectionMerge || op == Op::OpLoopMerge) cur->merge_inst = i;
    if (op == Op::OpPhi) {
      std::vector<Reg> regs;
      for (ir::Type t : flat_types(c, in.result_type)) regs.push_back(c.p.new_reg(t));
      c.vals[in.result_id] = std::move(regs);
    }
    if (is_terminator(in.opcode)) { cur->terminator = i; cur = nullptr; }
  }
  if (!entry) { c.fail(StatusCode::kInvalidSpirv, "entry point without blocks"); return; }
  Walker w{c};
  w.walk(entry);
}

}  // namespace mosaic::lower
