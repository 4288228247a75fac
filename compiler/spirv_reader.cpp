// SPIR-V reader; see spirv_reader.h.
#include "compiler/spirv_reader.h"

#include <spirv-tools/libspirv.h>

#include <spirv-tools/optimizer.hpp>
#include <spirv/unified1/spirv.hpp11>
#include <unordered_map>

#include "compiler/spirv_tables.h"

namespace mosaic::spirv {

std::string SpirvModule::string_at(const Instruction& in, uint32_t i, uint32_t* next) const {
  std::string s;
  uint32_t n = operand_count(in);
  for (; i < n; ++i) {
    uint32_t w = operand(in, i);
    bool end = false;
    for (int b = 0; b < 4; ++b) {
      char c = static_cast<char>((w >> (8 * b)) & 0xff);
      if (!c) { end = true; break; }
      s.push_back(c);
    }
    if (end) { ++i; break; }
  }
  if (next) *next = i;
  return s;
}

Status validate(std::span<const uint32_t> words) {
  if (words.size() < 5 || words[0] != 0x07230203u)
    return Status::error(StatusCode::kInvalidSpirv, "not a SPIR-V module (bad magic or too short)");
  spv_context ctx = spvContextCreate(SPV_ENV_VULKAN_1_3);
  spv_const_binary_t bin{words.data(), words.size()};
  spv_diagnostic diag = nullptr;
  // Block layouts are checked against the most permissive rules Mosaic
  // implements (scalarBlockLayout, uniformBufferStandardLayout): explicit
  // offsets are followed as given, and whether the application enabled the
  // feature is the validation layer's to check, not the driver's.
  spv_validator_options vopt = spvValidatorOptionsCreate();
  spvValidatorOptionsSetUniformBufferStandardLayout(vopt, true);
  spvValidatorOptionsSetScalarBlockLayout(vopt, true);
  spv_result_t r = spvValidateWithOptions(ctx, vopt, &bin, &diag);
  spvValidatorOptionsDestroy(vopt);
  Status st;
  if (r != SPV_SUCCESS) {
    st = Status::error(StatusCode::kInvalidSpirv,
                       std::string("spirv-val: ") + (diag && diag->error ? diag->error : "validation failed"));
  }
  spvDiagnosticDestroy(diag);
  spvContextDestroy(ctx);
  return st;
}

namespace {

// What decides which of prepare()'s passes can change a module, from one walk
// over its words. Every flag errs towards running the pass.
struct PassNeeds {
  bool spec = true;           // spec constants: the three spec passes
  bool calls = true;          // OpFunctionCall: inlining (which makes variables and chains)
  bool functions = true;      // more than one function: dead-function elimination
  bool chains = true;         // access chains into Function variables: LocalAccessChainConvert
  bool variables = true;      // Function variables, or a MergeReturn that makes some: the store, SROA and SSA passes
};

PassNeeds pass_needs(std::span<const uint32_t> words) {
  PassNeeds n;
  if (words.size() < 5 || words[3] > (1u << 22)) return n;
  std::vector<char> function_var(words[3], 0);  // ids of Function variables and their copies
  bool spec = false, calls = false, chains = false, variables = false, returns_elsewhere = false;
  uint32_t functions = 0, returns = 0;
  size_t pos = 5;
  while (pos < words.size()) {
    const uint32_t count = words[pos] >> 16, op = words[pos] & 0xffffu;
    if (count == 0 || pos + count > words.size()) return n;
    auto id_at = [&](uint32_t i) { return i < count && words[pos + i] < function_var.size() ? words[pos + i] : 0; };
    switch (static_cast<spv::Op>(op)) {
      case spv::Op::OpSpecConstantTrue: case spv::Op::OpSpecConstantFalse: case spv::Op::OpSpecConstant:
      case spv::Op::OpSpecConstantComposite: case spv::Op::OpSpecConstantOp:
        spec = true;
        break;
      case spv::Op::OpFunction: ++functions; returns = 0; break;
      case spv::Op::OpFunctionCall: calls = true; break;
      case spv::Op::OpVariable:
        if (count > 3 && words[pos + 3] == uint32_t(spv::StorageClass::Function)) {
          variables = true;
          function_var[id_at(2)] = 1;
        }
        break;
      case spv::Op::OpCopyObject:
        if (function_var[id_at(3)]) function_var[id_at(2)] = 1;
        break;
      case spv::Op::OpAccessChain: case spv::Op::OpInBoundsAccessChain: case spv::Op::OpPtrAccessChain:
      case spv::Op::OpInBoundsPtrAccessChain:
        if (function_var[id_at(3)]) chains = true;
        break;
      case spv::Op::OpReturn: case spv::Op::OpReturnValue: {
        // MergeReturn leaves a function alone whose one return ends its last block.
        const size_t next = pos + count;
        const bool last = next < words.size() && (words[next] & 0xffffu) == uint32_t(spv::Op::OpFunctionEnd);
        if (++returns > 1 || !last) returns_elsewhere = true;
        break;
      }
      case spv::Op::OpUnreachable: case spv::Op::OpKill: case spv::Op::OpTerminateInvocation:
        returns_elsewhere = true;  // a merge block that returns nowhere: the return may lie in a construct
        break;
      default: break;
    }
    pos += count;
  }
  function_var[0] = 0;
  n.spec = spec;
  n.calls = calls;
  n.functions = functions > 1;
  n.chains = calls || chains;
  n.variables = calls || variables || returns_elsewhere;
  return n;
}

}  // namespace

Status prepare(std::span<const uint32_t> words, const std::map<uint32_t, std::vector<uint32_t>>& spec_constants,
               bool optimize, std::vector<uint32_t>& out) {
  spvtools::Optimizer opt(SPV_ENV_VULKAN_1_3);
  std::string messages;
  opt.SetMessageConsumer([&](spv_message_level_t level, const char*, const spv_position_t&, const char* m) {
    if (level <= SPV_MSG_ERROR) { messages += m; messages += "; "; }
  });
  // The passes that cannot change this module are not run: each would build
  // its analyses of the module only to find nothing (pipeline creation time).
  const PassNeeds needs = pass_needs(words);
  if (needs.spec) {
    std::unordered_map<uint32_t, std::vector<uint32_t>> spec(spec_constants.begin(), spec_constants.end());
    opt.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(spec))
        .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
        .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass());
  }
  opt.RegisterPass(spvtools::CreateMergeReturnPass());
  if (needs.calls) opt.RegisterPass(spvtools::CreateInlineExhaustivePass());
  if (needs.functions) opt.RegisterPass(spvtools::CreateEliminateDeadFunctionsPass());
  if (optimize) {
    // Access chains with constant indices into vectors and structs of local
    // variables (c.y) become whole loads and stores first, and ADCE drops the
    // chains left unused, so that the SSA rewrite keeps such variables in
    // registers (phis in loops) rather than in private memory.
    if (needs.chains) opt.RegisterPass(spvtools::CreateLocalAccessChainConvertPass());
    opt.RegisterPass(spvtools::CreateAggressiveDCEPass());
    if (needs.variables)
      opt.RegisterPass(spvtools::CreateLocalSingleStoreElimPass())
          .RegisterPass(spvtools::CreateScalarReplacementPass())
          .RegisterPass(spvtools::CreateSSARewritePass());
    opt.RegisterPass(spvtools::CreateCCPPass())
        .RegisterPass(spvtools::CreateSimplificationPass())
        .RegisterPass(spvtools::CreateDeadBranchElimPass())
        .RegisterPass(spvtools::CreateAggressiveDCEPass())
        .RegisterPass(spvtools::CreateCFGCleanupPass());
  }
  spvtools::OptimizerOptions oopt;
  oopt.set_run_validator(false);  // validated already, by validate()
  out.clear();
  if (!opt.Run(words.data(), words.size(), &out, oopt))
    return Status::error(StatusCode::kUnsupported, "spirv-opt failed: " + messages);
  return Status::ok();
}

