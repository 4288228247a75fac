// JIT runtime: the thunks generated code calls, and the ABI entry points that
// set up a Frame per SIMD group and call the compiled function.
#include <algorithm>
#include <memory>
#include <new>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "compiler/atomic64.h"
#include "compiler/geometry.h"
#include "compiler/image_call.h"
#include "compiler/ir_eval.h"
#include "compiler/subgroup.h"
#include "compiler/jit/jit.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {

using eval::atomic_apply;

BufferSpan buffer(const Frame& f, uint32_t slot, uint32_t index) {
  const abi::Descriptor* d = descriptor_element(*f.program, *f.res, slot, index);
  return d ? BufferSpan{d->buffer.data, d->buffer.size} : BufferSpan{};
}

}  // namespace

extern "C" void mosaic_jit_pure(uint32_t op, uint32_t width, uint32_t* d, const uint32_t* a, const uint32_t* b,
                                const uint32_t* c, const uint32_t* e) {
  for (uint32_t l = 0; l < width; ++l) d[l] = eval::pure(static_cast<Op>(op), a[l], b[l], c[l], e[l]);
}

extern "C" void mosaic_jit_memory(Frame* f, uint32_t width, uint32_t inst, uint32_t mask, uint32_t helper, uint32_t* d,
                                  const uint32_t* off, const uint32_t* desc, const uint32_t* val, const uint32_t* cmp) {
  const Program& p = *f->program;
  const Inst& in = p.insts[inst];
  if (in.op == Op::kArrayLength) {
    uint32_t stride = p.regs[in.src[2]].value;
    for (uint32_t l = 0; l < width; ++l) {
      if (!((mask >> l) & 1u)) continue;
      BufferSpan b = buffer(*f, in.imm, desc[l]);
      d[l] = b.size > in.imm2 && stride ? static_cast<uint32_t>((b.size - in.imm2) / stride) : 0;
    }
    return;
  }
  const uint32_t bytes = access_bytes(in.op);
  for (uint32_t l = 0; l < width; ++l) {
    if (!((mask >> l) & 1u)) continue;
    const bool is_helper = (helper >> l) & 1u;
    if (in.space == Space::kInput || in.space == Space::kOutput) {
      uint64_t slot = (uint64_t(off[l]) + in.imm2) / 4;
      bool in_range = slot < (in.space == Space::kInput ? abi::input_slot_count(p.stage) : abi::kSlotCount);
      if (in.op == Op::kLoad) {
        const uint32_t* src = !in_range                   ? nullptr
                              : in.space == Space::kInput ? (f->inputs ? f->inputs[slot] : nullptr)
                                                          : (f->outputs ? f->outputs[slot] : nullptr);
        d[l] = src ? src[l] : 0;
      } else if (in.op == Op::kStore && in.space == Space::kOutput && in_range && f->outputs && f->outputs[slot] &&
                 !is_helper) {
        f->outputs[slot][l] = val[l];
      }
      continue;
    }
    if (in.space == Space::kPrivate) {
      uint64_t w = (uint64_t(off[l]) + in.imm2) / 4;
      if (w >= p.private_bytes / 4) {
        if (in.op == Op::kLoad) d[l] = 0;
        continue;
      }
      uint32_t& cell = f->priv[w * width + l];
      if (in.op == Op::kLoad) d[l] = cell;
      else if (in.op == Op::kStore) cell = val[l];
      else { d[l] = cell; cell = atomic_apply(in.op, cell, val[l], cmp[l]); }
      continue;
    }
    BufferSpan b;
    switch (in.space) {
      case Space::kStorageBuffer:
      case Space::kUniform: b = buffer(*f, in.imm, desc[l]); break;
      case Space::kPushConstant: b = {const_cast<uint8_t*>(f->push), f->push_size}; break;
      case Space::kWorkgroup: b = {f->shared, f->shared_size}; break;
      case Space::kPhysical: b = {eval::physical_word(*f->res, eval::physical_address(off[l], desc[l], in.imm2), bytes), bytes}; break;
      default: break;
    }
    uint64_t a = in.space == Space::kPhysical ? 0 : uint64_t(off[l]) + in.imm2;
    bool ok = b.data && a + bytes <= b.size;
    if (!is_load(in.op) && (is_helper || in.space == Space::kPushConstant || in.space == Space::kUniform)) ok = false;
    if (!ok) {
      if (!is_store(in.op)) d[l] = 0;
      continue;
    }
    if (is_narrow_access(in.op)) eval::buffer_narrow(in.op, b.data + a, val[l], d[l]);
    else eval::buffer_word(in.op, in.space, b.data + a, val[l], cmp[l], d[l]);
  }
}

