// JIT code generation: memory, built-ins, derivatives and images. Accesses
// whose binding and offset pattern are known at compile time are inlined
// (vector loads for interface and private slots, masked gathers/scatters with
// the interpreter's bounds rule for buffers); the rest (atomics, dynamic
// descriptor indices or interface offsets) call mosaic_jit_memory, which is
// the interpreter's rule word for word.
#include <llvm/IR/Intrinsics.h>

#include "compiler/image_call.h"
#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {
// The compile-time value of an operand: constants and absent operands (0).
bool constant_of(const Program& p, Reg r, uint32_t& v) {
  if (r == kNoReg) { v = 0; return true; }
  if (!p.regs[r].is_const) return false;
  v = p.regs[r].value;
  return true;
}
}  // namespace

void Codegen::memory(uint32_t index, llvm::Value* m) {
  const Inst& in = p.insts[index];
  auto gep8 = [&](llvm::Value* base, uint64_t off) { return b.CreateConstInBoundsGEP1_64(b.getInt8Ty(), base, off); };
  switch (in.op) {
    case Op::kBuiltin: {
      uint64_t row = uint64_t(in.imm) * 4 + (in.imm2 < 4 ? in.imm2 : 0);
      if (in.imm >= uint32_t(Builtin::kCount_)) { write(in.dst, splat(0), m); return; }
      llvm::Value* base = frame_field(offsetof(Frame, builtins), ptr);
      write(in.dst, b.CreateAlignedLoad(vi32, gep8(base, row * W * 4), llvm::Align(4)), m);
      return;
    }
    case Op::kBarrier: barrier(); return;  // a coroutine's suspension (jit_codegen_coro.cpp)
    case Op::kImage: image(in, m); return;
    case Op::kDeriv: deriv(in, m); return;
    case Op::kSubgroup: subgroup(in, m); return;
    case Op::kAtomic64: {  // the shared runtime (compiler/atomic64.cpp), operands in scratch slots 0..7
      const Atomic64& w = p.atomics64[in.imm2];
      const Reg ops[6] = {in.src[0], in.src[1], w.value[0], w.value[1], w.cmp[0], w.cmp[1]};
      for (uint32_t k = 0; k < 6; ++k) b.CreateStore(read(ops[k]), scratch_slot(k));
      thunk("mosaic_jit_atomic64", b.getVoidTy(),
            {frame, b.getInt32(W), b.getInt32(index), mask_bits(m), mask_bits(b.CreateLoad(vi1, helper)), scratch_slot(0)});
      if (w.result[0] != kNoReg)
        for (uint32_t k = 0; k < 2; ++k) write(w.result[k], b.CreateLoad(vi32, scratch_slot(6 + k)), m);
      return;
    }
    case Op::kEmit:  // the shared runtime (compiler/geometry.cpp) reads the output slots
      thunk("mosaic_jit_emit", b.getVoidTy(),
            {frame, b.getInt32(in.imm), b.getInt32(W), mask_bits(m)});
      return;
    default: break;
  }
  uint32_t off = 0, desc = 0;
  const bool const_off = constant_of(p, in.src[0], off);
  const bool const_desc = constant_of(p, in.src[1], desc);
  const bool plain = in.op == Op::kLoad || in.op == Op::kStore;
  llvm::Value* not_helper = b.CreateNot(b.CreateLoad(vi1, helper));

  // Interface and private slots at a constant offset: whole-vector accesses.
  if (plain && const_off && (in.space == Space::kInput || in.space == Space::kOutput || in.space == Space::kPrivate)) {
    uint64_t word = (uint64_t(off) + in.imm2) / 4;
    if (in.space == Space::kPrivate) {
      if (word >= p.private_bytes / 4) {
        if (in.op == Op::kLoad) write(in.dst, splat(0), m);
        return;
      }
      llvm::Value* cell = gep8(frame_field(offsetof(Frame, priv), ptr), word * W * 4);
      // Lane arrays outside the function are only 4-byte aligned.
      if (in.op == Op::kLoad) write(in.dst, b.CreateAlignedLoad(vi32, cell, llvm::Align(4)), m);
      else b.CreateMaskedStore(read(in.src[2]), cell, llvm::Align(4), m);
      return;
    }
    const uint32_t slots = in.space == Space::kInput ? abi::input_slot_count(p.stage) : abi::kSlotCount;
    if (word >= slots || (in.op == Op::kStore && in.space == Space::kInput)) {
      if (in.op == Op::kLoad) write(in.dst, splat(0), m);
      return;
    }
    llvm::Value* area = in.space == Space::kInput ? (word < fused_inputs ? in_area : nullptr)
                                                  : (word < fused_outputs ? out_area : nullptr);
    if (area) {  // a fused routine's word (Codegen::fused_interface)
      llvm::Value* cell = gep8(area, word * W * 4);
      if (in.op == Op::kLoad) {
        write(in.dst, b.CreateLoad(vi32, cell), m);
      } else {
        llvm::Value* old = b.CreateLoad(vi32, cell);
        b.CreateStore(b.CreateSelect(b.CreateAnd(m, not_helper), read(in.src[2]), old), cell);
      }
      return;
    }
    llvm::Value* table = frame_field(in.space == Space::kInput ? offsetof(Frame, inputs) : offsetof(Frame, outputs), ptr);
    llvm::Value* has_table = b.CreateICmpNE(table, llvm::ConstantPointerNull::get(b.getPtrTy()));
    auto* from = b.GetInsertBlock();
    auto* look = llvm::BasicBlock::Create(ctx, "slot", fn);
    auto* have = llvm::BasicBlock::Create(ctx, "slot_have", fn);
    auto* done = llvm::BasicBlock::Create(ctx, "slot_done", fn);
    b.CreateCondBr(has_table, look, done);
    b.SetInsertPoint(look);
    llvm::Value* lanes = b.CreateLoad(ptr, gep8(table, word * sizeof(void*)));
    b.CreateCondBr(b.CreateICmpNE(lanes, llvm::ConstantPointerNull::get(b.getPtrTy())), have, done);
    b.SetInsertPoint(have);
    llvm::Value* loaded = nullptr;
    if (in.op == Op::kLoad) loaded = b.CreateAlignedLoad(vi32, lanes, llvm::Align(4));
    else b.CreateMaskedStore(read(in.src[2]), lanes, llvm::Align(4), b.CreateAnd(m, not_helper));
    b.CreateBr(done);
    b.SetInsertPoint(done);
    if (in.op == Op::kLoad) {
      auto* phi = b.CreatePHI(vi32, 3);
      phi->addIncoming(splat(0), from);
      phi->addIncoming(splat(0), look);
      phi->addIncoming(loaded, have);
      write(in.dst, phi, m);
    }
    return;
  }

  // Buffers, push constants and workgroup memory: per-lane bounds, as the interpreter.
  const bool buffer_space = in.space == Space::kStorageBuffer || in.space == Space::kUniform;
  const bool span_known = (buffer_space && const_desc && desc == 0) || in.space == Space::kPushConstant ||
                          in.space == Space::kWorkgroup;
  if (plain && span_known) {
    llvm::Value* data, *size;
    if (buffer_space) {
      llvm::Value* spans = frame_field(offsetof(Frame, buffers), ptr);
      llvm::Value* span = gep8(spans, uint64_t(in.imm) * sizeof(BufferSpan));
      data = b.CreateLoad(ptr, gep8(span, offsetof(BufferSpan, data)));
      size = b.CreateLoad(i64, gep8(span, offsetof(BufferSpan, size)));
    } else if (in.space == Space::kPushConstant) {
      data = frame_field(offsetof(Frame, push), ptr);
      size = frame_field(offsetof(Frame, push_size), i64);
    } else {
      data = frame_field(offsetof(Frame, shared), ptr);
      size = frame_field(offsetof(Frame, shared_size), i64);
    }
    if (in.op == Op::kStore && (in.space == Space::kPushConstant || in.space == Space::kUniform)) return;  // read-only
    llvm::Value* has_data = b.CreateICmpNE(data, llvm::ConstantPointerNull::get(b.getPtrTy()));
    if (in.op == Op::kLoad && const_off) {
      // One address for every lane (uniform-buffer constants): one scalar load.
      uint64_t a = uint64_t(off) + in.imm2;
      llvm::Value* ok = b.CreateAnd(has_data, b.CreateICmpULE(b.getInt64(a + 4), size));
      llvm::Value* word = b.CreateSelect(ok, gep8(data, 0), zero_word);
      llvm::Value* at = b.CreateSelect(ok, b.getInt64(a), b.getInt64(0));
      llvm::Value* v = b.CreateAlignedLoad(i32, b.CreateGEP(b.getInt8Ty(), word, at), llvm::Align(1));
      write(in.dst, b.CreateVectorSplat(W, v), m);
      return;
    }
    llvm::Value* addr = b.CreateAdd(b.CreateZExt(read(in.src[0]), vi64), llvm::ConstantInt::get(vi64, in.imm2));
    llvm::Value* end = b.CreateAdd(addr, llvm::ConstantInt::get(vi64, 4));
    llvm::Value* ok = b.CreateAnd(m, b.CreateICmpULE(end, b.CreateVectorSplat(W, size)));
    ok = b.CreateAnd(ok, b.CreateVectorSplat(W, has_data));
    llvm::Value* store_mask = in.op == Op::kStore ? b.CreateAnd(ok, not_helper) : ok;
    // Consecutive words from an active lane 0, all in bounds: one vector access;
    // otherwise a gather/scatter with each lane's own bounds check.
    std::vector<llvm::Constant*> steps_c(W);
    for (uint32_t l = 0; l < W; ++l) steps_c[l] = b.getInt64(uint64_t(l) * 4);
    llvm::Value* first = b.CreateExtractElement(addr, uint64_t(0));
    llvm::Value* expect = b.CreateAdd(b.CreateVectorSplat(W, first), llvm::ConstantVector::get(steps_c));
    llvm::Value* lane_ok = b.CreateOr(b.CreateICmpEQ(addr, expect), b.CreateNot(m));
    llvm::Value* contiguous = b.CreateAnd(b.CreateAnd(has_data, b.CreateExtractElement(m, uint64_t(0))),
                                          b.CreateICmpULE(b.CreateAdd(first, b.getInt64(uint64_t(W) * 4)), size));
    contiguous = b.CreateAnd(contiguous, b.CreateICmpEQ(b.CreateBitCast(lane_ok, b.getIntNTy(W)),
                                                        llvm::ConstantInt::getAllOnesValue(b.getIntNTy(W))));
    auto* vec = llvm::BasicBlock::Create(ctx, "contiguous", fn);
    auto* lanes = llvm::BasicBlock::Create(ctx, "per_lane", fn);
    auto* done = llvm::BasicBlock::Create(ctx, "access_done", fn);
    b.CreateCondBr(contiguous, vec, lanes);
    b.SetInsertPoint(vec);
    llvm::Value* base = b.CreateGEP(b.getInt8Ty(), data, first);
    llvm::Value* fast = nullptr;
    llvm::Value* vmask = in.op == Op::kStore ? b.CreateAnd(m, not_helper) : m;
    if (in.op == Op::kLoad) fast = b.CreateMaskedLoad(vi32, base, llvm::Align(1), vmask, splat(0));
    else b.CreateMaskedStore(read(in.src[2]), base, llvm::Align(1), vmask);
    b.CreateBr(done);
    b.SetInsertPoint(lanes);
    llvm::Value* ptrs = b.CreateGEP(b.getInt8Ty(), data, addr);
    llvm::Value* slow = nullptr;
    // Overlapping lanes are written in lane order (LangRef), as the interpreter does.
    if (in.op == Op::kLoad) slow = b.CreateMaskedGather(vi32, ptrs, llvm::Align(1), ok, splat(0));
    else b.CreateMaskedScatter(read(in.src[2]), ptrs, llvm::Align(1), store_mask);
    b.CreateBr(done);
    b.SetInsertPoint(done);
    if (in.op == Op::kLoad) {
      auto* phi = b.CreatePHI(vi32, 2);
      phi->addIncoming(fast, vec);
      phi->addIncoming(slow, lanes);
      write(in.dst, phi, m);
    }
    return;
  }

  // Everything else: the runtime, lane by lane.
  b.CreateStore(read(in.dst), scratch_slot(0));
  for (int k = 0; k < 4; ++k) b.CreateStore(read(in.src[k]), scratch_slot(uint32_t(k) + 1));
  thunk("mosaic_jit_memory", b.getVoidTy(),
        {frame, b.getInt32(W), b.getInt32(index), mask_bits(m), mask_bits(b.CreateLoad(vi1, helper)), scratch_slot(0),
         scratch_slot(1), scratch_slot(2), scratch_slot(3), scratch_slot(4)});
  if (!is_store(in.op)) write(in.dst, b.CreateLoad(vi32, scratch_slot(0)), m);
}

