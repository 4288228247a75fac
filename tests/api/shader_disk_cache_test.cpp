// The JIT's on-disk shader cache through the loader (compiler/jit/jit_disk_cache.h):
// a draw compiles its vertex and fragment stages and its fused fragment routine
// and stores them; after the pipelines (and with them the code) are destroyed,
// new pipelines of the same shaders link all three from the disk cache
// (MOSAIC_JIT_STATS names a file here: one line per compile and per link) and
// draw the same pixels, checked against the rectangle the test drew. A draw
// whose primitives are all culled starts its fragment stage's compile in the
// background too (Shader::prepare_fused_fragment); destroying the pipeline
// waits for it. With MOSAIC_BACKEND=interp nothing is compiled and nothing is stored.
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "api/graphics_util.h"

using namespace mosaic_test;

namespace {

bool jit_backend() {
  const char* b = std::getenv("MOSAIC_BACKEND");
  return !(b && std::string(b) == "interp");
}

struct Counts {
  int compiles = 0, disk_links = 0, glue_compiles = 0, glue_disk_links = 0;
};

class ShaderDiskCache : public GraphicsTest {
 protected:
  std::string dir_, stats_;

  void SetUp() override {
    const std::string base = ::testing::TempDir() + "mosaic_shader_disk_cache_" + std::to_string(getpid());
    dir_ = base + "_dir";
    stats_ = base + "_stats.txt";
    remove_dir();
    std::remove(stats_.c_str());
    setenv("MOSAIC_SHADER_CACHE_DIR", dir_.c_str(), 1);
    unsetenv("MOSAIC_SHADER_CACHE_DISABLE");  // ctest turns it off for the other tests
    setenv("MOSAIC_JIT_STATS", stats_.c_str(), 1);
    GraphicsTest::SetUp();
  }
  void TearDown() override {
    GraphicsTest::TearDown();
    unsetenv("MOSAIC_JIT_STATS");
    unsetenv("MOSAIC_SHADER_CACHE_DIR");
    setenv("MOSAIC_SHADER_CACHE_DISABLE", "1", 1);
    remove_dir();
    std::remove(stats_.c_str());
  }
  size_t remove_dir(bool remove = true) {
    size_t n = 0;
    if (DIR* d = opendir(dir_.c_str())) {
      while (dirent* e = readdir(d))
        if (e->d_name[0] != '.') {
          ++n;
          if (remove) std::remove((dir_ + "/" + e->d_name).c_str());
        }
      closedir(d);
    }
    if (remove) rmdir(dir_.c_str());
    return n;
  }

  Counts take_counts() {
    Counts c;
    std::ifstream f(stats_);
    for (std::string line; std::getline(f, line);) {
      const bool disk = line.find("linked from the disk cache") != std::string::npos;
      const bool glue = line.rfind("mosaic jit: glue ", 0) == 0;
      c.compiles += line.find(" insts: IR ") != std::string::npos;
      c.disk_links += disk && !glue;
      c.glue_compiles += glue && !disk && line.find("does not link") == std::string::npos;
      c.glue_disk_links += disk && glue;
    }
    f.close();
    std::remove(stats_.c_str());
    return c;
  }