extern "C" void mosaic_jit_atomic64(Frame* f, uint32_t width, uint32_t inst, uint32_t mask, uint32_t helper,
                                    uint32_t* a) {
  const Program& p = *f->program;
  auto slot = [&](uint32_t k, uint32_t l) -> uint32_t& { return a[k * width + l]; };
  for (uint32_t l = 0; l < width; ++l) {
    if (!((mask >> l) & 1u)) continue;
    const uint32_t v[2] = {slot(2, l), slot(3, l)}, c[2] = {slot(4, l), slot(5, l)};
    uint32_t r[2] = {0, 0};
    atomic64_lane(p, p.insts[inst], *f->res, f->shared, f->shared_size, (helper >> l) & 1u, slot(0, l), slot(1, l), v, c, r);
    slot(6, l) = r[0];
    slot(7, l) = r[1];
  }
}

extern "C" void mosaic_jit_image(Frame* f, uint32_t width, uint32_t image, uint32_t mask, uint32_t helpers,
                                 uint32_t* area) {
  const ImageInst& ii = f->program->images[image];
  // Operand i is in slot i of the area (Codegen::image); absent ones read zeros.
  static const uint32_t kZero[abi::kMaxSimdWidth] = {};
  Reg regs[kImageOperandCount];
  image_operands(ii, regs);
  ImageLanes lanes;
#pragma GCC unroll 25
  for (uint32_t i = 0; i < kImageOperandCount; ++i)
    lanes.at[i] = regs[i] == kNoReg ? const_cast<uint32_t*>(kZero) : area + size_t(i) * width;
  call_image(*f->program, ii, *f->res, width, mask, lanes, helpers);
}

extern "C" void mosaic_jit_subgroup(uint32_t imm, uint32_t imm2, uint32_t width, uint32_t mask, uint32_t* d,
                                    const uint32_t* a, const uint32_t* b) {
  subgroup_apply(imm, imm2, width, mask, d, a, b);
}

extern "C" void mosaic_jit_emit(Frame* f, uint32_t kind, uint32_t width, uint32_t mask) {
  geometry_emit(f->geometry, f->outputs, kind, width, mask);
}

namespace {
// One SIMD group's coroutine frame memory, kept per thread and reused.
struct CoroSlot {
  std::unique_ptr<unsigned char[]> mem;
  uint64_t capacity = 0;
};
}  // namespace

extern "C" void* mosaic_jit_coro_frame(Frame* f, uint64_t size, uint64_t align) {
  auto* s = static_cast<CoroSlot*>(f->coro_slot);
  if (align < 16) align = 16;
  if (s->capacity < size + align) {
    s->capacity = size + align;
    s->mem.reset(new unsigned char[s->capacity]);
  }
  const uintptr_t a = reinterpret_cast<uintptr_t>(s->mem.get());
  return reinterpret_cast<void*>((a + align - 1) & ~uintptr_t(align - 1));
}

bool enabled() {
  static const bool on = [] {
    const char* b = std::getenv("MOSAIC_BACKEND");
    return !(b && std::strcmp(b, "interp") == 0);
  }();
  return on;
}

