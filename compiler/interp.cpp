// Reference interpreter: construct tree execution with lane masks, and the
// pure per-lane operations. See interp.h for the lockstep workgroup model.
#include <algorithm>
#include <cstring>

#include "compiler/interp_state.h"
#include "compiler/ir_eval.h"
#include "compiler/subgroup.h"

namespace mosaic::interp {
using namespace ir;

namespace {

bool any(const uint8_t* m, uint32_t n) {
  for (uint32_t l = 0; l < n; ++l)
    if (m[l]) return true;
  return false;
}

void exec_pure(State& s, const Inst& in, const uint8_t* m) {
  const uint32_t L = s.lanes;
  uint32_t* d = s.reg(in.dst);
  const uint32_t* a = s.reg(in.src[0]);
  const uint32_t* b = s.reg(in.src[1]);
  const uint32_t* c = s.reg(in.src[2]);
  const uint32_t* e = s.reg(in.src[3]);
  // Switch outside, lanes inside: one dispatch per instruction, no calls per
  // lane. Writes marked kUnmaskedWrite (write_masks.cpp) take every lane, as
  // the JIT's do: no read can tell, and the loop has no lane test.
  const bool all = (in.imm & kUnmaskedWrite) != 0;
  switch (in.op) {
#define MOSAIC_X(n, ar)                                                                \
  case Op::k##n:                                                                       \
    if (all)                                                                           \
      for (uint32_t l = 0; l < L; ++l) d[l] = eval::ev_##n(a[l], b[l], c[l], e[l]);    \
    else                                                                               \
      for (uint32_t l = 0; l < L; ++l)                                                 \
        if (m[l]) d[l] = eval::ev_##n(a[l], b[l], c[l], e[l]);                         \
    break;
    MOSAIC_IR_PURE_OPS(MOSAIC_X)
#undef MOSAIC_X
    default: break;
  }
}

struct Runner {
  State& s;

  // Polled once per loop iteration: the only way a program runs unbounded.
  bool cancelled() const {
    return s.res.cancel && s.res.cancel->load(std::memory_order_relaxed) != 0;
  }

  void region(const Region& r, uint8_t* mask, size_t begin = 0, size_t end = ~size_t(0)) {
    const uint32_t L = s.lanes;
    if (end > r.size()) end = r.size();
    for (size_t i = begin; i < end; ++i) {
      Stmt st = r[i];
      if (s.over_budget || !any(mask, L)) return;
      if (!st.is_node) {
        const Inst& in = s.p.insts[st.index];
        s.steps += L / s.width;
        if (s.steps > s.max_steps) { s.over_budget = true; return; }
        if (is_pure(in.op)) exec_pure(s, in, mask);
        else exec_memory(s, in, mask);
        continue;
      }
      node(st.index, mask);
    }
  }

