// The JIT engine: one ORC LLJIT per process for the host CPU (its features,
// so AVX2 or AVX-512 as available), the -O2 pass pipeline, and the in-memory
// cache of compiled programs keyed by the program's full serialisation and
// the SIMD width (identical pipelines share code; it is freed with the last user).
// Each program is compiled to a relocatable object file, which is linked into
// the process and kept with the code, so that pipeline caches can store it and
// link it again later, in this process or another, without compiling; the
// on-disk cache (jit_disk_cache.h) keeps them across runs too.
#include <llvm/Config/llvm-config.h>
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/IR/Verifier.h>
#include <llvm/MC/MCContext.h>
#include <llvm/Support/MemoryBuffer.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Transforms/Coroutines/CoroCleanup.h>
#include <llvm/Transforms/Coroutines/CoroEarly.h>
#include <llvm/Transforms/Coroutines/CoroSplit.h>
#include <llvm/Transforms/IPO/AlwaysInliner.h>
#include <llvm/Transforms/InstCombine/InstCombine.h>
#include <llvm/Transforms/Scalar/ADCE.h>
#include <llvm/Transforms/Scalar/EarlyCSE.h>
#include <llvm/Transforms/Scalar/SROA.h>
#include <llvm/Transforms/Scalar/SimplifyCFG.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Target/TargetMachine.h>
#include <llvm/TargetParser/Host.h>

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <condition_variable>
#include <map>
#include <mutex>
#include <random>
#include <set>

#include "compiler/jit/jit.h"
#include "compiler/jit/jit_codegen.h"
#include "compiler/jit/jit_disk_cache.h"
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
  std::string name_prefix;  // unique per process: objects from other processes keep their own names
  std::string key_prefix;   // the host CPU, its features, LLVM and this build: code_key()'s start
  std::map<std::string, std::weak_ptr<const Code>> cache;
  // Keys being compiled now: a second compile of one (two pipelines' equal
  // stages compiling in the background at once) waits for the first's code.
  std::set<std::string> compiling;
  std::condition_variable compiled;
};

// MOSAIC_JIT_OPT=2: LLVM's -O2 pipeline instead of the lean one (optimize()).
bool full_pipeline() {
  static const bool full = [] {
    const char* o = std::getenv("MOSAIC_JIT_OPT");
    return o && o[0] == '2';
  }();
  return full;
}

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
  // The runtime the generated code calls, by name (Codegen::thunk).
  llvm::orc::SymbolMap runtime;
  auto define = [&](const char* name, auto* fn) {
    runtime[(*lljit)->mangleAndIntern(name)] = {llvm::orc::ExecutorAddr::fromPtr(fn),
                                               llvm::JITSymbolFlags::Exported | llvm::JITSymbolFlags::Callable};
  };
  define("mosaic_jit_pure", &mosaic_jit_pure);
  define("mosaic_jit_memory", &mosaic_jit_memory);
  define("mosaic_jit_image", &mosaic_jit_image);
  define("mosaic_jit_subgroup", &mosaic_jit_subgroup);
  define("mosaic_jit_emit", &mosaic_jit_emit);
  define("mosaic_jit_atomic64", &mosaic_jit_atomic64);
  define("mosaic_jit_coro_frame", &mosaic_jit_coro_frame);
  if (llvm::Error err = (*lljit)->getMainJITDylib().define(llvm::orc::absoluteSymbols(std::move(runtime)))) {
    e->error = llvm::toString(std::move(err));
    return e;
  }
  e->lljit = std::move(*lljit);
  std::random_device rd;
  e->name_prefix = "mosaic_" + std::to_string((uint64_t(rd()) << 32) | rd()) + "_";
  // The build ID changes with any code of this binary (code generation is in
  // other files than this one); the date only where a binary has no ID.
  e->key_prefix = e->cpu + '|' + e->features + "|LLVM " LLVM_VERSION_STRING "|" __DATE__ " " __TIME__ "|" +
                  build_id() + (full_pipeline() ? "|O2|" : "|");
  return e;
}