// Descriptor element 0 of every buffer binding, resolved once per call so
// that loads and stores with a constant descriptor index need no lookup; for
// image bindings, the inline sampler's view of element 0 (ImageSpan).
void resolve_buffers(const Program& p, const abi::Resources& res, BufferSpan* out) {
  static const abi::InlineImage no_image;
  static const abi::InlineSampler no_sampler;
  for (size_t s = 0; s < p.bindings.size(); ++s) {
    new (&out[s]) BufferSpan{};  // `out` may be raw storage
    Space sp = p.bindings[s].space;
    const abi::Descriptor* d = descriptor_element(p, res, static_cast<uint32_t>(s), 0);
    if (sp == Space::kImage) {
      const void* image = d && d->image.image ? d->image.image : &no_image;
      const void* sampler = d && d->image.sampler ? d->image.sampler : &no_sampler;
      out[s] = image_span(image, sampler);
      continue;
    }
    if (sp != Space::kStorageBuffer && sp != Space::kUniform) continue;
    if (d) out[s] = {d->buffer.data, d->buffer.size};
  }
}

Frame base_frame(const Program& p, const abi::Resources& res, const BufferSpan* buffers, uint64_t max_steps) {
  Frame f;
  f.program = &p;
  f.res = &res;
  f.buffers = buffers;
  f.push = res.push_constants;
  f.push_size = res.push_constant_size;
  f.steps_left = max_steps;
  // The generated code loads the word itself: std::atomic<uint32_t> is a plain lock-free word.
  static_assert(sizeof(std::atomic<uint32_t>) == sizeof(uint32_t) && std::atomic<uint32_t>::is_always_lock_free);
  static const uint32_t never = 0;
  f.cancel = res.cancel ? reinterpret_cast<const uint32_t*>(res.cancel) : &never;
  return f;
}

