// Public API of the shader compiler (used by icd/ and tests).
//
//   std::unique_ptr<mosaic::Module> mod;
//   Status st = mosaic::Module::create(words, mod);          // vkCreateShaderModule
//   mosaic::CompileOptions opt;  opt.entry_point = "main";   // + spec constants
//   std::unique_ptr<mosaic::Shader> sh;
//   st = mosaic::compile(*mod, opt, sh);                      // vkCreateComputePipelines
//   const mosaic::Reflection& r = sh->reflection();           // layout checks, shared size
//   abi::StageEntry e = sh->entry();                          // what raster/icd call
//   e.run_workgroup(e.stage, &resources, &workgroup);         // per workgroup (vkCmdDispatch)
//   e.run_simd_group(e.stage, &resources, &group);            // vertex/fragment: per SIMD group
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"
#include "compiler/status.h"

namespace mosaic {

struct EntryPointInfo {
  std::string name;
  abi::Stage stage = abi::Stage::kCompute;
  bool supported = false;  // false: Mosaic does not lower this stage
};

// A validated SPIR-V module.
class Module {
 public:
  static Status create(std::span<const uint32_t> words, std::unique_ptr<Module>& out);
  const std::vector<uint32_t>& words() const { return words_; }
  const std::vector<EntryPointInfo>& entry_points() const { return entry_points_; }

 private:
  std::vector<uint32_t> words_;
  std::vector<EntryPointInfo> entry_points_;
};

struct CompileOptions {
  std::string entry_point = "main";
  abi::Stage stage = abi::Stage::kCompute;
  uint32_t simd_width = 8;  // W: 8 or 16 (1..16 accepted)
  bool optimize = true;     // spirv-opt simplification + IR folding/DCE
  std::map<uint32_t, std::vector<uint32_t>> spec_constants;  // SpecId -> value bits
  uint64_t max_steps = uint64_t(1) << 34;                     // interpreter budget per workgroup
};

struct Reflection {
  std::string entry_point;
  abi::Stage stage = abi::Stage::kCompute;
  uint32_t local_size[3] = {1, 1, 1};  // after LocalSizeId / spec constants
  std::vector<abi::DescriptorUse> descriptors;
  uint32_t push_constant_size = 0;
  uint32_t shared_memory_size = 0;
  bool zero_shared_memory = false;  // shared memory must be zero when each workgroup starts
  bool uses_barrier = false;
  // Graphics stages.
  std::vector<ir::InterfaceVar> inputs, outputs;  // Location variables
  uint32_t builtin_outputs = 0;  // ir::Program::builtin_outputs bits
  ir::GeometryInfo geometry;     // geometry stage: input primitive, output strips, limits
  ir::TessInfo tess;             // tessellation stages: the execution modes this stage declares
  bool reads_point_coord = false;
  bool reads_primitive_id = false;  // fragment stage: gl_PrimitiveID
  bool discards = false;
  bool early_fragment_tests = false;
  bool has_side_effects = false;  // stores/atomics to buffers: blocks skipping invocations
};

class Shader;
namespace jit { class Code; }
}  // namespace mosaic

namespace mosaic::abi {
struct CompiledStage {
  const mosaic::Shader* shader;
};
}  // namespace mosaic::abi

