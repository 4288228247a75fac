// MOSAIC_WATCHDOG_MS (icd/watchdog.h): a command buffer that runs longer than
// the limit makes the device lost. An endless compute loop and an endless
// fragment loop must end in VK_ERROR_DEVICE_LOST within a bounded time; after
// that, submits and waits report the loss (spec "Lost Device") and every object
// is still destroyed cleanly (TearDown; ASan checks for leaks). Without the
// watchdog, a long but finite shader runs to the end. CI runs this with both
// backends, so the JIT's and the interpreter's loop polling are both covered.
#include <chrono>
#include <cstdlib>

#include "api/graphics_util.h"

using namespace mosaic_test;

namespace {

constexpr uint32_t kLimitMs = 100;
constexpr uint64_t kTwentySeconds = 20ull * 1000 * 1000 * 1000;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class Watchdog : public GraphicsTest {
 protected:
  // Without the validation layer where the device is lost: its bookkeeping
  // retires a submitted fence only on a successful wait, which never comes.
  Watchdog() { use_validation_ = false; }
  const char* setting_ = "100";  // MOSAIC_WATCHDOG_MS while the device is created; nullptr: unset
  VkShaderModule cmod_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkPipelineLayout cpl_loop_ = VK_NULL_HANDLE;
  VkPipeline cpipe_loop_ = VK_NULL_HANDLE;
  VkDescriptorPool dpool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  TestBuffer data_;
  static constexpr uint32_t kInvocations = 16;

  void SetUp() override {
    if (setting_) setenv("MOSAIC_WATCHDOG_MS", setting_, 1);
    else unsetenv("MOSAIC_WATCHDOG_MS");
    GraphicsTest::SetUp();
    unsetenv("MOSAIC_WATCHDOG_MS");
    if (HasFatalFailure()) return;
    // The graphics pipeline of the targets: the looping fragment shader with a push constant.
    vkDestroyShaderModule(device_, fs_, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    fs_ = module("watchdog_loop.frag");
    VkPushConstantRange frag_range{VK_SHADER_STAGE_FRAGMENT_BIT, 0, 4};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 0, nullptr, 1, &frag_range};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    // The compute pipeline: one storage buffer and a push constant.
    cmod_ = module("watchdog_loop");
    VkDescriptorSetLayoutBinding bind{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &bind};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dci, nullptr, &dsl_));
    VkPushConstantRange comp_range{VK_SHADER_STAGE_COMPUTE_BIT, 0, 4};
    VkPipelineLayoutCreateInfo cplci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_, 1, &comp_range};
    VK_CHECK(vkCreatePipelineLayout(device_, &cplci, nullptr, &cpl_loop_));
    VkComputePipelineCreateInfo cci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, cmod_, "main"};
    cci.layout = cpl_loop_;
    VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cci, nullptr, &cpipe_loop_));
    data_ = make_buffer(4 * (1 + kInvocations), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    std::memset(data_.data, 0, data_.size);
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool_));
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool_, 1, &dsl_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &ai, &set_));
    VkDescriptorBufferInfo bi{data_.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                           nullptr, &bi, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);  // DEVICE_LOST after a loss: must not hang
      vkDestroyPipeline(device_, cpipe_loop_, nullptr);
      vkDestroyPipelineLayout(device_, cpl_loop_, nullptr);
      vkDestroyDescriptorPool(device_, dpool_, nullptr);
      vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
      vkDestroyShaderModule(device_, cmod_, nullptr);
    }
    GraphicsTest::TearDown();
  }

  VkShaderModule module(const char* name) {
    std::vector<uint32_t> code = load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &m));
    return m;
  }

  // Recording command buffers (still open) for expect_lost or submit_and_wait.
  VkCommandBuffer record_compute(uint32_t iterations) {
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, cpipe_loop_);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, cpl_loop_, 0, 1, &set_, 0, nullptr);
    vkCmdPushConstants(cb, cpl_loop_, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &iterations);
    vkCmdDispatch(cb, kInvocations / 8, 1, 1);
    return cb;
  }

  // Draws a 16x16-pixel rectangle with the looping fragment shader.
  VkCommandBuffer record_draw(Target& t, uint32_t iterations) {
    VkCommandBuffer cb = begin_commands();
    prepare(cb, t);
    begin_rendering(cb, t);
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_FRAGMENT_BIT, 0, 4, &iterations);
    draw_rect(cb, {8, 8, 24, 24}, 0.5f);
    vkCmdEndRendering(cb);
    return cb;
  }

  // Ends and submits `cb` with a fence and expects the device to be lost within
  // the 20-second wait; then checks what the spec requires of later calls.
  void expect_lost(VkCommandBuffer cb) {
    ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(cb));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 1, &si, fence));
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkWaitForFences(device_, 1, &fence, VK_TRUE, kTwentySeconds));
    double ms = ms_since(t0);
    EXPECT_GE(ms, double(kLimitMs) * 0.9) << "lost before the limit";
    EXPECT_LT(ms, 15000.0) << "the watchdog took too long";
    std::printf("device lost %.1f ms after the submit (limit %u ms)\n", ms, kLimitMs);
    // The worker is idle soon after: the shader stopped at a loop iteration
    // (the instruction budget alone would take far longer to end it).
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkQueueWaitIdle(queue_));
    EXPECT_LT(ms_since(t0), 2500.0) << "the shader did not stop when the device was lost";
    // Later calls: waits return at once with DEVICE_LOST, submits are refused.
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkDeviceWaitIdle(device_));
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkGetFenceStatus(device_, fence));
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkWaitForFences(device_, 1, &fence, VK_TRUE, kTwentySeconds));
    VK_CHECK(vkResetFences(device_, 1, &fence));
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkQueueSubmit(queue_, 0, nullptr, fence));
    EXPECT_EQ(VK_ERROR_DEVICE_LOST, vkWaitForFences(device_, 1, &fence, VK_TRUE, kTwentySeconds));
    vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, pool_, 1, &cb);
  }
};

