// Textual form of the IR (MOSAIC_DUMP_IR=1), and the op tables.
#include <cstdio>

#include "compiler/glsl_math.h"
#include "compiler/ir.h"
#include "compiler/subgroup.h"

namespace mosaic::ir {

const char* op_name(Op op) {
  switch (op) {
#define MOSAIC_X(n, ...) case Op::k##n: return #n;
    MOSAIC_IR_PURE_OPS(MOSAIC_X)
    MOSAIC_IR_SPECIAL_OPS(MOSAIC_X)
#undef MOSAIC_X
    default: return "?";
  }
}

int op_arity(Op op) {
  switch (op) {
#define MOSAIC_X(n, ar) case Op::k##n: return ar;
    MOSAIC_IR_PURE_OPS(MOSAIC_X)
#undef MOSAIC_X
    default: return -1;
  }
}

const char* builtin_name(Builtin b) {
  static const char* const names[] = {"GlobalInvocationId", "LocalInvocationId", "LocalInvocationIndex", "WorkgroupId",
                                      "NumWorkgroups", "WorkgroupSize", "SubgroupSize", "SubgroupLocalInvocationId",
                                      "VertexIndex", "InstanceIndex", "FragCoord", "FrontFacing", "HelperInvocation",
                                      "BaseVertex", "BaseInstance", "DrawIndex", "ViewIndex", "PrimitiveId",
                                      "InvocationId", "TessCoord", "PatchVertices"};
  auto i = static_cast<size_t>(b);
  return i < sizeof(names) / sizeof(names[0]) ? names[i] : "?";
}

namespace {
const char* type_name(Type t) { return t == Type::kBool ? "bool" : t == Type::kF32 ? "f32" : "i32"; }
const char* space_name(Space s) {
  switch (s) {
    case Space::kStorageBuffer: return "ssbo";
    case Space::kUniform: return "ubo";
    case Space::kPushConstant: return "push";
    case Space::kWorkgroup: return "shared";
    case Space::kPrivate: return "private";
    case Space::kPhysical: return "physical";
    default: return "none";
  }
}
const char* node_name(NodeKind k) {
  static const char* const names[] = {"if", "loop", "switch", "break", "continue", "fallthrough",
                                      "return", "kill", "demote", "unreachable"};
  return names[static_cast<size_t>(k)];
}

struct Dumper {
  const Program& p;
  std::string out;

  std::string reg(Reg r) const {
    if (r == kNoReg) return "_";
    const RegInfo& ri = p.regs[r];
    char buf[48];
    if (ri.is_const) {
      if (ri.type == Type::kF32) std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(math::as_float(ri.value)));
      else std::snprintf(buf, sizeof buf, "%s%u", ri.type == Type::kBool ? "b" : "", ri.value);
    } else {
      std::snprintf(buf, sizeof buf, "%%%u%s", r, ri.uniform ? "u" : "");
    }
    return buf;
  }

  void line(int depth, const std::string& s) {
    out.append(static_cast<size_t>(depth) * 2, ' ');
    out += s;
    out += '\n';
  }