namespace mosaic {

class Shader {
 public:
  Shader() = default;
  ~Shader();  // waits for its compiles in the background
  Shader(const Shader&) = delete;  // entry() hands out a pointer to this object
  Shader& operator=(const Shader&) = delete;
  const Reflection& reflection() const { return reflection_; }
  const ir::Program& program() const { return program_; }
  const CompileOptions& options() const { return options_; }
  abi::StageEntry entry() const;
  // The JIT's code for this shader, or nullptr: the interpreter runs it
  // (MOSAIC_BACKEND=interp, a build without LLVM, or a program the JIT refused).
  // Compiled at the first call (the first draw or dispatch, or the background
  // compile prepare_machine_code starts), never in pipeline creation itself:
  // it stays cheap, and a vertex stage that linking changes is compiled once.
  // Thread-safe.
  const jit::Code* jit_code() const {
    if (!jit_ready_.load(std::memory_order_acquire)) select_backend();
    return jit_.get();
  }
  // Pipeline caches (icd/pipeline_cache.h). The key of this stage's machine
  // code: its program, SIMD width, the host CPU and the build ("" when the JIT
  // is not the backend). Thread-safe.
  std::string machine_code_key() const;
  // An object file of machine code for that key, loaded at the first use
  // instead of compiling (ignored if it does not load).
  void offer_machine_code(std::shared_ptr<const std::string> object) const;
  // The object file of this stage's code; compiles it now if needed (nullptr:
  // the interpreter runs it).
  std::shared_ptr<const std::string> machine_code() const;
  // The fused fragment routine for `state` (shader_abi.h), compiled at the
  // first request and kept with the shader; nullptr where the JIT does not run
  // this shader or does not take the state (the rasterizer's own path runs then).
  // Thread-safe.
  const abi::FusedFragment* fused_fragment(const abi::FusedFragmentState& state) const;
  // The fused vertex routine for `state` (shader_abi.h), likewise: nullptr
  // where the JIT does not run this vertex shader or does not take the state
  // (the front end's own fetch and shader call run then). Thread-safe.
  const abi::FusedVertex* fused_vertex(const abi::FusedVertexState& state) const;
  // Starts compiling this stage's machine code and the routine for `state` in
  // the background (compiler/background.h), the routine's glue at the same
  // time as the stage; fused_fragment(state) then waits for them. A draw calls
  // it when its state is known, so that they compile while its vertex stage
  // compiles and runs. Thread-safe.
  void prepare_fused_fragment(const abi::FusedFragmentState& state) const;
  // Starts compiling this stage's machine code in the background
  // (compiler/background.h) where the JIT is its backend and
  // MOSAIC_JIT_BACKGROUND is not 0: vkCreate*Pipelines calls it once the
  // program is final (after linking), so that the first draw or dispatch finds
  // the code made, or waits only for what is left. jit_code() waits for it.
  void prepare_machine_code() const;

 private:
  friend Status compile(const Module&, const CompileOptions&, std::unique_ptr<Shader>&);
  friend Status eliminate_unread_outputs(Shader&, const Shader&);
  void select_backend() const;
  struct Fused;  // a state's fused routine, built or being built
  std::shared_ptr<Fused> fused_entry(const abi::FusedFragmentState& state, bool& created) const;
  void build_fused(Fused& f, const abi::FusedFragmentState& state) const;
  void end_task() const;
  Reflection reflection_;
  ir::Program program_;
  CompileOptions options_;
  mutable std::mutex jit_mu_;
  mutable std::atomic<bool> jit_ready_{false};
  mutable std::shared_ptr<const jit::Code> jit_;
  mutable std::shared_ptr<const std::string> offered_object_;  // from a pipeline cache, until compiled
  mutable std::mutex fused_mu_;
  mutable std::vector<std::pair<std::string, std::shared_ptr<Fused>>> fused_;  // by state bytes
  mutable std::mutex tasks_mu_;
  mutable std::condition_variable tasks_cv_;
  mutable int tasks_ = 0;  // background compiles of this shader not finished
  mutable std::vector<std::pair<std::string, std::shared_ptr<const abi::FusedVertex>>> fused_vertex_;  // by state bytes
  abi::CompiledStage stage_{this};
};

// Specialises, simplifies and lowers one entry point. Never crashes on bad
// input; errors say what was rejected.
Status compile(const Module& module, const CompileOptions& options, std::unique_ptr<Shader>& out);

// Pipeline linking: removes the producer's (vertex) outputs that the consumer
// (fragment) does not read, with the code that only computed them.
Status eliminate_unread_outputs(Shader& producer, const Shader& consumer);

// Runs one compute workgroup with the shader's backend (the ABI entry's body).
Status dispatch_workgroup(const Shader& shader, const abi::Resources& res, const abi::ComputeWorkgroup& wg);

// Convenience for tests and simple callers: every workgroup of a dispatch,
// in order, with shared memory allocated here.
Status dispatch(const Shader& shader, const abi::Resources& res, const uint32_t group_count[3]);

}  // namespace mosaic