class NoWatchdog : public Watchdog {
 protected:
  NoWatchdog() {
    setting_ = nullptr;
    use_validation_ = true;
  }
};

class GenerousWatchdog : public Watchdog {
 protected:
  GenerousWatchdog() {
    setting_ = "5000";
    use_validation_ = true;
  }
};

}  // namespace

TEST_F(Watchdog, EndlessComputeLoopLosesTheDevice) { expect_lost(record_compute(0)); }

TEST_F(Watchdog, EndlessFragmentLoopLosesTheDevice) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  expect_lost(record_draw(t, 0));
}

// Work that ends within the limit (5 s here, so that the first dispatch's JIT
// compile on a loaded machine fits too) is untouched by the watchdog.
TEST_F(GenerousWatchdog, FiniteWorkWithinTheLimitCompletes) {
  VkCommandBuffer cb = record_compute(1000);
  submit_and_wait(cb);
  for (uint32_t i = 0; i < kInvocations; ++i) EXPECT_EQ(reinterpret_cast<uint32_t*>(data_.data)[1 + i], 1000u) << i;
  EXPECT_EQ(VK_SUCCESS, vkDeviceWaitIdle(device_));
}

// Without the setting there is no watchdog: a shader far longer than the
// limit above runs to its end. The loop count doubles until one submission
// has taken at least 5 x kLimitMs, and every result is checked.
TEST_F(NoWatchdog, LongFiniteShadersAreNotStopped) {
  double ms = 0;
  for (uint32_t n = 1u << 16; ms < 5.0 * kLimitMs; n *= 2) {
    ASSERT_LT(n, 1u << 31) << "the shader never took long enough";
    auto t0 = std::chrono::steady_clock::now();
    submit_and_wait(record_compute(n));
    ms = ms_since(t0);
    for (uint32_t i = 0; i < kInvocations; ++i)
      ASSERT_EQ(reinterpret_cast<uint32_t*>(data_.data)[1 + i], n) << "invocation " << i << ", " << n << " iterations";
  }
  std::printf("a %.0f ms compute shader ran to its end\n", ms);
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  VkCommandBuffer cb = record_draw(t, 1u << 12);
  submit_and_wait(cb);
  std::vector<uint8_t> red = read_red(t);
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      bool inside = x >= 8 && x < 24 && y >= 8 && y < 24;
      ASSERT_EQ(red[y * kSize + x], inside ? 255 : 0) << "pixel " << x << ", " << y;
    }
  EXPECT_EQ(VK_SUCCESS, vkDeviceWaitIdle(device_));
}