void Codegen::deriv(const Inst& in, llvm::Value* m) {
  // Quads are lanes 4q..4q+3: (x,y) (x+1,y) (x,y+1) (x+1,y+1); see interp_memory.cpp.
  std::vector<int> hi(W), lo(W);
  std::vector<llvm::Constant*> in_quad(W);
  for (uint32_t l = 0; l < W; ++l) {
    uint32_t q = l & ~3u, k = l & 3u;
    uint32_t row = in.imm2 ? (k >> 1) : 0, col = in.imm2 ? (k & 1) : 0;
    bool full = q + 4 <= W;
    hi[l] = !full ? l : in.imm == 0 ? q + row * 2 + 1 : q + 2 + col;
    lo[l] = !full ? l : in.imm == 0 ? q + row * 2 : q + col;
    in_quad[l] = b.getInt1(full);
  }
  llvm::Value* v = read_f(in.src[0]);
  llvm::Value* d = b.CreateFSub(b.CreateShuffleVector(v, hi), b.CreateShuffleVector(v, lo));
  write(in.dst, d, b.CreateAnd(m, llvm::ConstantVector::get(in_quad)));
}

void Codegen::subgroup(const Inst& in, llvm::Value* m) {
  // Cross-lane and rare: the shared runtime (compiler/subgroup.cpp) computes it.
  b.CreateStore(read(in.src[0]), scratch_slot(1));
  b.CreateStore(read(in.src[1]), scratch_slot(2));
  thunk("mosaic_jit_subgroup", b.getVoidTy(),
        {b.getInt32(in.imm), b.getInt32(in.imm2), b.getInt32(W), mask_bits(m), scratch_slot(0), scratch_slot(1),
         scratch_slot(2)});
  write(in.dst, b.CreateLoad(vi32, scratch_slot(0)), m);
}

