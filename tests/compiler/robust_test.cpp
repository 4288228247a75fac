// Robustness: truncated, corrupted and random SPIR-V never crash or hang;
// malformed binaries are rejected with an error status.
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

// Creates, compiles and (if that worked) dispatches under a small budget.
// Returns true when some step reported an error.
bool try_everything(const std::vector<uint32_t>& words) {
  std::unique_ptr<Module> mod;
  if (!Module::create(words, mod)) return true;
  for (const EntryPointInfo& e : mod->entry_points()) {
    CompileOptions opt;
    opt.entry_point = e.name;
    opt.stage = e.stage;
    opt.max_steps = 200000;
    std::unique_ptr<Shader> sh;
    if (!compile(*mod, opt, sh)) return true;
    std::vector<uint8_t> mem(4096, 0);
    abi::Descriptor d[4];
    for (auto& x : d) { x.buffer.data = mem.data(); x.buffer.size = mem.size(); }
    abi::DescriptorBinding b[4] = {{&d[0], 1}, {&d[1], 1}, {&d[2], 1}, {&d[3], 1}};
    abi::DescriptorSet set{b, 4};
    abi::Resources res;
    res.sets = &set;
    res.set_count = 1;
    const uint32_t groups[3] = {1, 1, 1};
    if (!dispatch(*sh, res, groups)) return true;
  }
  return false;
}

const char* const kShaders[] = {"arith_int", "control", "memory", "reduce", "phi_loops", "switch_phi", "glsl_std450"};

TEST(Robust, TruncatedModulesAreRejected) {
  for (const char* name : kShaders) {
    std::vector<uint32_t> words = load_spv(name);
    ASSERT_GT(words.size(), 20u) << name;
    for (size_t len = 0; len < words.size(); len += 1 + words.size() / 40) {
      std::vector<uint32_t> cut(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(len));
      EXPECT_TRUE(try_everything(cut)) << name << " truncated to " << len << " words was accepted";
    }
  }
}

TEST(Robust, RandomWordsAreRejected) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint32_t> words(5 + rng() % 200);
    for (auto& w : words) w = rng();
    if (trial & 1) {  // a valid header in front of garbage
      words[0] = 0x07230203u;
      words[1] = 0x00010600u;
      words[2] = 0;
      words[3] = 1000;
      words[4] = 0;
    }
    EXPECT_TRUE(try_everything(words)) << "trial " << trial;
  }
}

TEST(Robust, CorruptedModulesNeverCrash) {
  // Single- and multi-word corruption of valid shaders. Some corruptions still
  // give valid SPIR-V (e.g. a changed constant), so the test asserts that every
  // case finishes (error or bounded run) and that most are rejected.
  std::mt19937 rng(777);
  int rejected = 0, total = 0;
  for (const char* name : kShaders) {
    std::vector<uint32_t> base = load_spv(name);
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<uint32_t> w = base;
      int edits = 1 + static_cast<int>(rng() % 3);
      for (int e = 0; e < edits; ++e) {
        size_t at = 5 + rng() % (w.size() - 5);
        switch (rng() % 3) {
          case 0: w[at] ^= 1u << (rng() % 32); break;
          case 1: w[at] = rng(); break;
          default: w[at] = (w[at] & 0xffff0000u) | (rng() % 400); break;  // another opcode
        }
      }
      rejected += try_everything(w) ? 1 : 0;
      ++total;
    }
  }
  EXPECT_GT(rejected, total / 2) << rejected << " of " << total;
}

TEST(Robust, UnsupportedFeaturesAreErrorsNotCrashes) {
  std::vector<uint32_t> words = load_spv("arith_int");
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(words, mod));
  CompileOptions opt;
  opt.entry_point = "nope";
  std::unique_ptr<Shader> sh;
  EXPECT_EQ(compile(*mod, opt, sh).code, StatusCode::kInvalidArgument);
  opt.entry_point = "main";
  opt.simd_width = 64;
  EXPECT_EQ(compile(*mod, opt, sh).code, StatusCode::kInvalidArgument);
  EXPECT_EQ(sh, nullptr);
}

}  // namespace
}  // namespace mosaic::test
