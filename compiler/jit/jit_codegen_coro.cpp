// JIT code generation: workgroup barriers. A program with barriers becomes an
// LLVM switched-resume coroutine (one per SIMD group) that suspends at each
// Barrier instruction; jit_runtime.cpp resumes the groups of a workgroup in
// group order, so when one passes a barrier every group has reached it (Vulkan
// requires barriers in workgroup-uniform control flow). LLVM's CoroSplit pass
// (jit_engine.cpp) keeps in the coroutine frame only the values live across a
// suspension, and the code between barriers stays as fast as without them.
#include <llvm/IR/Intrinsics.h>

#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {

void Codegen::begin_coroutine() {
  llvm::Value* null = llvm::ConstantPointerNull::get(llvm::PointerType::get(ctx, 0));
  llvm::Value* id = b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_id),
                                 {b.getInt32(0), null, null, null});
  llvm::Value* size = b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_size, {i64}));
  llvm::Value* align = b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_align, {i64}));
  // The runtime's memory, reused by the group's slot from workgroup to workgroup: no allocation per workgroup.
  llvm::Value* mem = thunk("mosaic_jit_coro_frame", ptr, {frame, size, align});
  coro_handle = b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_begin), {id, mem});
  // Every way out of the coroutine (the end, a suspension) returns through here.
  coro_return = llvm::BasicBlock::Create(ctx, "coro_return", fn);
  llvm::IRBuilder<> r(coro_return);
  r.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_end),
               {coro_handle, r.getFalse(), llvm::ConstantTokenNone::get(ctx)});
  r.CreateRet(coro_handle);
}

void Codegen::barrier() {
  if (!coroutine) {
    error = "barrier outside a compute program";
    return;
  }
  // The budget is shared by the workgroup's groups: hand it over while suspended.
  b.CreateStore(b.CreateLoad(i64, steps), field_ptr(offsetof(Frame, steps_left)));
  b.CreateStore(b.getInt32(kGroupAtBarrier), field_ptr(offsetof(Frame, status)));
  llvm::Value* s = b.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_suspend),
                                {llvm::ConstantTokenNone::get(ctx), b.getFalse()});
  auto* resumed = llvm::BasicBlock::Create(ctx, "after_barrier", fn);
  // 0: resumed; 1: destroyed (never: the runtime abandons a frame it no longer needs); default: suspended.
  llvm::SwitchInst* sw = b.CreateSwitch(s, coro_return, 2);
  sw->addCase(b.getInt8(0), resumed);
  sw->addCase(b.getInt8(1), coro_return);
  b.SetInsertPoint(resumed);
  b.CreateStore(frame_field(offsetof(Frame, steps_left), i64), steps);
}

void Codegen::build_resume_entry(const std::string& name) {
  exported = llvm::Function::Create(llvm::FunctionType::get(i32, {ptr}, false), llvm::Function::ExternalLinkage, name, mod);
  llvm::Value* f = exported->getArg(0);
  auto* entry = llvm::BasicBlock::Create(ctx, "entry", exported);
  auto* start = llvm::BasicBlock::Create(ctx, "start", exported);
  auto* resume = llvm::BasicBlock::Create(ctx, "resume", exported);
  auto* done = llvm::BasicBlock::Create(ctx, "done", exported);
  llvm::IRBuilder<> e(entry);
  llvm::Value* handle_ptr = e.CreateConstInBoundsGEP1_64(e.getInt8Ty(), f, offsetof(Frame, coro));
  llvm::Value* handle = e.CreateLoad(ptr, handle_ptr);
  e.CreateCondBr(e.CreateIsNull(handle), start, resume);
  e.SetInsertPoint(start);
  e.CreateStore(e.CreateCall(fn, {f}), handle_ptr);
  e.CreateBr(done);
  e.SetInsertPoint(resume);
  e.CreateCall(llvm::Intrinsic::getDeclaration(&mod, llvm::Intrinsic::coro_resume), {handle});
  e.CreateBr(done);
  e.SetInsertPoint(done);
  e.CreateRet(e.CreateLoad(i32, e.CreateConstInBoundsGEP1_64(e.getInt8Ty(), f, offsetof(Frame, status))));
}

}  // namespace mosaic::jit