  // Masks per node: 0/1 scratch (then/else, case entry), 2 parked by Break,
  // 3 parked by Continue (loops) or FallThrough (switches).
  void node(uint32_t idx, uint8_t* mask) {
    const Node& n = s.p.nodes[idx];
    const uint32_t L = s.lanes;
    switch (n.kind) {
      case NodeKind::kIf: {
        uint8_t* t = s.mask(idx, 0);
        uint8_t* f = s.mask(idx, 1);
        uint8_t* brk = s.mask(idx, 2);
        const uint32_t* c = s.reg(n.cond);
        for (uint32_t l = 0; l < L; ++l) {
          t[l] = mask[l] && c[l];
          f[l] = mask[l] && !c[l];
          brk[l] = 0;
        }
        region(n.regions[0], t);
        region(n.regions[1], f);
        for (uint32_t l = 0; l < L; ++l) mask[l] = t[l] | f[l] | brk[l];
        return;
      }
      case NodeKind::kLoop: {
        uint8_t* brk = s.mask(idx, 2);
        uint8_t* cont = s.mask(idx, 3);
        std::memset(brk, 0, L);
        while (any(mask, L) && !s.over_budget) {
          std::memset(cont, 0, L);
          region(n.regions[0], mask);
          for (uint32_t l = 0; l < L; ++l) mask[l] |= cont[l];
          region(n.regions[1], mask);
          s.steps += L / s.width;
          if (s.steps > s.max_steps || cancelled()) s.over_budget = true;
        }
        std::memcpy(mask, brk, L);
        return;
      }
      case NodeKind::kSwitch: {
        uint8_t* entry = s.mask(idx, 0);
        uint8_t* matched = s.mask(idx, 1);
        uint8_t* brk = s.mask(idx, 2);
        uint8_t* fall = s.mask(idx, 3);
        const uint32_t* sel = s.reg(n.cond);
        std::memset(brk, 0, L);
        std::memset(fall, 0, L);
        // Lanes whose selector matches no literal take the default case.
        for (uint32_t l = 0; l < L; ++l) {
          matched[l] = 0;
          for (const SwitchCase& c : n.cases)
            for (uint32_t v : c.values) matched[l] |= sel[l] == v;
        }
        for (size_t i = 0; i < n.regions.size(); ++i) {
          const SwitchCase& c = n.cases[i];
          for (uint32_t l = 0; l < L; ++l) {
            bool hit = false;
            for (uint32_t v : c.values) hit |= sel[l] == v;
            if (c.is_default && !matched[l]) hit = true;
            entry[l] = mask[l] && hit;
          }
          region(n.regions[i], entry, 0, c.prologue);  // edge copies: direct entries only
          for (uint32_t l = 0; l < L; ++l) {
            entry[l] |= fall[l];
            fall[l] = 0;
          }
          region(n.regions[i], entry, c.prologue);
          for (uint32_t l = 0; l < L; ++l) brk[l] |= entry[l];  // leftovers leave the switch
        }
        std::memcpy(mask, brk, L);
        return;
      }
      case NodeKind::kBreak:
      case NodeKind::kContinue:
      case NodeKind::kFallThrough: {
        uint8_t* park = s.mask(n.target, n.kind == NodeKind::kBreak ? 2 : 3);
        for (uint32_t l = 0; l < L; ++l) {
          park[l] |= mask[l];
          mask[l] = 0;
        }
        return;
      }
      case NodeKind::kKill:
        for (uint32_t l = 0; l < L; ++l) s.killed[l] |= mask[l];
        std::memset(mask, 0, L);
        return;
      case NodeKind::kDemote:
        for (uint32_t l = 0; l < L; ++l) s.helper[l] |= mask[l];
        return;
      case NodeKind::kReturn:
      case NodeKind::kUnreachable: std::memset(mask, 0, L); return;
    }
  }
};

}  // namespace

void State::init(uint32_t lane_count, uint32_t simd_width, uint64_t budget) {
  width = simd_width;
  lanes = lane_count;
  const uint32_t L = lanes;
  regs.assign(p.regs.size() * L, 0);
  for (size_t r = 0; r < p.regs.size(); ++r)
    if (p.regs[r].is_const)
      for (uint32_t l = 0; l < L; ++l) regs[r * L + l] = p.regs[r].value;
  priv.assign(size_t(p.private_bytes / 4 + 1) * L, 0);
  node_mask.assign(p.nodes.size() * 4 * L, 0);
  helper.assign(L, 0);
  killed.assign(L, 0);
  zero.assign(L, 0);
  builtin.assign(size_t(Builtin::kCount_) * 4 * L, 0);
  max_steps = budget;
}

bool run_body(State& s, uint8_t* mask) {
  Runner{s}.region(s.p.body, mask);
  return !s.over_budget;
}

Status run_workgroup(const Program& p, uint32_t simd_width, const abi::Resources& res, const abi::ComputeWorkgroup& wg,
                     const Limits& limits) {
  if (simd_width == 0 || simd_width > abi::kMaxSimdWidth)
    return Status::error(StatusCode::kInvalidArgument, "SIMD width must be 1..16");
  if (p.stage != abi::Stage::kCompute) return Status::error(StatusCode::kInvalidArgument, "not a compute program");
  uint32_t n = p.local_size[0] * p.local_size[1] * p.local_size[2];
  if (wg.shared_memory_size < p.shared_bytes || (p.shared_bytes && !wg.shared_memory))
    return Status::error(StatusCode::kInvalidArgument, "workgroup shared memory is smaller than the shader needs");
  const uint32_t lanes = (n + simd_width - 1) / simd_width * simd_width;
  if (uint64_t(p.regs.size()) * lanes > (uint64_t(1) << 27))
    return Status::error(StatusCode::kRuntimeLimit, "program too large for the interpreter (registers x lanes)");
  State s(p, res);
  s.init(lanes, simd_width, limits.max_steps);
  const uint32_t L = s.lanes;
  s.shared = wg.shared_memory;
  s.shared_size = wg.shared_memory_size;
  const uint32_t* ls = p.local_size;
  for (uint32_t l = 0; l < L; ++l) {
    uint32_t lid[3] = {l % ls[0], (l / ls[0]) % ls[1], l / (ls[0] * ls[1])};
    for (uint32_t k = 0; k < 3; ++k) {
      uint32_t group = wg.workgroup_id[k] + wg.base_workgroup[k];
      s.set_builtin(Builtin::kLocalInvocationId, k, l, lid[k]);
      s.set_builtin(Builtin::kWorkgroupId, k, l, group);
      s.set_builtin(Builtin::kNumWorkgroups, k, l, wg.num_workgroups[k]);
      s.set_builtin(Builtin::kWorkgroupSize, k, l, ls[k]);
      s.set_builtin(Builtin::kGlobalInvocationId, k, l, group * ls[k] + lid[k]);
    }
    s.set_builtin(Builtin::kLocalInvocationIndex, 0, l, l);
    s.set_builtin(Builtin::kSubgroupSize, 0, l, kSubgroupSize);
    s.set_builtin(Builtin::kSubgroupLocalInvocationId, 0, l, (l % simd_width) % kSubgroupSize);
  }
  std::vector<uint8_t> mask(L, 0);
  for (uint32_t l = 0; l < n; ++l) mask[l] = 1;
  if (!run_body(s, mask.data())) return Status::error(StatusCode::kRuntimeLimit, "instruction budget exhausted (endless loop?)");
  return Status::ok();
}

Status run_simd_group(const Program& p, const abi::Resources& res, abi::SimdGroup& g, const Limits& limits) {
  if (p.stage == abi::Stage::kCompute) return Status::error(StatusCode::kInvalidArgument, "compute programs run per workgroup");
  const uint32_t W = g.lane_count;
  // A tessellation control patch of more invocations than a SIMD group runs
  // as one group of up to kMaxPatchVertices lockstep lanes (raster/tessellation_stage.cpp).
  const uint32_t max_lanes = p.stage == abi::Stage::kTessellationControl ? abi::kMaxPatchVertices : abi::kMaxSimdWidth;
  if (W == 0 || W > max_lanes) return Status::error(StatusCode::kInvalidArgument, "lane count must be 1..16 (32 for a patch)");
  State s(p, res);
  s.init(W, std::min(W, abi::kMaxSimdWidth), limits.max_steps);
  s.inputs = g.inputs;
  s.outputs = g.outputs;
  s.geometry = g.geometry;
  s.shared = g.patch;
  s.shared_size = g.patch_size;
  std::vector<uint8_t> mask(W, 0);
  for (uint32_t l = 0; l < W; ++l) {
    bool live = (g.exec_mask >> l) & 1u, helper = (g.helper_mask >> l) & 1u;
    mask[l] = live || helper;
    s.helper[l] = helper && !live;
    auto at = [&](const uint32_t* a) { return a ? a[l] : 0u; };
    s.set_builtin(Builtin::kVertexIndex, 0, l, at(g.vertex_index));
    s.set_builtin(Builtin::kInstanceIndex, 0, l, at(g.instance_index));
    for (uint32_t k = 0; k < 4; ++k)
      s.set_builtin(Builtin::kFragCoord, k, l, at(reinterpret_cast<const uint32_t*>(g.frag_coord[k])));
    s.set_builtin(Builtin::kFrontFacing, 0, l, at(g.front_facing) ? 1u : 0u);
    s.set_builtin(Builtin::kHelperInvocation, 0, l, s.helper[l]);
    s.set_builtin(Builtin::kBaseVertex, 0, l, g.base_vertex);
    s.set_builtin(Builtin::kBaseInstance, 0, l, g.base_instance);
    s.set_builtin(Builtin::kDrawIndex, 0, l, g.draw_index);
    s.set_builtin(Builtin::kViewIndex, 0, l, g.view_index);
    s.set_builtin(Builtin::kPrimitiveId, 0, l, at(g.primitive_id));
    s.set_builtin(Builtin::kInvocationId, 0, l, at(g.invocation_id));
    for (uint32_t k = 0; k < 3; ++k)
      s.set_builtin(Builtin::kTessCoord, k, l, at(reinterpret_cast<const uint32_t*>(g.tess_coord[k])));
    s.set_builtin(Builtin::kPatchVertices, 0, l, g.patch_vertices);
    s.set_builtin(Builtin::kSubgroupSize, 0, l, kSubgroupSize);
    s.set_builtin(Builtin::kSubgroupLocalInvocationId, 0, l, l % kSubgroupSize);
  }
  bool ok = run_body(s, mask.data());
  g.killed_mask = 0;
  for (uint32_t l = 0; l < W; ++l)
    if (s.killed[l] || (s.helper[l] && ((g.exec_mask >> l) & 1u))) g.killed_mask |= 1u << l;  // demoted lanes write nothing
  if (!ok) return Status::error(StatusCode::kRuntimeLimit, "instruction budget exhausted (endless loop?)");
  return Status::ok();
}

}  // namespace mosaic::interp