Status parse(std::vector<uint32_t> words, SpirvModule& m) {
  m = SpirvModule{};
  if (words.size() < 5 || words[0] != 0x07230203u)
    return Status::error(StatusCode::kInvalidSpirv, "bad SPIR-V header");
  m.bound = words[3];
  if (m.bound > (1u << 22)) return Status::error(StatusCode::kUnsupported, "id bound too large");
  m.words = std::move(words);
  m.def.assign(m.bound, -1);
  size_t pos = 5;
  while (pos < m.words.size()) {
    uint32_t w = m.words[pos];
    uint32_t count = w >> 16;
    uint32_t opcode = w & 0xffffu;
    if (count == 0 || pos + count > m.words.size())
      return Status::error(StatusCode::kInvalidSpirv, "truncated instruction");
    const spirv_tables::OpcodeInfo* info = opcode_info(opcode);
    if (!info) return Status::error(StatusCode::kInvalidSpirv, "unknown opcode " + std::to_string(opcode));
    Instruction in;
    in.offset = static_cast<uint32_t>(pos);
    in.opcode = static_cast<uint16_t>(opcode);
    in.word_count = static_cast<uint16_t>(count);
    uint32_t next = 1;
    if (info->has_type) {
      if (next >= count) return Status::error(StatusCode::kInvalidSpirv, "missing result type");
      in.result_type = m.words[pos + next++];
    }
    if (info->has_result) {
      if (next >= count) return Status::error(StatusCode::kInvalidSpirv, "missing result id");
      in.result_id = m.words[pos + next];
      if (in.result_id >= m.bound) return Status::error(StatusCode::kInvalidSpirv, "result id out of bound");
      m.def[in.result_id] = static_cast<int32_t>(m.insts.size());
    }
    bool ids_ok = true;
    for_each_id(std::span<const uint32_t>(m.words.data() + pos, count), [&](uint32_t i) {
      if (m.words[pos + i] >= m.bound) ids_ok = false;
    });
    if (!ids_ok) return Status::error(StatusCode::kInvalidSpirv, std::string("id out of bound in ") + info->name);
    m.insts.push_back(in);
    pos += count;
  }
  return Status::ok();
}

}  // namespace mosaic::spirv