  void inst(int depth, const Inst& in) {
    std::string s;
    if (in.dst != kNoReg) s += reg(in.dst) + ":" + type_name(in.type) + " = ";
    s += op_name(in.op);
    if (in.op == Op::kBuiltin) {
      s += std::string(" ") + builtin_name(static_cast<Builtin>(in.imm)) + "[" + std::to_string(in.imm2) + "]";
    } else if (in.op == Op::kImage && in.imm < p.images.size()) {
      // (r0, r1, r2, r3) = image kind binding#slot[index] sampler#slot[index] flags coord(...) lod dref
      const ImageInst& ii = p.images[in.imm];
      static const char* const kinds[] = {"sample", "fetch", "size", "levels", "samples", "read", "write", "atomic", "gather"};
      std::string res = "(";
      for (int k = 0; k < 4; ++k) res += (k ? ", " : "") + reg(ii.result[k]);
      s = res + ") = " + s + " " + kinds[static_cast<size_t>(ii.kind)] + " #" + std::to_string(ii.image_slot) + "[" +
          reg(ii.image_index) + "]";
      if (ii.sampler_slot != ~0u) s += " sampler #" + std::to_string(ii.sampler_slot) + "[" + reg(ii.sampler_index) + "]";
      s += " flags " + std::to_string(ii.flags) + " coord(";
      for (int k = 0; k < 4; ++k) s += (k ? ", " : "") + reg(ii.coord[k]);
      s += ") lod " + reg(ii.lod) + " dref " + reg(ii.dref);
      if (ii.kind == ImageOpKind::kGather) {
        s += " component " + std::to_string(ii.component);
        if (ii.flags & abi::kImageGatherOffsets)
          for (const auto& o : ii.gather_offsets) s += " (" + std::to_string(o[0]) + "," + std::to_string(o[1]) + ")";
      }
      if (ii.kind == ImageOpKind::kWrite || ii.kind == ImageOpKind::kAtomic) {
        s += " texel(";
        for (int k = 0; k < 4; ++k) s += (k ? ", " : "") + reg(ii.texel[k]);
        s += ")";
        if (ii.kind == ImageOpKind::kAtomic) s += " op " + std::to_string(static_cast<uint32_t>(ii.atomic));
      }
    } else if (in.op == Op::kSubgroup) {
      // Subgroup kind[/op] value, lane operand [cluster n]
      s += std::string(" ") + subgroup_kind_name(subgroup_kind(in.imm));
      if (subgroup_op(in.imm) != Op::kCopy) s += std::string("/") + op_name(subgroup_op(in.imm));
      s += " " + reg(in.src[0]) + ", " + reg(in.src[1]);
      if (subgroup_kind(in.imm) == SubgroupKind::kClusteredReduce) s += " cluster " + std::to_string(in.imm2);
    } else if (in.op == Op::kEmit) {
      s += in.imm ? " end_primitive" : " vertex";
    } else if (in.op == Op::kAtomic64 && in.imm2 < p.atomics64.size()) {
      // Atomic64 kind space#slot[desc] +offset, value pair [, comparator pair] -> result pair
      const Atomic64& w = p.atomics64[in.imm2];
      s += std::string(" ") + op_name(w.op) + " " + space_name(in.space) + "#" + std::to_string(in.imm) + "[" +
           reg(in.src[1]) + "] +" + reg(in.src[0]) + ", " + reg(w.value[0]) + ":" + reg(w.value[1]);
      if (w.op == Op::kAtomicCompareExchange) s += ", " + reg(w.cmp[0]) + ":" + reg(w.cmp[1]);
      if (w.result[0] != kNoReg) s += " -> " + reg(w.result[0]) + ":" + reg(w.result[1]);
    } else if (!is_pure(in.op) && in.op != Op::kBarrier) {
      s += std::string(" ") + space_name(in.space) + "#" + std::to_string(in.imm) + "[" + reg(in.src[1]) + "] +" +
           reg(in.src[0]) + " +" + std::to_string(in.imm2);
      if (in.src[2] != kNoReg) s += ", " + reg(in.src[2]);
      if (in.src[3] != kNoReg) s += ", " + reg(in.src[3]);
    } else {
      int n = op_arity(in.op);
      for (int k = 0; k < n; ++k) s += (k ? ", " : " ") + reg(in.src[k]);
      if (in.imm & kUnmaskedWrite) s += "  (all lanes)";
    }
    line(depth, s);
  }

  void region(int depth, const Region& r) {
    for (Stmt st : r) {
      if (!st.is_node) { inst(depth, p.insts[st.index]); continue; }
      const Node& n = p.nodes[st.index];
      std::string head = std::string(node_name(n.kind)) + " @" + std::to_string(st.index);
      switch (n.kind) {
        case NodeKind::kIf:
          line(depth, head + " " + reg(n.cond) + " {");
          region(depth + 1, n.regions[0]);
          line(depth, "} else {");
          region(depth + 1, n.regions[1]);
          line(depth, "}");
          break;
        case NodeKind::kLoop:
          line(depth, head + " {");
          region(depth + 1, n.regions[0]);
          line(depth, "} continuing {");
          region(depth + 1, n.regions[1]);
          line(depth, "}");
          break;
        case NodeKind::kSwitch:
          line(depth, head + " " + reg(n.cond) + " {");
          for (size_t i = 0; i < n.regions.size(); ++i) {
            std::string c = "case";
            for (uint32_t v : n.cases[i].values) c += " " + std::to_string(v);
            if (n.cases[i].is_default) c += " default";
            line(depth, c + ":");
            region(depth + 1, n.regions[i]);
          }
          line(depth, "}");
          break;
        case NodeKind::kBreak:
        case NodeKind::kContinue:
        case NodeKind::kFallThrough: line(depth, std::string(node_name(n.kind)) + " @" + std::to_string(n.target)); break;
        default: line(depth, node_name(n.kind)); break;
      }
    }
  }
};
}  // namespace

std::string dump(const Program& p) {
  Dumper d{p, {}};
  d.out = "; mosaic ir: entry '" + p.entry_name + "' local_size " + std::to_string(p.local_size[0]) + "x" +
          std::to_string(p.local_size[1]) + "x" + std::to_string(p.local_size[2]) + ", " +
          std::to_string(p.regs.size()) + " regs, private " + std::to_string(p.private_bytes) + " B/lane, shared " +
          std::to_string(p.shared_bytes) + " B, push " + std::to_string(p.push_constant_bytes) + " B\n";
  for (size_t i = 0; i < p.bindings.size(); ++i)
    d.out += "; binding #" + std::to_string(i) + ": " + space_name(p.bindings[i].space) + " set " +
             std::to_string(p.bindings[i].set) + " binding " + std::to_string(p.bindings[i].binding) + "\n";
  d.region(0, p.body);
  return d.out;
}

}  // namespace mosaic::ir
