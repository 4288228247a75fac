// Compiler driver: SPIR-V -> validate -> specialise/simplify -> lower -> IR passes.
#include "compiler/compiler.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <spirv/unified1/spirv.hpp11>

#include "compiler/background.h"
#include "compiler/interp.h"
#if MOSAIC_HAVE_JIT
#include "compiler/jit/jit.h"
#endif
#include "compiler/lower.h"
#include "compiler/passes.h"
#include "compiler/spirv_reader.h"

namespace mosaic {

Status Module::create(std::span<const uint32_t> words, std::unique_ptr<Module>& out) {
  out.reset();
  Status st = spirv::validate(words);
  if (!st) return st;
  spirv::SpirvModule m;
  st = spirv::parse(std::vector<uint32_t>(words.begin(), words.end()), m);
  if (!st) return st;
  auto mod = std::make_unique<Module>();
  for (const spirv::Instruction& in : m.insts) {
    if (in.opcode != static_cast<uint16_t>(spv::Op::OpEntryPoint)) continue;
    EntryPointInfo e;
    e.stage = static_cast<abi::Stage>(m.operand(in, 0));
    e.name = m.string_at(in, 2);
    e.supported = e.stage == abi::Stage::kCompute || e.stage == abi::Stage::kVertex || e.stage == abi::Stage::kFragment ||
                  e.stage == abi::Stage::kGeometry || e.stage == abi::Stage::kTessellationControl ||
                  e.stage == abi::Stage::kTessellationEvaluation;
    mod->entry_points_.push_back(e);
  }
  mod->words_ = std::move(m.words);
  out = std::move(mod);
  return Status::ok();
}

namespace {

int run_workgroup_entry(const abi::CompiledStage* stage, const abi::Resources* res, const abi::ComputeWorkgroup* wg) {
  Status st = dispatch_workgroup(*stage->shader, *res, *wg);
  return static_cast<int>(st.code);
}

int run_simd_group_entry(const abi::CompiledStage* stage, const abi::Resources* res, abi::SimdGroup* g) {
  const Shader& sh = *stage->shader;
#if MOSAIC_HAVE_JIT
  if (const jit::Code* code = sh.jit_code(); code && code->width == g->lane_count)
    return static_cast<int>(jit::run_simd_group(*code, sh.program(), *res, *g, sh.options().max_steps).code);
#endif
  interp::Limits lim;
  lim.max_steps = sh.options().max_steps;
  return static_cast<int>(interp::run_simd_group(sh.program(), *res, *g, lim).code);
}

const abi::FusedFragment* fused_fragment_entry(const abi::CompiledStage* stage, const abi::FusedFragmentState* state) {
  return stage->shader->fused_fragment(*state);
}

const abi::FusedVertex* fused_vertex_entry(const abi::CompiledStage* stage, const abi::FusedVertexState* state) {
  return stage->shader->fused_vertex(*state);
}

void prepare_fused_fragment_entry(const abi::CompiledStage* stage, const abi::FusedFragmentState* state) {
  stage->shader->prepare_fused_fragment(*state);
}

void reflect(const ir::Program& p, Reflection& r) {
  r.inputs = p.inputs;
  r.outputs = p.outputs;
  r.builtin_outputs = p.builtin_outputs;
  r.geometry = p.geometry;
  r.tess = p.tess;
  r.reads_point_coord = p.reads_point_coord;
  r.reads_primitive_id = p.reads_primitive_id;
  r.discards = p.discards;
  r.early_fragment_tests = p.early_fragment_tests;
  r.has_side_effects = p.has_side_effects;
  r.entry_point = p.entry_name;
  r.stage = p.stage;
  for (int i = 0; i < 3; ++i) r.local_size[i] = p.local_size[i];
  r.push_constant_size = p.push_constant_bytes;
  r.shared_memory_size = p.shared_bytes;
  r.zero_shared_memory = p.zero_shared;
  r.uses_barrier = p.uses_barrier;
  for (const ir::Binding& b : p.bindings) {
    abi::DescriptorUse u;
    u.set = b.set;
    u.binding = b.binding;
    u.array_size = b.array_size;
    u.kind = b.space == ir::Space::kImage     ? b.image_kind
             : b.space == ir::Space::kUniform ? abi::DescriptorKind::kUniformBuffer
                                              : abi::DescriptorKind::kStorageBuffer;
    u.written = b.written;
    r.descriptors.push_back(u);
  }
}

}  // namespace

// Compiles the program with the JIT when it is the backend; a program the JIT
// refuses stays on the interpreter, which is said under MOSAIC_DEBUG=1.
void Shader::select_backend() const {
  std::lock_guard<std::mutex> lock(jit_mu_);
  if (jit_ready_.load(std::memory_order_relaxed)) return;
  jit_.reset();
#if MOSAIC_HAVE_JIT
  if (jit::enabled()) {
    Status st = jit::compile(program_, options_.simd_width, jit_, std::move(offered_object_));
    offered_object_.reset();
    const char* debug = std::getenv("MOSAIC_DEBUG");
    if (!st && debug && debug[0] == '1')
      std::fprintf(stderr, "mosaic: %s '%s' runs on the interpreter: %s\n",
                   program_.stage == abi::Stage::kCompute ? "compute shader" : "shader", program_.entry_name.c_str(),
                   st.message.c_str());
  }
#endif
  jit_ready_.store(true, std::memory_order_release);
}

std::string Shader::machine_code_key() const {
#if MOSAIC_HAVE_JIT
  if (jit::enabled() && (!program_.uses_barrier || program_.stage == abi::Stage::kCompute))
    return jit::code_key(program_, options_.simd_width);
#endif
  return {};
}

void Shader::offer_machine_code(std::shared_ptr<const std::string> object) const {
  std::lock_guard<std::mutex> lock(jit_mu_);
  if (!jit_ready_.load(std::memory_order_relaxed)) offered_object_ = std::move(object);
}

std::shared_ptr<const std::string> Shader::machine_code() const {
#if MOSAIC_HAVE_JIT
  if (const jit::Code* code = jit_code()) return code->object;
#endif
  return nullptr;
}

#if MOSAIC_HAVE_JIT
namespace {
// A fused routine of a state (its bytes the key) from `cache`, compiled by
// `compile` at the first request; a refusal is kept too (not asked again).
// `jit` (under `jit_mu`) is the shader's code.
template <class Routine, class State, class Compile>
const Routine* cached_routine(std::mutex& mu, std::vector<std::pair<std::string, std::shared_ptr<const Routine>>>& cache,
                              const State& state, const char* what, const std::string& entry_name, std::mutex& jit_mu,
                              const std::shared_ptr<const jit::Code>& jit, Compile&& compile) {
  std::string key(reinterpret_cast<const char*>(&state), sizeof state);
  std::lock_guard<std::mutex> lock(mu);
  for (const auto& [k, r] : cache)
    if (k == key) return r.get();
  constexpr size_t kMaxStates = 64;  // a pipeline's states are few; past that the rasterizer's path runs
  if (cache.size() >= kMaxStates) return nullptr;
  std::shared_ptr<const jit::Code> code;
  {
    std::lock_guard<std::mutex> jit_lock(jit_mu);
    code = jit;
  }
  std::shared_ptr<const Routine> r;
  Status st = compile(std::move(code), r);
  const char* debug = std::getenv("MOSAIC_DEBUG");
  if (!st && debug && debug[0] == '1')
    std::fprintf(stderr, "mosaic: %s '%s' runs without a fused routine: %s\n", what, entry_name.c_str(), st.message.c_str());
  cache.emplace_back(std::move(key), r);
  return r.get();
}
}  // namespace
#endif

// A state's routine: `ready` once built (a refusal too: not asked again).
struct Shader::Fused {
  std::mutex mu;
  std::condition_variable cv;
  bool ready = false;
  std::shared_ptr<const abi::FusedFragment> routine;
};

Shader::~Shader() {
  std::unique_lock<std::mutex> lock(tasks_mu_);
  tasks_cv_.wait(lock, [this] { return tasks_ == 0; });
}

void Shader::end_task() const {
  std::lock_guard<std::mutex> lock(tasks_mu_);
  if (--tasks_ == 0) tasks_cv_.notify_all();
}

// The entry for `state` (created, and `created` set, when there is none);
// nullptr past the limit of states.
std::shared_ptr<Shader::Fused> Shader::fused_entry(const abi::FusedFragmentState& state, bool& created) const {
  std::string key(reinterpret_cast<const char*>(&state), sizeof state);
  std::lock_guard<std::mutex> lock(fused_mu_);
  created = false;
  for (const auto& [k, f] : fused_)
    if (k == key) return f;
  constexpr size_t kMaxStates = 64;  // a pipeline's states are few; past that the rasterizer's path runs
  if (fused_.size() >= kMaxStates) return nullptr;
  created = true;
  return fused_.emplace_back(std::move(key), std::make_shared<Fused>()).second;
}

// Compiles this stage (if not yet) and the routine, and makes `f` ready.
void Shader::build_fused(Fused& f, const abi::FusedFragmentState& state) const {
  std::shared_ptr<const abi::FusedFragment> r;
#if MOSAIC_HAVE_JIT
  if (jit_code()) {
    std::shared_ptr<const jit::Code> code;
    {
      std::lock_guard<std::mutex> jit_lock(jit_mu_);
      code = jit_;
    }
    Status st = jit::compile_fused_fragment(std::move(code), program_, options_.max_steps, state, r);
    const char* debug = std::getenv("MOSAIC_DEBUG");
    if (!st && debug && debug[0] == '1')
      std::fprintf(stderr, "mosaic: fragment shader '%s' runs without a fused routine: %s\n",
                   program_.entry_name.c_str(), st.message.c_str());
  }
#else
  (void)state;
#endif
  std::lock_guard<std::mutex> lock(f.mu);
  f.routine = std::move(r);
  f.ready = true;
  f.cv.notify_all();
}

const abi::FusedFragment* Shader::fused_fragment(const abi::FusedFragmentState& state) const {
#if MOSAIC_HAVE_JIT
  if (program_.stage != abi::Stage::kFragment || !jit::enabled()) return nullptr;
  bool created = false;
  std::shared_ptr<Fused> f = fused_entry(state, created);
  if (!f) return nullptr;
  if (created) build_fused(*f, state);  // not prepared: compiled here
  std::unique_lock<std::mutex> lock(f->mu);
  f->cv.wait(lock, [&] { return f->ready; });
  return f->routine.get();
#else
  (void)state;
  return nullptr;
#endif
}

const abi::FusedVertex* Shader::fused_vertex(const abi::FusedVertexState& state) const {
#if MOSAIC_HAVE_JIT
  if (program_.stage != abi::Stage::kVertex || !jit_code()) return nullptr;
  return cached_routine(fused_mu_, fused_vertex_, state, "vertex shader", program_.entry_name,
                        jit_mu_, jit_,
                        [&](std::shared_ptr<const jit::Code> code, std::shared_ptr<const abi::FusedVertex>& r) {
                          return jit::compile_fused_vertex(std::move(code), program_, options_.max_steps, state, r);
                        });
#else
  (void)state;
  return nullptr;
#endif
}

namespace {
bool background_compiles() {
  const char* b = std::getenv("MOSAIC_JIT_BACKGROUND");
  return !(b && b[0] == '0');
}
}  // namespace

void Shader::prepare_machine_code() const {
#if MOSAIC_HAVE_JIT
  if (!jit::enabled() || !background_compiles() || jit_ready_.load(std::memory_order_acquire)) return;
  {
    std::lock_guard<std::mutex> lock(tasks_mu_);
    ++tasks_;
  }
  run_ahead([this] {
    (void)jit_code();
    end_task();
  });
#endif
}

void Shader::prepare_fused_fragment(const abi::FusedFragmentState& state) const {
#if MOSAIC_HAVE_JIT
  if (program_.stage != abi::Stage::kFragment || !jit::enabled()) return;
  if (!background_compiles()) return;  // compiled at the first quad
  bool created = false;
  std::shared_ptr<Fused> f = fused_entry(state, created);
  if (!f || !created) return;
  {
    std::lock_guard<std::mutex> lock(tasks_mu_);
    tasks_ += 2;
  }
  // The glue, compiled for a stand-in of this stage's code (it reads the
  // code's shape only), lives in the JIT's cache while `glue` holds it: the
  // real routine, built once the stage's code is there, finds it there.
  struct Glue {
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    std::shared_ptr<const abi::FusedFragment> keep;
  };
  auto glue = std::make_shared<Glue>();
  run_in_background([this, glue, state] {
    std::shared_ptr<const abi::FusedFragment> r;
    (void)jit::compile_fused_fragment(jit::code_shape(program_, options_.simd_width), program_, options_.max_steps,
                                      state, r);
    {
      std::lock_guard<std::mutex> lock(glue->mu);
      glue->keep = std::move(r);
      glue->done = true;
      glue->cv.notify_all();
    }
    end_task();
  });
  run_in_background([this, glue, f, state] {
    (void)jit_code();
    {  // queued after the glue's task, so that one has started: waiting cannot block it
      std::unique_lock<std::mutex> lock(glue->mu);
      glue->cv.wait(lock, [&] { return glue->done; });
    }
    build_fused(*f, state);
    glue->keep.reset();
    end_task();
  });
#else
  (void)state;
#endif
}

abi::StageEntry Shader::entry() const {
  abi::StageEntry e;
  e.stage = &stage_;
  e.simd_width = options_.simd_width;
  e.run_workgroup = program_.stage == abi::Stage::kCompute ? &run_workgroup_entry : nullptr;
  e.run_simd_group = program_.stage == abi::Stage::kCompute ? nullptr : &run_simd_group_entry;
  e.fused_fragment = program_.stage == abi::Stage::kFragment ? &fused_fragment_entry : nullptr;
  e.fused_vertex = program_.stage == abi::Stage::kVertex ? &fused_vertex_entry : nullptr;
  e.prepare_fused_fragment = program_.stage == abi::Stage::kFragment ? &prepare_fused_fragment_entry : nullptr;
  return e;
}

Status compile(const Module& module, const CompileOptions& options, std::unique_ptr<Shader>& out) {
  out.reset();
  if (options.simd_width == 0 || options.simd_width > abi::kMaxSimdWidth)
    return Status::error(StatusCode::kInvalidArgument, "SIMD width must be 1..16");
  std::vector<uint32_t> prepared;
  Status st = spirv::prepare(module.words(), options.spec_constants, options.optimize, prepared);
  if (!st) return st;
  spirv::SpirvModule m;
  st = spirv::parse(std::move(prepared), m);
  if (!st) return st;
  auto sh = std::unique_ptr<Shader>(new Shader());
  sh->options_ = options;
  st = lower::lower_entry_point(m, options.entry_point, options.stage, sh->program_);
  if (!st) return st;
  std::string err = ir::verify(sh->program_);
  if (err.empty() && options.optimize) {
    ir::fold_constants(sh->program_);
    ir::eliminate_dead_code(sh->program_);
    err = ir::verify(sh->program_);
  }
  if (!err.empty()) return Status::error(StatusCode::kUnsupported, "internal: IR verification failed: " + err);
  ir::analyze_uniformity(sh->program_);
  ir::mark_unmasked_writes(sh->program_);
  const char* dump_env = std::getenv("MOSAIC_DUMP_IR");
  if (dump_env && dump_env[0] == '1') std::fputs(ir::dump(sh->program_).c_str(), stderr);
  reflect(sh->program_, sh->reflection_);
  out = std::move(sh);
  return Status::ok();
}

Status eliminate_unread_outputs(Shader& producer, const Shader& consumer) {
  {  // a compile started in the background reads the program changed here
    std::unique_lock<std::mutex> lock(producer.tasks_mu_);
    producer.tasks_cv_.wait(lock, [&] { return producer.tasks_ == 0; });
  }
  std::vector<uint8_t> live(abi::kSlotCount, 0);
  for (const ir::InterfaceVar& v : consumer.program_.inputs)
    for (uint32_t k = 0; k < v.slots; ++k)
      if (v.location * 4 + v.component + k < live.size()) live[v.location * 4 + v.component + k] = 1;
  ir::eliminate_unread_outputs(producer.program_, live);
  std::string err = ir::verify(producer.program_);
  if (!err.empty()) return Status::error(StatusCode::kUnsupported, "internal: IR verification failed: " + err);
  ir::analyze_uniformity(producer.program_);
  ir::mark_unmasked_writes(producer.program_);
  producer.reflection_ = Reflection{};
  reflect(producer.program_, producer.reflection_);
  {  // the program changed: code compiled for it before (if any) is stale
    std::lock_guard<std::mutex> lock(producer.jit_mu_);
    producer.jit_.reset();
    producer.offered_object_.reset();
    producer.jit_ready_.store(false, std::memory_order_release);
  }
  {
    std::lock_guard<std::mutex> lock(producer.fused_mu_);
    producer.fused_.clear();
    producer.fused_vertex_.clear();
  }
  return Status::ok();
}

Status dispatch_workgroup(const Shader& shader, const abi::Resources& res, const abi::ComputeWorkgroup& wg) {
  if (shader.program().stage != abi::Stage::kCompute)
    return Status::error(StatusCode::kInvalidArgument, "not a compute shader");
#if MOSAIC_HAVE_JIT
  if (const jit::Code* code = shader.jit_code())
    return jit::run_workgroup(*code, shader.program(), res, wg, shader.options().max_steps);
#endif
  interp::Limits lim;
  lim.max_steps = shader.options().max_steps;
  return interp::run_workgroup(shader.program(), shader.options().simd_width, res, wg, lim);
}

Status dispatch(const Shader& shader, const abi::Resources& res, const uint32_t group_count[3]) {
  std::vector<uint8_t> shared(shader.reflection().shared_memory_size + 4, 0);
  abi::ComputeWorkgroup wg;
  for (int i = 0; i < 3; ++i) wg.num_workgroups[i] = group_count[i];
  wg.shared_memory = shared.data();
  wg.shared_memory_size = static_cast<uint32_t>(shared.size());
  for (uint32_t z = 0; z < group_count[2]; ++z)
    for (uint32_t y = 0; y < group_count[1]; ++y)
      for (uint32_t x = 0; x < group_count[0]; ++x) {
        wg.workgroup_id[0] = x;
        wg.workgroup_id[1] = y;
        wg.workgroup_id[2] = z;
        if (shader.reflection().zero_shared_memory) std::fill(shared.begin(), shared.end(), uint8_t(0));
        Status st = dispatch_workgroup(shader, res, wg);
        if (!st) return st;
      }
  return Status::ok();
}

}  // namespace mosaic
