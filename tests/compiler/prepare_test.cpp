// spirv::prepare leaves out the spirv-opt passes that cannot change a module
// (pipeline creation time): for every test shader, with and without
// optimisation and with spec constants set, its output must be word for word
// what the whole pass list, run here, makes.
#include <dirent.h>
#include <gtest/gtest.h>

#include <spirv-tools/optimizer.hpp>
#include <string>
#include <unordered_map>

#include "compiler/harness.h"
#include "compiler/spirv_reader.h"

namespace {

std::vector<uint32_t> all_passes(const std::vector<uint32_t>& words,
                                 const std::map<uint32_t, std::vector<uint32_t>>& spec_constants, bool optimize) {
  spvtools::Optimizer opt(SPV_ENV_VULKAN_1_3);
  std::unordered_map<uint32_t, std::vector<uint32_t>> spec(spec_constants.begin(), spec_constants.end());
  opt.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(spec))
      .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
      .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
      .RegisterPass(spvtools::CreateMergeReturnPass())
      .RegisterPass(spvtools::CreateInlineExhaustivePass())
      .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass());
  if (optimize)
    opt.RegisterPass(spvtools::CreateLocalAccessChainConvertPass())
        .RegisterPass(spvtools::CreateAggressiveDCEPass())
        .RegisterPass(spvtools::CreateLocalSingleStoreElimPass())
        .RegisterPass(spvtools::CreateScalarReplacementPass())
        .RegisterPass(spvtools::CreateSSARewritePass())
        .RegisterPass(spvtools::CreateCCPPass())
        .RegisterPass(spvtools::CreateSimplificationPass())
        .RegisterPass(spvtools::CreateDeadBranchElimPass())
        .RegisterPass(spvtools::CreateAggressiveDCEPass())
        .RegisterPass(spvtools::CreateCFGCleanupPass());
  spvtools::OptimizerOptions oopt;
  oopt.set_run_validator(false);
  std::vector<uint32_t> out;
  EXPECT_TRUE(opt.Run(words.data(), words.size(), &out, oopt));
  return out;
}

TEST(Prepare, SameWordsAsEveryPass) {
  std::vector<std::string> names;
  if (DIR* d = opendir(MOSAIC_TEST_SHADER_DIR)) {
    while (dirent* e = readdir(d)) {
      std::string n = e->d_name;
      if (n.size() > 4 && n.substr(n.size() - 4) == ".spv") names.push_back(n.substr(0, n.size() - 4));
    }
    closedir(d);
  }
  ASSERT_GE(names.size(), 30u) << "the test shaders were not found";
  const std::map<uint32_t, std::vector<uint32_t>> none, some{{3, {1}}, {4, {9}}, {6, {4}}};
  int compared = 0;
  for (const std::string& n : names) {
    const std::vector<uint32_t> words = mosaic::test::load_spv(n);
    if (!mosaic::spirv::validate(words)) continue;  // the shaders of error tests
    for (const auto* spec : {&none, &some})
      for (bool optimize : {true, false}) {
        std::vector<uint32_t> out;
        ASSERT_TRUE(mosaic::spirv::prepare(words, *spec, optimize, out)) << n;
        EXPECT_EQ(out, all_passes(words, *spec, optimize))
            << n << (optimize ? "" : " without optimisation") << (spec == &some ? " with spec constants" : "");
        ++compared;
      }
  }
  EXPECT_GE(compared, 4 * 30);
}

}  // namespace