Status run_workgroup(const Code& code, const Program& p, const abi::Resources& res, const abi::ComputeWorkgroup& wg,
                     uint64_t max_steps) {
  if (p.stage != abi::Stage::kCompute) return Status::error(StatusCode::kInvalidArgument, "not a compute program");
  if (wg.shared_memory_size < p.shared_bytes || (p.shared_bytes && !wg.shared_memory))
    return Status::error(StatusCode::kInvalidArgument, "workgroup shared memory is smaller than the shader needs");
  const uint32_t W = code.width;
  const uint32_t* ls = p.local_size;
  const uint32_t n = ls[0] * ls[1] * ls[2];
  // Without barriers the SIMD groups run one after the other in one Frame;
  // with them each group is a coroutine with its own Frame, built-ins and
  // private memory, all live until the workgroup ends.
  const bool coroutines = p.uses_barrier;
  const uint32_t groups = (n + W - 1) / W;
  const uint32_t held = coroutines ? groups : 1;
  const size_t builtin_words = size_t(Builtin::kCount_) * 4 * W;
  const size_t priv_words = code.uses_private ? size_t(p.private_bytes / 4 + 1) * W : 0;
  thread_local std::vector<BufferSpan> buffers;
  buffers.resize(p.bindings.size());
  resolve_buffers(p, res, buffers.data());
  thread_local std::vector<uint32_t> builtins, priv;
  thread_local std::vector<Frame> frames;
  thread_local std::vector<CoroSlot> slots;  // never shrinks: the frames' memory is reused
  // Only the rows of the built-ins the program reads are cleared and written (the code reads no others).
  if (builtins.size() < builtin_words * held) builtins.resize(builtin_words * held);
  if (priv_words) priv.assign(priv_words * held, 0);
  if (coroutines && slots.size() < groups) slots.resize(groups);
  frames.assign(held, base_frame(p, res, buffers.data(), max_steps));
  static uint32_t no_private[1];
  for (uint32_t g = 0; g < held; ++g) {
    Frame& f = frames[g];
    f.builtins = builtins.data() + builtin_words * g;
    f.priv = priv_words ? priv.data() + priv_words * g : no_private;
    f.shared = wg.shared_memory;
    f.shared_size = wg.shared_memory_size;
    f.helper_mask = 0;
    f.status = kGroupAtBarrier;  // to be started
    if (coroutines) f.coro_slot = &slots[g];
  }
  const uint32_t used = code.builtins_used;
  auto set = [&](uint32_t g, Builtin b, uint32_t comp, uint32_t lane, uint32_t v) {
    if (used & (1u << uint32_t(b))) builtins[builtin_words * g + (size_t(b) * 4 + comp) * W + lane] = v;
  };
  for (uint32_t g = 0; g < held; ++g) {
    // All four components: what is not set below (a scalar's others, a stale word of another width) reads 0.
    for (uint32_t b = 0; b < uint32_t(Builtin::kCount_); ++b)
      if (used & (1u << b)) std::fill_n(builtins.begin() + builtin_words * g + size_t(b) * 4 * W, 4 * W, 0u);
    for (uint32_t l = 0; l < W; ++l)
      for (uint32_t k = 0; k < 3; ++k) {
        set(g, Builtin::kWorkgroupId, k, l, wg.workgroup_id[k] + wg.base_workgroup[k]);
        set(g, Builtin::kNumWorkgroups, k, l, wg.num_workgroups[k]);
        set(g, Builtin::kWorkgroupSize, k, l, ls[k]);
        set(g, Builtin::kSubgroupSize, 0, l, kSubgroupSize);
        set(g, Builtin::kSubgroupLocalInvocationId, 0, l, l % kSubgroupSize);
      }
  }
  const bool per_lane = used & ((1u << uint32_t(Builtin::kLocalInvocationId)) | (1u << uint32_t(Builtin::kGlobalInvocationId)) |
                                (1u << uint32_t(Builtin::kLocalInvocationIndex)));
  uint32_t lid[3] = {0, 0, 0};  // of the next lane, stepped without divisions
  for (uint32_t base = 0, g = 0; base < n; base += W, ++g) {
    const uint32_t count = n - base < W ? n - base : W;
    const uint32_t slot = coroutines ? g : 0;
    Frame& f = frames[slot];
    f.exec_mask = count >= 32 ? ~0u : (1u << count) - 1;
    for (uint32_t l = 0; per_lane && l < W; ++l) {
      for (uint32_t k = 0; k < 3; ++k) {
        set(slot, Builtin::kLocalInvocationId, k, l, lid[k]);
        set(slot, Builtin::kGlobalInvocationId, k, l, (wg.workgroup_id[k] + wg.base_workgroup[k]) * ls[k] + lid[k]);
      }
      set(slot, Builtin::kLocalInvocationIndex, 0, l, base + l);
      if (++lid[0] == ls[0]) {
        lid[0] = 0;
        if (++lid[1] == ls[1]) { lid[1] = 0; ++lid[2]; }
      }
    }
    if (coroutines) continue;
    if (g && priv_words) std::fill(priv.begin(), priv.end(), 0u);
    if (code.fn(&f) != kGroupOk)
      return Status::error(StatusCode::kRuntimeLimit, "instruction budget exhausted (endless loop?)");
  }
  if (!coroutines) return Status::ok();
  // Rounds: every group that is not done runs, in group order, to its next
  // barrier or its end, with the budget handed from one to the next. A group
  // that ends while others wait at a barrier (barriers in non-uniform control
  // flow: an invalid shader) is simply not resumed again, so this ends too.
  uint64_t steps = max_steps;
  for (bool waiting = true; waiting;) {
    waiting = false;
    for (Frame& f : frames) {
      if (f.status != kGroupAtBarrier) continue;
      f.steps_left = steps;
      const int32_t rc = code.fn(&f);
      steps = f.steps_left;
      if (rc == kGroupOverBudget)
        return Status::error(StatusCode::kRuntimeLimit, "instruction budget exhausted (endless loop?)");
      waiting |= rc == kGroupAtBarrier;
    }
  }
  return Status::ok();
}

