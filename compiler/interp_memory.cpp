// Interpreter: memory instructions, atomics and built-ins. Every access is
// bounds-checked: out-of-range loads give 0 and stores are dropped (the
// robustBufferAccess behaviour), so no shader can touch memory it was not given.
#include <atomic>
#include <cstdint>
#include <cstring>

#include "compiler/atomic64.h"
#include "compiler/geometry.h"
#include "compiler/interp_state.h"
#include "compiler/ir_eval.h"

namespace mosaic::interp {
using namespace ir;

namespace {

struct Span {
  uint8_t* data = nullptr;
  uint64_t size = 0;
};

Span buffer(State& s, uint32_t slot, uint32_t desc_index) {
  const Binding& b = s.p.bindings[slot];
  if (b.set >= s.res.set_count || !s.res.sets) return {};
  const abi::DescriptorSet& set = s.res.sets[b.set];
  if (b.binding >= set.binding_count || !set.bindings) return {};
  const abi::DescriptorBinding& db = set.bindings[b.binding];
  if (desc_index >= db.count || !db.elements) return {};
  return {db.elements[desc_index].buffer.data, db.elements[desc_index].buffer.size};
}

using eval::atomic_apply;

}  // namespace

void exec_memory(State& s, const Inst& in, const uint8_t* m) {
  const uint32_t L = s.lanes;
  uint32_t* d = s.reg(in.dst);
  if (in.op == Op::kBuiltin) {
    const uint32_t* src = &s.builtin[(size_t(in.imm) * 4 + (in.imm2 < 4 ? in.imm2 : 0)) * L];
    for (uint32_t l = 0; l < L; ++l)
      if (m[l]) d[l] = src[l];
    return;
  }
  if (in.op == Op::kBarrier) return;  // lockstep: see interp.h
  if (in.op == Op::kImage) return exec_image(s, in, m);
  if (in.op == Op::kSubgroup) return exec_subgroup(s, in, m);
  if (in.op == Op::kEmit) {
    uint32_t mask = 0;
    for (uint32_t l = 0; l < s.lanes && l < 32; ++l) mask |= uint32_t(m[l] != 0) << l;
    return geometry_emit(s.geometry, s.outputs, in.imm, s.lanes, mask);
  }
  if (in.op == Op::kDeriv) {
    // Quads are lanes 4q..4q+3: (x,y) (x+1,y) (x,y+1) (x+1,y+1). Coarse uses the
    // quad's first row/column for all four lanes; fine uses the lane's own.
    const float* v = reinterpret_cast<const float*>(s.reg(in.src[0]));
    for (uint32_t q = 0; q + 4 <= L; q += 4) {
      float r[4];
      for (uint32_t k = 0; k < 4; ++k) {
        uint32_t row = in.imm2 ? (k >> 1) : 0, col = in.imm2 ? (k & 1) : 0;
        float dv = 0.0f;
        if (in.imm == 0) dv = v[q + row * 2 + 1] - v[q + row * 2];
        else dv = v[q + 2 + col] - v[q + col];
        r[k] = dv;
      }
      for (uint32_t k = 0; k < 4; ++k)
        if (m[q + k]) std::memcpy(&d[q + k], &r[k], 4);
    }
    return;
  }
  if (in.op == Op::kAtomic64) {  // lane order is the serialisation order, as below
    const Atomic64& w = s.p.atomics64[in.imm2];
    const uint32_t *off = s.reg(in.src[0]), *desc = s.reg(in.src[1]);
    const uint32_t *v0 = s.reg(w.value[0]), *v1 = s.reg(w.value[1]), *c0 = s.reg(w.cmp[0]), *c1 = s.reg(w.cmp[1]);
    const bool has_result = w.result[0] != kNoReg;
    uint32_t* r0 = has_result ? s.reg(w.result[0]) : nullptr;
    uint32_t* r1 = has_result ? s.reg(w.result[1]) : nullptr;
    for (uint32_t l = 0; l < L; ++l) {
      if (!m[l]) continue;
      const uint32_t v[2] = {v0[l], v1[l]}, c[2] = {c0[l], c1[l]};
      uint32_t r[2] = {0, 0};
      atomic64_lane(s.p, in, s.res, s.shared, s.shared_size, s.helper[l] != 0, off[l], desc[l], v, c, r);
      if (has_result) { r0[l] = r[0]; r1[l] = r[1]; }
    }
    return;
  }
  const uint32_t* off = s.reg(in.src[0]);
  const uint32_t* desc = s.reg(in.src[1]);
  const uint32_t* val = s.reg(in.src[2]);
  const uint32_t* cmp = s.reg(in.src[3]);
  if (in.op == Op::kArrayLength) {
    uint32_t stride = s.p.regs[in.src[2]].value;
    for (uint32_t l = 0; l < L; ++l) {
      if (!m[l]) continue;
      Span b = buffer(s, in.imm, desc[l]);
      d[l] = b.size > in.imm2 && stride ? static_cast<uint32_t>((b.size - in.imm2) / stride) : 0;
    }
    return;
  }
  if (in.space == Space::kInput || in.space == Space::kOutput) {
    for (uint32_t l = 0; l < L; ++l) {
      if (!m[l]) continue;
      uint64_t slot = (uint64_t(off[l]) + in.imm2) / 4;
      bool in_range = slot < (in.space == Space::kInput ? abi::input_slot_count(s.p.stage) : abi::kSlotCount);
      if (in.op == Op::kLoad) {
        const uint32_t* src = !in_range ? nullptr : in.space == Space::kInput ? (s.inputs ? s.inputs[slot] : nullptr)
                                                                              : (s.outputs ? s.outputs[slot] : nullptr);
        d[l] = src ? src[l] : 0;
      } else if (in.op == Op::kStore && in.space == Space::kOutput && in_range && s.outputs && s.outputs[slot] && !s.helper[l]) {
        s.outputs[slot][l] = val[l];
      }
    }
    return;
  }
  if (in.space == Space::kPrivate) {
    const uint64_t words = s.p.private_bytes / 4;
    for (uint32_t l = 0; l < L; ++l) {
      if (!m[l]) continue;
      uint64_t w = (uint64_t(off[l]) + in.imm2) / 4;
      if (w >= words) { if (in.op == Op::kLoad) d[l] = 0; continue; }
      uint32_t& cell = s.priv[w * L + l];
      if (in.op == Op::kLoad) d[l] = cell;
      else if (in.op == Op::kStore) cell = val[l];
      else { d[l] = cell; cell = atomic_apply(in.op, cell, val[l], cmp[l]); }
    }
    return;
  }
  const bool writes = !is_load(in.op);
  const uint32_t bytes = access_bytes(in.op);
  // Lane order is the serialisation order of atomics: deterministic.
  for (uint32_t l = 0; l < L; ++l) {
    if (!m[l]) continue;
    Span b;
    switch (in.space) {
      case Space::kStorageBuffer:
      case Space::kUniform: b = buffer(s, in.imm, desc[l]); break;
      case Space::kPushConstant: b = {const_cast<uint8_t*>(s.res.push_constants), s.res.push_constant_size}; break;
      case Space::kWorkgroup: b = {s.shared, s.shared_size}; break;
      case Space::kPhysical: b = {eval::physical_word(s.res, eval::physical_address(off[l], desc[l], in.imm2), bytes), bytes}; break;
      default: break;
    }
    uint64_t a = in.space == Space::kPhysical ? 0 : uint64_t(off[l]) + in.imm2;
    bool ok = b.data && a + bytes <= b.size;
    if (writes && (s.helper[l] || in.space == Space::kPushConstant || in.space == Space::kUniform)) ok = false;
    if (!ok) {
      if (!is_store(in.op)) d[l] = 0;
      continue;
    }
    if (is_narrow_access(in.op)) eval::buffer_narrow(in.op, b.data + a, val[l], d[l]);
    else eval::buffer_word(in.op, in.space, b.data + a, val[l], cmp[l], d[l]);
  }
}

}  // namespace mosaic::interp