void Codegen::image(const Inst& in, llvm::Value* m) {
  if (in.imm >= p.images.size()) { error = "image operand index"; return; }
  const ImageInst& ii = p.images[in.imm];
  // Operand i in slot i (image_call.h's ImageOperand), so the runtime finds them without a search.
  static_assert(kImageOperandCount <= kMaxImageRegs);
  Reg regs[kImageOperandCount];
  image_operands(ii, regs);
  auto slot = [&](uint32_t i) { return b.CreateConstInBoundsGEP1_64(i32, image_area, uint64_t(i) * W); };
  InlineSample fast;
  const bool inlined = inline_sample(ii, m, fast);  // the builder is then on the runtime's side
  for (uint32_t i = 0; i < kOperandResult; ++i)
    if (regs[i] != kNoReg) b.CreateStore(read(regs[i]), slot(i));
  thunk("mosaic_jit_image", b.getVoidTy(),
        {frame, b.getInt32(W), b.getInt32(in.imm), mask_bits(m), mask_bits(b.CreateLoad(vi1, helper)), image_area});
  llvm::Value* result[4];
  for (uint32_t k = 0; k < 4; ++k) result[k] = b.CreateLoad(vi32, slot(kOperandResult + k));
  if (inlined) {
    llvm::BasicBlock* called = b.GetInsertBlock();
    b.CreateBr(fast.join);
    b.SetInsertPoint(fast.join);
    for (uint32_t k = 0; k < 4; ++k) {
      auto* phi = b.CreatePHI(vi32, uint32_t(fast.fast.size()) + 1);
      phi->addIncoming(result[k], called);
      for (const InlineSample::Values& v : fast.fast) phi->addIncoming(v.r[k], v.block);
      result[k] = phi;
    }
  }
  for (uint32_t k = 0; k < 4; ++k)
    if (ii.result[k] != kNoReg) write(ii.result[k], result[k], m);
}

}  // namespace mosaic::jit