Status run_simd_group(const Code& code, const Program& p, const abi::Resources& res, abi::SimdGroup& g,
                      uint64_t max_steps) {
  if (p.stage == abi::Stage::kCompute) return Status::error(StatusCode::kInvalidArgument, "compute programs run per workgroup");
  const uint32_t W = code.width;
  if (g.lane_count != W) return Status::error(StatusCode::kInvalidArgument, "lane count differs from the compiled width");
  GroupFrame gf(code, p, res, max_steps);
  Frame& f = gf.frame;
  f.inputs = g.inputs;
  f.outputs = g.outputs;
  f.geometry = g.geometry;
  f.shared = g.patch;
  f.shared_size = g.patch_size;
  const uint32_t all = W >= 32 ? ~0u : (1u << W) - 1;
  f.exec_mask = (g.exec_mask | g.helper_mask) & all;
  f.helper_mask = g.helper_mask & ~g.exec_mask & all;
  set_group_builtins(code, g, f.helper_mask, gf.builtins);
  int32_t rc = code.fn(&f);
  g.killed_mask = (f.killed_mask | (f.helper_mask & g.exec_mask)) & all;  // demoted lanes write nothing
  if (rc != kGroupOk) return Status::error(StatusCode::kRuntimeLimit, "instruction budget exhausted (endless loop?)");
  return Status::ok();
}

GroupFrame::GroupFrame(const Code& code, const Program& p, const abi::Resources& res, uint64_t max_steps) {
  BufferSpan* buffers = reinterpret_cast<BufferSpan*>(stack_buffers);
  if (p.bindings.size() > kStackBindings) {
    thread_local std::vector<BufferSpan> heap_buffers;
    heap_buffers.resize(p.bindings.size());
    buffers = heap_buffers.data();
  }
  resolve_buffers(p, res, buffers);
  frame = base_frame(p, res, buffers, max_steps);
  frame.builtins = builtins;
  static uint32_t no_private[1];
  if (code.uses_private) {
    thread_local std::vector<uint32_t> priv;
    priv.assign(size_t(p.private_bytes / 4 + 1) * code.width, 0);
    frame.priv = priv.data();
  } else {
    frame.priv = no_private;
  }
}

void set_group_builtins(const Code& code, const abi::SimdGroup& g, uint32_t helper_mask, uint32_t* builtins) {
  const uint32_t W = code.width;
  const uint32_t used = code.builtins_used;
  auto set = [&](Builtin b, uint32_t comp, uint32_t lane, uint32_t v) {
    if (used & (1u << uint32_t(b))) builtins[(size_t(b) * 4 + comp) * W + lane] = v;
  };
  for (uint32_t l = 0; used && l < W; ++l) {
    auto at = [&](const uint32_t* a) { return a ? a[l] : 0u; };
    set(Builtin::kVertexIndex, 0, l, at(g.vertex_index));
    set(Builtin::kInstanceIndex, 0, l, at(g.instance_index));
    for (uint32_t k = 0; k < 4; ++k) set(Builtin::kFragCoord, k, l, at(reinterpret_cast<const uint32_t*>(g.frag_coord[k])));
    set(Builtin::kFrontFacing, 0, l, at(g.front_facing) ? 1u : 0u);
    set(Builtin::kHelperInvocation, 0, l, (helper_mask >> l) & 1u);
    set(Builtin::kSubgroupSize, 0, l, kSubgroupSize);
    set(Builtin::kSubgroupLocalInvocationId, 0, l, l % kSubgroupSize);
    set(Builtin::kBaseVertex, 0, l, g.base_vertex);  // shaderDrawParameters: one value per draw
    set(Builtin::kBaseInstance, 0, l, g.base_instance);
    set(Builtin::kDrawIndex, 0, l, g.draw_index);
    set(Builtin::kViewIndex, 0, l, g.view_index);
    set(Builtin::kPrimitiveId, 0, l, at(g.primitive_id));
    set(Builtin::kInvocationId, 0, l, at(g.invocation_id));
    for (uint32_t k = 0; k < 3; ++k) set(Builtin::kTessCoord, k, l, at(reinterpret_cast<const uint32_t*>(g.tess_coord[k])));
    set(Builtin::kPatchVertices, 0, l, g.patch_vertices);
  }
}

}  // namespace mosaic::jit