  // Draws one rectangle and checks that exactly its pixels are red.
  void draw_and_check(Target& t, const PixelRect& r = {5, 9, 41, 60}) {
    VkCommandBuffer cb = begin_commands();
    prepare(cb, t);
    begin_rendering(cb, t);
    draw_rect(cb, r, 0.5f);
    vkCmdEndRendering(cb);
    submit_and_wait(cb);
    const std::vector<uint8_t> red = read_red(t);
    int wrong = 0;
    for (int y = 0; y < int(kSize); ++y)
      for (int x = 0; x < int(kSize); ++x) {
        const bool in = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
        wrong += red[size_t(y) * kSize + size_t(x)] != (in ? 255 : 0);
      }
    EXPECT_EQ(wrong, 0) << "pixels that differ from the rectangle";
  }
};

TEST_F(ShaderDiskCache, NewPipelinesLinkStagesAndFusedRoutineFromDisk) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  draw_and_check(t);
  const Counts first = take_counts();
  if (!jit_backend()) {
    EXPECT_EQ(first.compiles + first.glue_compiles, 0);
    EXPECT_EQ(remove_dir(false), 0u) << "the interpreter stored machine code";
    return;
  }
  EXPECT_EQ(first.compiles, 2) << "the vertex and the fragment stage";
  EXPECT_EQ(first.glue_compiles, 2) << "the fused fragment and vertex routines";
  EXPECT_EQ(first.disk_links + first.glue_disk_links, 0);
  EXPECT_EQ(remove_dir(false), 4u) << "entries stored";
  vkDeviceWaitIdle(device_);
  vkDestroyPipeline(device_, t.pipeline, nullptr);
  vkDestroyPipeline(device_, t.depth_only, nullptr);
  t.pipeline = make_pipeline(VK_SAMPLE_COUNT_1_BIT, 0xf);
  t.depth_only = make_pipeline(VK_SAMPLE_COUNT_1_BIT, 0);
  draw_and_check(t);
  const Counts second = take_counts();
  EXPECT_EQ(second.compiles + second.glue_compiles, 0);
  EXPECT_EQ(second.disk_links, 2);
  EXPECT_EQ(second.glue_disk_links, 2);
}

TEST_F(ShaderDiskCache, CulledDrawsFragmentStageCompilesInTheBackground) {
  setenv("MOSAIC_SHADER_CACHE_DISABLE", "1", 1);  // compiles only
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  draw_and_check(t, {-40, -40, -8, -8});  // wholly outside the viewport: no pixel drawn
  vkDeviceWaitIdle(device_);
  vkDestroyPipeline(device_, t.pipeline, nullptr);  // waits for the background compiles
  t.pipeline = VK_NULL_HANDLE;
  const Counts c = take_counts();
  if (!jit_backend()) {
    EXPECT_EQ(c.compiles + c.glue_compiles, 0);
    return;
  }
  EXPECT_EQ(c.compiles, 2) << "the vertex stage, and the fragment stage in the background";
  EXPECT_EQ(c.glue_compiles, 2) << "the fused vertex routine, and the fragment one in the background";
  EXPECT_EQ(c.disk_links + c.glue_disk_links, 0);
  EXPECT_EQ(remove_dir(false), 0u) << "the disabled cache stored entries";
}

// vkCreateGraphicsPipelines starts its stages' compiles ahead of the first
// draw (Shader::prepare_machine_code): with no draw at all, destroying the
// pipelines waits for them, and the two pipelines' equal stages compile once.
TEST_F(ShaderDiskCache, PipelineCreationCompilesItsStagesAhead) {
  setenv("MOSAIC_SHADER_CACHE_DISABLE", "1", 1);  // compiles only
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);  // two pipelines of the same shaders
  vkDestroyPipeline(device_, t.pipeline, nullptr);  // waits for the compiles
  vkDestroyPipeline(device_, t.depth_only, nullptr);
  t.pipeline = t.depth_only = VK_NULL_HANDLE;
  const Counts c = take_counts();
  if (!jit_backend()) {
    EXPECT_EQ(c.compiles + c.glue_compiles, 0);
    return;
  }
  EXPECT_EQ(c.compiles, 2) << "the vertex and the fragment stage, once for both pipelines";
  EXPECT_EQ(c.glue_compiles, 0) << "the fused routines wait for a draw's state";
}

// MOSAIC_JIT_BACKGROUND=0: nothing compiles before the first draw, and the
// draw's pixels are the rectangle either way.
TEST_F(ShaderDiskCache, NoCompilesAheadWithoutBackground) {
  setenv("MOSAIC_SHADER_CACHE_DISABLE", "1", 1);
  setenv("MOSAIC_JIT_BACKGROUND", "0", 1);
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const Counts before = take_counts();
  EXPECT_EQ(before.compiles + before.glue_compiles, 0);
  draw_and_check(t);
  vkDeviceWaitIdle(device_);
  const Counts after = take_counts();
  unsetenv("MOSAIC_JIT_BACKGROUND");
  if (jit_backend()) {
    EXPECT_EQ(after.compiles, 2) << "the vertex and the fragment stage, at the draw";
  }
  Target& ahead = make_target(VK_SAMPLE_COUNT_1_BIT);
  draw_and_check(ahead);  // right after creation, the compiles in flight
}

}  // namespace