Engine& engine() {
  static Engine* e = create_engine();  // lives as long as the process: compiled code may be called until exit
  return *e;
}

class JitCode : public Code {
 public:
  llvm::orc::ResourceTrackerSP tracker;
  std::string name;  // of the program's function
  ~JitCode() override {
    std::lock_guard<std::mutex> lock(engine().mu);
    if (tracker) llvm::consumeError(tracker->remove());
  }
};

// Everything code generation reads, as bytes: equal keys generate equal code.
template <class T> void put(std::string& s, const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
std::string cache_key(const std::string& prefix, const Program& p, uint32_t width) {
  std::string s = prefix;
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

void optimize(Engine& e, llvm::Module& m, bool coroutine) {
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
  if (full_pipeline()) {
    llvm::ModulePassManager mpm = pb.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O2);
    mpm.run(m, mam);
    return;
  }
  auto lean = [] {
    llvm::FunctionPassManager fpm;
    fpm.addPass(llvm::SROAPass(llvm::SROAOptions::ModifyCFG));
    fpm.addPass(llvm::EarlyCSEPass());
    fpm.addPass(llvm::InstCombinePass());
    fpm.addPass(llvm::SimplifyCFGPass());
    fpm.addPass(llvm::EarlyCSEPass());
    fpm.addPass(llvm::InstCombinePass());
    fpm.addPass(llvm::ADCEPass());
    fpm.addPass(llvm::SimplifyCFGPass());
    return fpm;
  };
  if (!coroutine) {
    // A fused routine's shader (Codegen::fused_interface) is inlined first.
    bool inlines = false;
    for (llvm::Function& f : m) inlines |= f.hasFnAttribute(llvm::Attribute::AlwaysInline);
    if (inlines) {
      llvm::ModulePassManager mpm;
      mpm.addPass(llvm::AlwaysInlinerPass());
      mpm.run(m, mam);
    }
    llvm::FunctionPassManager fpm = lean();
    for (llvm::Function& f : m)
      if (!f.isDeclaration()) fpm.run(f, fam);
    return;
  }
  // A coroutine (barriers): promoted to SSA first, so that CoroSplit keeps only
  // the values live across a suspension in its frame, then split into its
  // start and resume functions, which the lean passes clean up again.
  llvm::ModulePassManager mpm;
  mpm.addPass(llvm::CoroEarlyPass());
  mpm.addPass(llvm::createModuleToFunctionPassAdaptor(lean()));
  mpm.addPass(llvm::createModuleToPostOrderCGSCCPassAdaptor(llvm::CoroSplitPass(true)));
  mpm.addPass(llvm::createModuleToFunctionPassAdaptor(lean()));
  mpm.addPass(llvm::CoroCleanupPass());
  mpm.run(m, mam);
}

// MOSAIC_JIT_STATS=1 prints each compile and each link of a cached object to
// stderr; any other value but 0 names a file the lines are appended to (tests
// count them). Read at every compile, so tests can change it.
void stats_line(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void stats_line(const char* fmt, ...) {
  const char* where = std::getenv("MOSAIC_JIT_STATS");
  if (!where || !*where || std::strcmp(where, "0") == 0) return;
  static std::mutex file_mutex;
  std::lock_guard<std::mutex> lock(file_mutex);
  const bool to_stderr = std::strcmp(where, "1") == 0;
  FILE* f = to_stderr ? stderr : std::fopen(where, "a");
  if (!f) return;
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(f, fmt, ap);
  va_end(ap);
  if (!to_stderr) std::fclose(f);
}

// Links `object` and finds `name` (a program's function) in it; false (with
// nothing left linked) when it does not link.
bool link_object(Engine& e, JitCode& code, llvm::StringRef object, std::string& error) {
  code.tracker = e.lljit->getMainJITDylib().createResourceTracker();
  auto buffer = llvm::MemoryBuffer::getMemBufferCopy(object, "mosaic-stage");
  llvm::Error err = e.lljit->addObjectFile(code.tracker, std::move(buffer));
  llvm::Expected<llvm::orc::ExecutorAddr> sym = err ? llvm::Expected<llvm::orc::ExecutorAddr>(std::move(err))
                                                    : e.lljit->lookup(code.name);
  if (!sym) {
    error = llvm::toString(sym.takeError());
    std::lock_guard<std::mutex> lock(e.mu);
    llvm::consumeError(code.tracker->remove());
    code.tracker = nullptr;
    return false;
  }
  code.fn = sym->toPtr<GroupFn>();
  return true;
}

// Links a stored object (Code::object's layout: the object file, its
// function's name, one byte of the name's length).
bool link_stored(Engine& e, JitCode& code, const std::string& stored, std::string& error) {
  error = "truncated";
  if (stored.size() < 2) return false;
  const size_t name_size = uint8_t(stored.back());
  if (name_size + 1 >= stored.size()) return false;
  const size_t object_size = stored.size() - 1 - name_size;
  code.name = stored.substr(object_size, name_size);
  return link_object(e, code, llvm::StringRef(stored.data(), object_size), error);
}

// Code::object's layout of an object file whose function is `name`.
std::string stored_form(std::string obj, const std::string& name) {
  obj += name;
  obj += char(uint8_t(name.size()));
  return obj;
}

// While it lives, its key is being compiled (Engine::compiling).
class CompilingKey {
 public:
  CompilingKey(Engine& e) : e_(e) {}
  ~CompilingKey() {
    if (key_.empty()) return;
    {
      std::lock_guard<std::mutex> lock(e_.mu);
      e_.compiling.erase(key_);
    }
    e_.compiled.notify_all();
  }
  void hold(const std::string& key) { key_ = key; }  // under Engine::mu

 private:
  Engine& e_;
  std::string key_;
};

// The in-memory cache's code for `key` (true, in `out`), after waiting for a
// compile of it in progress; else a fresh function name, with `key` marked
// as being compiled until `compiling` is destroyed.
bool cached(Engine& e, const std::string& key, std::shared_ptr<const Code>& out, std::string& name,
            CompilingKey& compiling) {
  std::unique_lock<std::mutex> lock(e.mu);
  e.compiled.wait(lock, [&] { return !e.compiling.count(key); });
  auto it = e.cache.find(key);
  if (it != e.cache.end())
    if ((out = it->second.lock())) return true;
  e.compiling.insert(key);
  compiling.hold(key);
  name = e.name_prefix + std::to_string(e.next_id++);
  return false;
}

// Makes `code` the cache's entry for `key`, forgetting entries whose code is
// gone (so that the map does not grow forever).
void remember(Engine& e, const std::string& key, const std::shared_ptr<const Code>& code) {
  std::lock_guard<std::mutex> lock(e.mu);
  e.cache[key] = code;
  for (auto it = e.cache.begin(); it != e.cache.end();) it = it->second.expired() ? e.cache.erase(it) : std::next(it);
}

// An empty module with the host's data layout and triple.
std::unique_ptr<llvm::Module> new_module(Engine& e, llvm::LLVMContext& ctx, const std::string& name) {
  auto m = std::make_unique<llvm::Module>(name, ctx);
  m->setDataLayout(e.tm->createDataLayout());
  m->setTargetTriple(e.tm->getTargetTriple().str());
  return m;
}

// Verifies a built module and gives its functions the host CPU's attributes;
// returns the verifier's complaint, or "".
std::string finish_module(Engine& e, llvm::Module& m) {
  std::string broken;
  llvm::raw_string_ostream os(broken);
  if (llvm::verifyModule(m, &os)) return os.str().empty() ? std::string("unknown") : os.str();
  for (llvm::Function& f : m) {
    if (f.isDeclaration()) continue;
    f.addFnAttr("target-cpu", e.cpu);
    f.addFnAttr("target-features", e.features);
    f.addFnAttr(llvm::Attribute::NoUnwind);
  }
  return {};
}

// The object file of an optimised module, from this thread's TargetMachine.
bool emit_object(Engine& e, llvm::Module& m, std::string& out) {
  llvm::TargetMachine* tm = thread_target_machine(e);
  if (!tm) return false;
  llvm::SmallVector<char, 0> buf;
  llvm::raw_svector_ostream os(buf);
  llvm::legacy::PassManager pm;
  llvm::MCContext* mc = nullptr;
  if (tm->addPassesToEmitMC(pm, mc, os)) return false;
  pm.run(m);
  out.assign(buf.data(), buf.size());
  return true;
}

// What a Code says about its program besides the machine code.
void fill_shape(Code& code, const Program& p, uint32_t simd_width) {
  code.width = simd_width;
  for (const Inst& in : p.insts)
    if (in.op == Op::kBuiltin && in.imm < 32) code.builtins_used |= 1u << in.imm;
  code.uses_private = p.private_bytes > 0;
}

}  // namespace

std::shared_ptr<const Code> code_shape(const Program& p, uint32_t simd_width) {
  auto code = std::make_shared<Code>();
  fill_shape(*code, p, simd_width);
  return code;
}

std::string code_key(const Program& p, uint32_t simd_width) {
  Engine& e = engine();
  return cache_key(e.key_prefix, p, simd_width);
}

Status compile(const Program& p, uint32_t simd_width, std::shared_ptr<const Code>& out,
               std::shared_ptr<const std::string> object) {
  out.reset();
  if (simd_width == 0 || simd_width > abi::kMaxSimdWidth)
    return Status::error(StatusCode::kInvalidArgument, "SIMD width must be 1..16");
  if (p.uses_barrier && p.stage != abi::Stage::kCompute)
    return Status::error(StatusCode::kUnsupported, "JIT: workgroup barriers outside compute run on the interpreter");
  Engine& e = engine();
  if (!e.lljit) return Status::error(StatusCode::kUnsupported, "JIT: no LLVM target for this host: " + e.error);
  std::string key = cache_key(e.key_prefix, p, simd_width);
  std::string name;
  CompilingKey compiling(e);
  if (cached(e, key, out, name, compiling)) return Status::ok();
  using clock = std::chrono::steady_clock;
  auto ms = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const auto t0 = clock::now();
  auto code = std::make_shared<JitCode>();
  fill_shape(*code, p, simd_width);
  // A pipeline cache's object, else the disk cache's, links without compiling.
  if (object) {
    std::string error;
    if (link_stored(e, *code, *object, error)) {
      code->object = std::move(object);
      stats_line("mosaic jit: %s W=%u linked from a pipeline cache (%zu bytes) in %.2f ms\n", p.entry_name.c_str(),
                 simd_width, code->object->size(), ms(t0, clock::now()));
      remember(e, key, code);
      out = code;
      return Status::ok();
    }
    stats_line("mosaic jit: %s W=%u: a pipeline cache's object does not link (%s); compiling\n", p.entry_name.c_str(),
               simd_width, error.c_str());
  }
  if (std::string stored; disk_cache_load(key, stored)) {
    std::string error;
    if (link_stored(e, *code, stored, error)) {
      code->object = std::make_shared<const std::string>(std::move(stored));
      stats_line("mosaic jit: %s W=%u linked from the disk cache (%zu bytes) in %.2f ms\n", p.entry_name.c_str(),
                 simd_width, code->object->size(), ms(t0, clock::now()));
      remember(e, key, code);
      out = code;
      return Status::ok();
    }
    stats_line("mosaic jit: %s W=%u: the disk cache's object does not link (%s); compiling\n", p.entry_name.c_str(),
               simd_width, error.c_str());
  }
  auto ctx = std::make_unique<llvm::LLVMContext>();
  auto mod = new_module(e, *ctx, name);
  Codegen cg(p, simd_width, *ctx, *mod);
  if (!cg.build(name)) return Status::error(StatusCode::kUnsupported, "JIT: cannot compile " + cg.error);
  if (std::string broken = finish_module(e, *mod); !broken.empty())
    return Status::error(StatusCode::kUnsupported, "JIT: invalid LLVM IR: " + broken);
  const auto t1 = clock::now();
  optimize(e, *mod, cg.coroutine);
  const auto t2 = clock::now();
  if (const char* dump = std::getenv("MOSAIC_DUMP_LLVM"); dump && dump[0] == '1') mod->print(llvm::errs(), nullptr);
  std::string obj;
  if (name.size() > 255 || !emit_object(e, *mod, obj)) return Status::error(StatusCode::kUnsupported, "JIT: no object file");
  code->name = name;
  std::string error;
  if (!link_object(e, *code, obj, error)) return Status::error(StatusCode::kUnsupported, "JIT: " + error);
  code->object = std::make_shared<const std::string>(stored_form(std::move(obj), name));
  stats_line("mosaic jit: %s W=%u %zu insts: IR %.2f ms, passes %.2f ms, machine code %.2f ms\n", p.entry_name.c_str(),
             simd_width, p.insts.size(), ms(t0, t1), ms(t1, t2), ms(t2, clock::now()));
  disk_cache_store(key, *code->object);
  remember(e, key, code);
  out = code;
  return Status::ok();
}

Status compile_glue(const std::string& key, const std::function<bool(llvm::Module&, const std::string&)>& build,
                    std::shared_ptr<const Code>& out) {
  out.reset();
  Engine& e = engine();
  if (!e.lljit) return Status::error(StatusCode::kUnsupported, "JIT: no LLVM target for this host: " + e.error);
  const std::string full_key = e.key_prefix + "glue|" + key;
  std::string name;
  CompilingKey compiling(e);
  if (cached(e, full_key, out, name, compiling)) return Status::ok();
  using clock = std::chrono::steady_clock;
  auto ms = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const auto t0 = clock::now();
  auto code = std::make_shared<JitCode>();
  if (std::string stored; disk_cache_load(full_key, stored)) {
    std::string error;
    if (link_stored(e, *code, stored, error)) {
      stats_line("mosaic jit: glue %s linked from the disk cache in %.2f ms\n", code->name.c_str(), ms(t0, clock::now()));
      remember(e, full_key, code);
      out = code;
      return Status::ok();
    }
    stats_line("mosaic jit: glue: the disk cache's object does not link (%s); compiling\n", error.c_str());
  }
  auto ctx = std::make_unique<llvm::LLVMContext>();
  auto mod = new_module(e, *ctx, name);
  if (!build(*mod, name)) return Status::error(StatusCode::kUnsupported, "JIT: glue not built");
  if (std::string broken = finish_module(e, *mod); !broken.empty())
    return Status::error(StatusCode::kUnsupported, "JIT: invalid LLVM IR: " + broken);
  optimize(e, *mod, false);
  if (const char* dump = std::getenv("MOSAIC_DUMP_LLVM"); dump && dump[0] == '1') mod->print(llvm::errs(), nullptr);
  std::string obj, error;
  if (!emit_object(e, *mod, obj)) return Status::error(StatusCode::kUnsupported, "JIT: no object file");
  code->name = name;
  if (!link_object(e, *code, obj, error)) return Status::error(StatusCode::kUnsupported, "JIT: " + error);
  stats_line("mosaic jit: glue %s in %.2f ms\n", name.c_str(), ms(t0, clock::now()));
  if (name.size() <= 255) disk_cache_store(full_key, stored_form(std::move(obj), name));
  remember(e, full_key, code);
  out = code;
  return Status::ok();
}

}  // namespace mosaic::jit
