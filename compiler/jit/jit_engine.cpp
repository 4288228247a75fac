// The JIT engine: one ORC LLJIT per process for the host CPU (its features,
// so AVX2 or AVX-512 as available), the -O2 pass pipeline, and the in-memory
// cache of compiled programs keyed by the program's full serialisation and
// the SIMD width (identical pipelines share code; it is freed with the last user).
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Transforms/InstCombine/InstCombine.h>
#include <llvm/Transforms/Scalar/ADCE.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>
#include <llvm/Transforms/Scalar/SROA.h>
#include <llvm/Transforms/Scalar/SimplifyCFG.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Target/TargetMachine.h>
#include <llvm/TargetParser/Host.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include "compiler/jit/jit.h"
#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_frame.h"

namespace mosaic::jit {
using namespace ir;

namespace {

struct Engine {
  std::unique_ptr<llvm::orc::LLJIT> lljit;
  std::unique_ptr<llvm::orc::JITTargetMachineBuilder> jtmb;  // for each thread's TargetMachine
  std::unique_ptr<llvm::TargetMachine> tm;  // data layout and triple only (const use)
  std::string cpu, features, error;
  std::mutex mu;  // LLJIT is thread-safe; the cache and the counter are not
  uint64_t next_id = 0;
  std::map<std::string, std::weak_ptr<const Code>> cache;
};

Engine* create_engine() {
  auto* e = new Engine();
  llvm::InitializeNativeTarget();
  llvm::InitializeNativeTargetAsmPrinter();
  auto jtmb = llvm::orc::JITTargetMachineBuilder::detectHost();
  if (!jtmb) { e->error = llvm::toString(jtmb.takeError()); return e; }
  jtmb->setCodeGenOptLevel(llvm::CodeGenOptLevel::Less);  // the IR is optimised already; -O1 instruction selection compiles faster
  jtmb->getOptions().AllowFPOpFusion = llvm::FPOpFusion::Strict;  // never contract: DESIGN §2
  e->cpu = jtmb->getCPU();
  e->features = jtmb->getFeatures().getString();
  auto tm = jtmb->createTargetMachine();
  if (!tm) { e->error = llvm::toString(tm.takeError()); return e; }
  e->tm = std::move(*tm);
  e->jtmb = std::make_unique<llvm::orc::JITTargetMachineBuilder>(*jtmb);
  // Shaders compile on whichever thread first runs them (raster workers, the
  // application's threads), so several at once: a TargetMachine per compile.
  auto lljit = llvm::orc::LLJITBuilder()
                   .setJITTargetMachineBuilder(std::move(*jtmb))
                   .setSupportConcurrentCompilation(true)
                   .create();
  if (!lljit) { e->error = llvm::toString(lljit.takeError()); return e; }
  e->lljit = std::move(*lljit);
  return e;
}

Engine& engine() {
  static Engine* e = create_engine();  // lives as long as the process: compiled code may be called until exit
  return *e;
}

class JitCode : public Code {
 public:
  llvm::orc::ResourceTrackerSP tracker;
  ~JitCode() override {
    std::lock_guard<std::mutex> lock(engine().mu);
    if (tracker) llvm::consumeError(tracker->remove());
  }
};

// Everything code generation reads, as bytes: equal keys generate equal code.
template <class T> void put(std::string& s, const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
std::string cache_key(const Program& p, uint32_t width) {
  std::string s;
  put(s, width);
  put(s, p.stage);
  put(s, p.private_bytes);
  put(s, uint32_t(p.images.size()));
  for (const RegInfo& r : p.regs) { put(s, r.type); put(s, r.is_const); put(s, r.value); }
  s += '|';
  for (const Inst& in : p.insts) {
    put(s, in.op); put(s, in.type); put(s, in.space); put(s, in.dst);
    for (Reg r : in.src) put(s, r);
    put(s, in.imm); put(s, in.imm2);
  }
  s += '|';
  auto region = [&](const Region& r) {
    put(s, uint32_t(r.size()));
    for (Stmt st : r) put(s, uint32_t(st.index) | (uint32_t(st.is_node) << 31));
  };
  for (const Node& n : p.nodes) {
    put(s, n.kind); put(s, n.cond); put(s, n.target);
    put(s, uint32_t(n.regions.size()));
    for (const Region& r : n.regions) region(r);
    for (const SwitchCase& c : n.cases) {
      put(s, c.is_default); put(s, c.prologue); put(s, uint32_t(c.values.size()));
      for (uint32_t v : c.values) put(s, v);
    }
  }
  region(p.body);
  for (const Atomic64& w : p.atomics64) {
    put(s, w.op);
    for (int k = 0; k < 2; ++k) { put(s, w.value[k]); put(s, w.cmp[k]); put(s, w.result[k]); }
  }
  for (const ImageInst& ii : p.images) {
    Reg names[kMaxImageRegs];
    uint32_t n = image_regs(ii, names);
    put(s, n);
    for (uint32_t i = 0; i < n; ++i) put(s, names[i]);
    for (Reg r : ii.result) put(s, r);
  }
  return s;
}

// The code is vector code already and has no calls to inline or loops to
// vectorise, so the full -O2 module pipeline spends most of its time finding
// nothing: by default a lean function pipeline (promotion to SSA, combining,
// CSE, CFG cleanup) gives the same code in a fraction of the compile time.
// MOSAIC_JIT_OPT=2 runs LLVM's -O2 pipeline instead.
// A TargetMachine caches subtargets as it is used, so each compiling thread has its own.
llvm::TargetMachine* thread_target_machine(Engine& e) {
  thread_local std::unique_ptr<llvm::TargetMachine> tm = [&e]() -> std::unique_ptr<llvm::TargetMachine> {
    auto t = e.jtmb->createTargetMachine();
    if (!t) {
      llvm::consumeError(t.takeError());
      return nullptr;
    }
    return std::move(*t);
  }();
  return tm.get();
}

void optimize(Engine& e, llvm::Module& m) {
  llvm::LoopAnalysisManager lam;
  llvm::FunctionAnalysisManager fam;
  llvm::CGSCCAnalysisManager cgam;
  llvm::ModuleAnalysisManager mam;
  llvm::PassBuilder pb(thread_target_machine(e));
  pb.registerModuleAnalyses(mam);
  pb.registerCGSCCAnalyses(cgam);
  pb.registerFunctionAnalyses(fam);
  pb.registerLoopAnalyses(lam);
  pb.crossRegisterProxies(lam, fam, cgam, mam);
  static const bool full = [] {
    const char* o = std::getenv("MOSAIC_JIT_OPT");
    return o && o[0] == '2';
  }();
  if (full) {
    llvm::ModulePassManager mpm = pb.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O2);
    mpm.run(m, mam);
    return;
  }
  llvm::FunctionPassManager fpm;
  fpm.addPass(llvm::SROAPass(llvm::SROAOptions::ModifyCFG));
  fpm.addPass(llvm::EarlyCSEPass());
  fpm.addPass(llvm::InstCombinePass());
  fpm.addPass(llvm::SimplifyCFGPass());
  fpm.addPass(llvm::EarlyCSEPass());
  fpm.addPass(llvm::InstCombinePass());
  fpm.addPass(llvm::ADCEPass());
  fpm.addPass(llvm::SimplifyCFGPass());
  for (llvm::Function& f : m)
    if (!f.isDeclaration()) fpm.run(f, fam);
}

}  // namespace

Status compile(const Program& p, uint32_t simd_width, std::shared_ptr<const Code>& out) {
  out.reset();
  if (simd_width == 0 || simd_width > abi::kMaxSimdWidth)
    return Status::error(StatusCode::kInvalidArgument, "SIMD width must be 1..16");
  if (p.uses_barrier) return Status::error(StatusCode::kUnsupported, "JIT: workgroup barriers run on the interpreter");
  Engine& e = engine();
  if (!e.lljit) return Status::error(StatusCode::kUnsupported, "JIT: no LLVM target for this host: " + e.error);
  std::string key = cache_key(p, simd_width);
  std::string name;
  {
    std::lock_guard<std::mutex> lock(e.mu);
    auto it = e.cache.find(key);
    if (it != e.cache.end())
      if ((out = it->second.lock())) return Status::ok();
    name = "mosaic_stage_" + std::to_string(e.next_id++);
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto ctx = std::make_unique<llvm::LLVMContext>();
  auto mod = std::make_unique<llvm::Module>(name, *ctx);
  mod->setDataLayout(e.tm->createDataLayout());
  mod->setTargetTriple(e.tm->getTargetTriple().str());
  Codegen cg(p, simd_width, *ctx, *mod);
  if (!cg.build(name)) return Status::error(StatusCode::kUnsupported, "JIT: cannot compile " + cg.error);
  std::string broken;
  llvm::raw_string_ostream os(broken);
  if (llvm::verifyFunction(*cg.fn, &os)) return Status::error(StatusCode::kUnsupported, "JIT: invalid LLVM IR: " + os.str());
  cg.fn->addFnAttr("target-cpu", e.cpu);
  cg.fn->addFnAttr("target-features", e.features);
  cg.fn->addFnAttr(llvm::Attribute::NoUnwind);
  const auto t1 = clock::now();
  optimize(e, *mod);
  const auto t2 = clock::now();
  if (const char* dump = std::getenv("MOSAIC_DUMP_LLVM"); dump && dump[0] == '1') mod->print(llvm::errs(), nullptr);
  auto code = std::make_shared<JitCode>();
  code->width = simd_width;
  for (const Inst& in : p.insts)
    if (in.op == Op::kBuiltin && in.imm < 32) code->builtins_used |= 1u << in.imm;
  code->uses_private = p.private_bytes > 0;
  code->tracker = e.lljit->getMainJITDylib().createResourceTracker();
  if (llvm::Error err = e.lljit->addIRModule(code->tracker, llvm::orc::ThreadSafeModule(std::move(mod), std::move(ctx))))
    return Status::error(StatusCode::kUnsupported, "JIT: " + llvm::toString(std::move(err)));
  auto sym = e.lljit->lookup(name);
  if (!sym) return Status::error(StatusCode::kUnsupported, "JIT: " + llvm::toString(sym.takeError()));
  code->fn = sym->toPtr<GroupFn>();
  if (const char* stats = std::getenv("MOSAIC_JIT_STATS"); stats && stats[0] == '1') {
    auto ms = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    std::fprintf(stderr, "mosaic jit: %s W=%u %zu insts: IR %.2f ms, passes %.2f ms, machine code %.2f ms\n",
                 p.entry_name.c_str(), simd_width, p.insts.size(), ms(t0, t1), ms(t1, t2), ms(t2, clock::now()));
  }
  {
    std::lock_guard<std::mutex> lock(e.mu);
    e.cache[key] = code;
    // Forget entries whose code is gone, so the map does not grow forever.
    for (auto it = e.cache.begin(); it != e.cache.end();) it = it->second.expired() ? e.cache.erase(it) : std::next(it);
  }
  out = code;
  return Status::ok();
}

}  // namespace mosaic::jit
