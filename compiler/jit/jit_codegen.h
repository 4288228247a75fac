// Internal: Mosaic IR -> LLVM IR for one program at SIMD width W.
//
// Every IR register is an alloca of <W x i32> (bool registers hold 0/1, float
// registers their bits) that SROA/mem2reg promote to SSA; a masked register
// write is a select. Execution masks are allocas of <W x i1>, laid out exactly
// like the interpreter's per-construct masks (interp.cpp), so the generated
// control flow is the interpreter's, with branches around regions whose mask
// is empty. Split by concern: jit_codegen.cpp (function, registers, control
// flow), jit_codegen_ops.cpp (pure ops), jit_codegen_math.cpp (transcendentals), jit_codegen_memory.cpp (memory,
// built-ins, derivatives, images, subgroup operations), jit_codegen_sample.cpp (the inline sampler).
#pragma once
#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compiler/ir.h"
#include "compiler/status.h"

namespace mosaic::jit {

struct Codegen {
  const ir::Program& p;
  uint32_t W;
  llvm::LLVMContext& ctx;
  llvm::Module& mod;
  llvm::IRBuilder<> b;
  llvm::Function* fn = nullptr;          // the program's code
  llvm::Function* exported = nullptr;    // the GroupFn: fn itself unless fn is a coroutine
  llvm::Value* frame = nullptr;          // Frame*
  llvm::BasicBlock* over_budget = nullptr;
  // Programs with workgroup barriers: `body` is a switched-resume coroutine
  // that suspends at each Barrier; `fn` starts or resumes it.
  bool coroutine = false;
  llvm::Value* coro_handle = nullptr;
  llvm::BasicBlock* coro_return = nullptr;  // coro.end, then return to the caller
  std::string error;                     // set when something cannot be compiled

  llvm::Type* i32 = nullptr;
  llvm::Type* i64 = nullptr;
  llvm::Type* f32 = nullptr;
  llvm::Type* ptr = nullptr;
  llvm::VectorType* vi32 = nullptr;  // <W x i32>
  llvm::VectorType* vf32 = nullptr;
  llvm::VectorType* vi1 = nullptr;
  llvm::VectorType* vi64 = nullptr;
  llvm::VectorType* vptr = nullptr;

  std::vector<llvm::AllocaInst*> regs;   // per IR register (nullptr: constant)
  std::vector<llvm::AllocaInst*> masks;  // 4 per construct node, as in the interpreter
  std::vector<uint8_t> nan_free;        // per IR register: no result sees its NaN payloads (passes.h)
  llvm::AllocaInst* helper = nullptr;    // <W x i1>: demoted / helper lanes
  llvm::AllocaInst* killed = nullptr;
  llvm::AllocaInst* steps = nullptr;     // i64 budget left
  llvm::Value* cancel = nullptr;         // Frame::cancel: the watchdog's word
  llvm::AllocaInst* scratch = nullptr;   // [8 x W x i32] thunk operands
  llvm::AllocaInst* image_area = nullptr;
  llvm::Constant* zero_word = nullptr;   // what out-of-bounds scalar loads read
  // A fused fragment routine builds the program into its own module as an
  // internal, always-inlined function whose input words [0, fused_inputs) and
  // output words [0, fused_outputs) at constant offsets live in the caller's
  // arrays (arguments 2 and 3, W words per slot), which the inliner and SROA
  // then turn into registers; other interface words use the Frame's tables.
  bool fused_interface = false;
  uint32_t fused_inputs = 0, fused_outputs = 0;
  llvm::Value* in_area = nullptr;
  llvm::Value* out_area = nullptr;

  Codegen(const ir::Program& prog, uint32_t width, llvm::LLVMContext& c, llvm::Module& m)
      : p(prog), W(width), ctx(c), mod(m), b(c) {}

  // jit_codegen.cpp
  bool build(const std::string& name);
  void finish(int32_t status);   // the group's end: status into the Frame, then return
  // jit_codegen_coro.cpp
  void begin_coroutine();         // fn's frame: coro.id, its memory, coro.begin
  void barrier();                 // suspends until every SIMD group of the workgroup got here
  void build_resume_entry(const std::string& name);  // `exported`: starts or resumes fn
  llvm::Value* read(ir::Reg r);                                  // <W x i32>
  llvm::Value* read_f(ir::Reg r) { return b.CreateBitCast(read(r), vf32); }
  void write(ir::Reg r, llvm::Value* v, llvm::Value* mask);       // v: <W x i32> or <W x float>
  void write_all(ir::Reg r, llvm::Value* v);                      // every lane: ir::kUnmaskedWrite
  llvm::Value* splat(uint32_t v) { return llvm::ConstantInt::get(vi32, v); }
  llvm::Value* any(llvm::Value* mask);                            // i1
  llvm::Value* mask_bits(llvm::Value* mask);                      // i32 lane bits
  llvm::Value* frame_field(size_t offset, llvm::Type* t);         // load of a Frame member
  llvm::Value* field_ptr(size_t offset);                          // address of a Frame member
  llvm::Value* thunk(const char* name, llvm::Type* ret, std::vector<llvm::Value*> args);  // a jit_frame.h runtime function
  llvm::Value* scratch_slot(uint32_t k);                          // ptr to W words
  void region(const ir::Region& r, llvm::AllocaInst* mask, size_t begin = 0, size_t end = ~size_t(0));
  void node(uint32_t idx, llvm::AllocaInst* mask);
  void inst(uint32_t index, llvm::AllocaInst* mask);

  // jit_codegen_ops.cpp: the value of a pure op on all lanes (<W x i32>).
  llvm::Value* pure(const ir::Inst& in);
  // jit_codegen_f64.cpp: an inlined double op, nullptr when it takes mosaic_jit_pure.
  llvm::Value* pure_f64(const ir::Inst& in);
  // jit_codegen_math.cpp: an inlined transcendental (compiler/lane_math.h; <W x float>, NaNs
  // not yet canonical), nullptr for other ops.
  llvm::Value* pure_math(const ir::Inst& in);
  // jit_codegen_memory.cpp
  void memory(uint32_t index, llvm::Value* mask);
  void image(const ir::Inst& in, llvm::Value* mask);
  // jit_codegen_sample.cpp: the inline sampler. False (nothing emitted) for an
  // instruction it never takes; otherwise it branches at run time to its own
  // blocks, whose results `fast` lists, or leaves the builder in the block
  // that is to call the runtime; both then go to `join`.
  struct InlineSample {
    struct Values {
      llvm::Value* r[4];
      llvm::BasicBlock* block;
    };
    std::vector<Values> fast;
    llvm::BasicBlock* join = nullptr;
  };
  bool inline_sample(const ir::ImageInst& ii, llvm::Value* mask, InlineSample& out);
  void deriv(const ir::Inst& in, llvm::Value* mask);
  void subgroup(const ir::Inst& in, llvm::Value* mask);
};

// jit_engine.cpp: compiles a module of glue around compiled programs (no IR
// program of its own; jit_fused.cpp), cached under `key`. `build` fills the
// module and defines the function `name`, which Code::fn then points to.
class Code;
Status compile_glue(const std::string& key, const std::function<bool(llvm::Module&, const std::string&)>& build,
                    std::shared_ptr<const Code>& out);

}  // namespace mosaic::jit
