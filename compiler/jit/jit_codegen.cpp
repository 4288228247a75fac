// JIT code generation: the function frame, registers, masks and the
// structured control flow, mirroring interp.cpp's Runner construct by construct.
#include "compiler/jit/jit_codegen.h"

#include "compiler/jit/jit_frame.h"
#include "compiler/passes.h"

namespace mosaic::jit {
using namespace ir;

llvm::Value* Codegen::read(Reg r) {
  if (r == kNoReg) return llvm::Constant::getNullValue(vi32);
  if (p.regs[r].is_const) return splat(p.regs[r].value);
  return b.CreateLoad(vi32, regs[r]);
}

void Codegen::write(Reg r, llvm::Value* v, llvm::Value* mask) {
  if (r == kNoReg || p.regs[r].is_const) return;
  if (v->getType() != vi32) v = b.CreateBitCast(v, vi32);
  llvm::Value* old = b.CreateLoad(vi32, regs[r]);
  b.CreateStore(b.CreateSelect(mask, v, old), regs[r]);
}

void Codegen::write_all(Reg r, llvm::Value* v) {
  if (r == kNoReg || p.regs[r].is_const) return;
  if (v->getType() != vi32) v = b.CreateBitCast(v, vi32);
  b.CreateStore(v, regs[r]);
}

llvm::Value* Codegen::any(llvm::Value* mask) {
  return b.CreateICmpNE(b.CreateBitCast(mask, b.getIntNTy(W)), b.getIntN(W, 0));
}

llvm::Value* Codegen::mask_bits(llvm::Value* mask) {
  return b.CreateZExt(b.CreateBitCast(mask, b.getIntNTy(W)), i32);
}

llvm::Value* Codegen::frame_field(size_t offset, llvm::Type* t) {
  return b.CreateLoad(t, b.CreateConstInBoundsGEP1_64(b.getInt8Ty(), frame, offset));
}

llvm::Value* Codegen::thunk(const char* name, llvm::Type* ret, std::vector<llvm::Value*> args) {
  std::vector<llvm::Type*> types;
  for (llvm::Value* a : args) types.push_back(a->getType());
  auto* ft = llvm::FunctionType::get(ret, types, false);
  // By name, resolved when the object is linked (jit_engine.cpp defines the
  // runtime's addresses): object files stay valid in another process, so
  // pipeline caches can keep them.
  return b.CreateCall(mod.getOrInsertFunction(name, ft), args);
}

llvm::Value* Codegen::scratch_slot(uint32_t k) { return b.CreateConstInBoundsGEP1_64(i32, scratch, uint64_t(k) * W); }

namespace {
uint32_t direct_insts(const Region& r) {
  uint32_t n = 0;
  for (Stmt s : r) n += !s.is_node;
  return n;
}
}  // namespace

void Codegen::inst(uint32_t index, llvm::AllocaInst* mask_slot) {
  const Inst& in = p.insts[index];
  llvm::Value* m = b.CreateLoad(vi1, mask_slot);
  if (is_pure(in.op)) {
    llvm::Value* v = pure(in);
    if (!v) return;
    if (in.imm & kUnmaskedWrite) write_all(in.dst, v);  // no read sees the inactive lanes (write_masks.cpp)
    else write(in.dst, v, m);
    return;
  }
  memory(index, m);
}

void Codegen::region(const Region& r, llvm::AllocaInst* mask, size_t begin, size_t end) {
  if (end > r.size()) end = r.size();
  for (size_t i = begin; i < end && error.empty(); ++i) {
    if (r[i].is_node) node(r[i].index, mask);
    else inst(r[i].index, mask);
  }
}

void Codegen::node(uint32_t idx, llvm::AllocaInst* mask) {
  const Node& n = p.nodes[idx];
  llvm::AllocaInst** nm = &masks[size_t(idx) * 4];
  llvm::Value* none = llvm::Constant::getNullValue(vi1);
  // Runs `r` under `slot` only when some lane of it is active.
  auto guarded = [&](const Region& r, llvm::AllocaInst* slot, size_t begin = 0, size_t end = ~size_t(0)) {
    if (begin >= std::min(end, r.size())) return;
    auto* body = llvm::BasicBlock::Create(ctx, "region", fn);
    auto* join = llvm::BasicBlock::Create(ctx, "join", fn);
    b.CreateCondBr(any(b.CreateLoad(vi1, slot)), body, join);
    b.SetInsertPoint(body);
    region(r, slot, begin, end);
    b.CreateBr(join);
    b.SetInsertPoint(join);
  };
  switch (n.kind) {
    case NodeKind::kIf: {
      llvm::Value* m = b.CreateLoad(vi1, mask);
      llvm::Value* c = b.CreateICmpNE(read(n.cond), splat(0));
      b.CreateStore(b.CreateAnd(m, c), nm[0]);
      b.CreateStore(b.CreateAnd(m, b.CreateNot(c)), nm[1]);
      b.CreateStore(none, nm[2]);
      guarded(n.regions[0], nm[0]);
      guarded(n.regions[1], nm[1]);
      llvm::Value* t = b.CreateLoad(vi1, nm[0]), *f = b.CreateLoad(vi1, nm[1]), *k = b.CreateLoad(vi1, nm[2]);
      b.CreateStore(b.CreateOr(b.CreateOr(t, f), k), mask);
      return;
    }
    case NodeKind::kLoop: {
      b.CreateStore(none, nm[2]);
      auto* header = llvm::BasicBlock::Create(ctx, "loop", fn);
      auto* body = llvm::BasicBlock::Create(ctx, "body", fn);
      auto* exit = llvm::BasicBlock::Create(ctx, "loop_exit", fn);
      b.CreateBr(header);
      b.SetInsertPoint(header);
      b.CreateCondBr(any(b.CreateLoad(vi1, mask)), body, exit);
      b.SetInsertPoint(body);
      b.CreateStore(none, nm[3]);
      region(n.regions[0], mask);
      b.CreateStore(b.CreateOr(b.CreateLoad(vi1, mask), b.CreateLoad(vi1, nm[3])), mask);
      // The continue construct only when some lane reaches it, as in the
      // interpreter: the writes write_masks.cpp lets a lockstep loop's
      // continue construct make to every lane rely on it.
      if (n.regions.size() > 1) guarded(n.regions[1], mask);
      // Every iteration spends the instructions it ran directly, and polls the
      // watchdog's word (a monotonic load, so it is re-read each time).
      uint64_t cost = 1 + direct_insts(n.regions[0]) + (n.regions.size() > 1 ? direct_insts(n.regions[1]) : 0);
      llvm::Value* left = b.CreateLoad(i64, steps);
      llvm::LoadInst* word = b.CreateAlignedLoad(i32, cancel, llvm::Align(4));
      word->setAtomic(llvm::AtomicOrdering::Monotonic);
      llvm::Value* stop = b.CreateOr(b.CreateICmpULT(left, b.getInt64(cost)), b.CreateICmpNE(word, b.getInt32(0)));
      auto* next = llvm::BasicBlock::Create(ctx, "loop_next", fn);
      b.CreateCondBr(stop, over_budget, next);
      b.SetInsertPoint(next);
      b.CreateStore(b.CreateSub(left, b.getInt64(cost)), steps);
      b.CreateBr(header);
      b.SetInsertPoint(exit);
      b.CreateStore(b.CreateLoad(vi1, nm[2]), mask);
      return;
    }
    case NodeKind::kSwitch: {
      llvm::Value* sel = read(n.cond);
      b.CreateStore(none, nm[2]);
      b.CreateStore(none, nm[3]);
      llvm::Value* matched = none;
      for (const SwitchCase& c : n.cases)
        for (uint32_t v : c.values) matched = b.CreateOr(matched, b.CreateICmpEQ(sel, splat(v)));
      for (size_t i = 0; i < n.regions.size(); ++i) {
        const SwitchCase& c = n.cases[i];
        llvm::Value* hit = none;
        for (uint32_t v : c.values) hit = b.CreateOr(hit, b.CreateICmpEQ(sel, splat(v)));
        if (c.is_default) hit = b.CreateOr(hit, b.CreateNot(matched));
        b.CreateStore(b.CreateAnd(b.CreateLoad(vi1, mask), hit), nm[0]);
        guarded(n.regions[i], nm[0], 0, c.prologue);  // edge copies: direct entries only
        b.CreateStore(b.CreateOr(b.CreateLoad(vi1, nm[0]), b.CreateLoad(vi1, nm[3])), nm[0]);
        b.CreateStore(none, nm[3]);
        guarded(n.regions[i], nm[0], c.prologue);
        b.CreateStore(b.CreateOr(b.CreateLoad(vi1, nm[2]), b.CreateLoad(vi1, nm[0])), nm[2]);
      }
      b.CreateStore(b.CreateLoad(vi1, nm[2]), mask);
      return;
    }
    case NodeKind::kBreak:
    case NodeKind::kContinue:
    case NodeKind::kFallThrough: {
      llvm::AllocaInst* park = masks[size_t(n.target) * 4 + (n.kind == NodeKind::kBreak ? 2 : 3)];
      b.CreateStore(b.CreateOr(b.CreateLoad(vi1, park), b.CreateLoad(vi1, mask)), park);
      b.CreateStore(none, mask);
      return;
    }
    case NodeKind::kKill:
      b.CreateStore(b.CreateOr(b.CreateLoad(vi1, killed), b.CreateLoad(vi1, mask)), killed);
      b.CreateStore(none, mask);
      return;
    case NodeKind::kDemote:
      b.CreateStore(b.CreateOr(b.CreateLoad(vi1, helper), b.CreateLoad(vi1, mask)), helper);
      return;
    case NodeKind::kReturn:
    case NodeKind::kUnreachable: b.CreateStore(none, mask); return;
  }
}

bool Codegen::build(const std::string& name) {
  i32 = b.getInt32Ty();
  i64 = b.getInt64Ty();
  f32 = b.getFloatTy();
  ptr = b.getPtrTy();
  vi32 = llvm::FixedVectorType::get(i32, W);
  vf32 = llvm::FixedVectorType::get(f32, W);
  vi1 = llvm::FixedVectorType::get(b.getInt1Ty(), W);
  vi64 = llvm::FixedVectorType::get(i64, W);
  vptr = llvm::FixedVectorType::get(ptr, W);
  zero_word = new llvm::GlobalVariable(mod, i32, true, llvm::GlobalValue::InternalLinkage, b.getInt32(0), "zero_word");
  // Barriers only exist in compute programs (jit::compile refuses the rest).
  coroutine = p.uses_barrier;
  if (coroutine) {
    fn = llvm::Function::Create(llvm::FunctionType::get(ptr, {ptr}, false), llvm::Function::InternalLinkage,
                                name + "_coro", mod);
    fn->setPresplitCoroutine();
  } else if (fused_interface) {
    fn = llvm::Function::Create(llvm::FunctionType::get(i32, {ptr, ptr, ptr}, false), llvm::Function::InternalLinkage,
                                name, mod);
    fn->addFnAttr(llvm::Attribute::AlwaysInline);
    in_area = fn->getArg(1);
    out_area = fn->getArg(2);
    exported = fn;
  } else {
    fn = llvm::Function::Create(llvm::FunctionType::get(i32, {ptr}, false), llvm::Function::ExternalLinkage, name, mod);
    exported = fn;
  }
  frame = fn->getArg(0);
  auto* entry = llvm::BasicBlock::Create(ctx, "entry", fn);
  b.SetInsertPoint(entry);
  if (coroutine) begin_coroutine();
  nan_free = ir::unobserved_nan_payloads(p);
  regs.assign(p.regs.size(), nullptr);
  for (size_t r = 0; r < p.regs.size(); ++r) {
    if (p.regs[r].is_const) continue;
    regs[r] = b.CreateAlloca(vi32);
    b.CreateStore(llvm::Constant::getNullValue(vi32), regs[r]);  // the interpreter zeroes registers too
  }
  masks.assign(p.nodes.size() * 4, nullptr);
  for (auto& m : masks) {
    m = b.CreateAlloca(vi1);
    b.CreateStore(llvm::Constant::getNullValue(vi1), m);
  }
  auto bits_to_mask = [&](llvm::Value* bits) { return b.CreateBitCast(b.CreateTrunc(bits, b.getIntNTy(W)), vi1); };
  helper = b.CreateAlloca(vi1);
  b.CreateStore(bits_to_mask(frame_field(offsetof(Frame, helper_mask), i32)), helper);
  killed = b.CreateAlloca(vi1);
  b.CreateStore(llvm::Constant::getNullValue(vi1), killed);
  steps = b.CreateAlloca(i64);
  b.CreateStore(frame_field(offsetof(Frame, steps_left), i64), steps);
  cancel = frame_field(offsetof(Frame, cancel), ptr);
  scratch = b.CreateAlloca(llvm::ArrayType::get(i32, 8 * W));
  image_area = b.CreateAlloca(llvm::ArrayType::get(i32, kMaxImageRegs * W));
  scratch->setAlignment(llvm::Align(64));  // holds whole vectors
  image_area->setAlignment(llvm::Align(64));
  llvm::AllocaInst* run = b.CreateAlloca(vi1);
  b.CreateStore(bits_to_mask(frame_field(offsetof(Frame, exec_mask), i32)), run);

  over_budget = llvm::BasicBlock::Create(ctx, "over_budget", fn);
  region(p.body, run);
  if (!error.empty()) return false;
  b.CreateStore(mask_bits(b.CreateLoad(vi1, killed)), field_ptr(offsetof(Frame, killed_mask)));
  b.CreateStore(mask_bits(b.CreateLoad(vi1, helper)), field_ptr(offsetof(Frame, helper_mask)));
  b.CreateStore(b.CreateLoad(i64, steps), field_ptr(offsetof(Frame, steps_left)));
  finish(kGroupOk);
  b.SetInsertPoint(over_budget);
  b.CreateStore(b.getInt64(0), field_ptr(offsetof(Frame, steps_left)));
  finish(kGroupOverBudget);
  if (coroutine) build_resume_entry(name);
  return true;
}

llvm::Value* Codegen::field_ptr(size_t offset) { return b.CreateConstInBoundsGEP1_64(b.getInt8Ty(), frame, offset); }

void Codegen::finish(int32_t status) {
  if (!coroutine) {
    b.CreateRet(b.getInt32(status));
    return;
  }
  b.CreateStore(b.getInt32(status), field_ptr(offsetof(Frame, status)));
  b.CreateBr(coro_return);
}

}  // namespace mosaic::jit
