// pipelineCreationCacheControl: VK_PIPELINE_CREATE_FAIL_ON_PIPELINE_COMPILE_REQUIRED_BIT
// asks for a pipeline only if no compile is needed. Without a pipeline cache
// that holds its machine code, such a pipeline is never created: the result is
// VK_PIPELINE_COMPILE_REQUIRED and its handle VK_NULL_HANDLE.
// EARLY_RETURN_ON_FAILURE stops the batch there, leaving the rest null. Once
// the cache holds the JIT's code for the shader, the pipeline is created
// (with the interpreter as the backend there is no machine code to cache).
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "api/vk_fixture.h"

using mosaic_test::VkTest;

namespace {

std::vector<uint32_t> load_spirv(const char* name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

class PipelineCacheControl : public VkTest {
 protected:
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipelineCache cache_ = VK_NULL_HANDLE;

  PipelineCacheControl() {
    f13_.pipelineCreationCacheControl = VK_TRUE;
    f13_.synchronization2 = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    device_features_chain_ = &f13_;
  }

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    std::vector<uint32_t> code = load_spirv("saxpy");
    ASSERT_FALSE(code.empty());
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4,
                                  code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module_));
    VkDescriptorSetLayoutBinding b[2] = {
        {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 2, b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &set_layout_));
    VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, 8};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &set_layout_, 1,
                                    &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    // An externally synchronized cache (also part of the feature).
    VkPipelineCacheCreateInfo pcci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO, nullptr,
                                   VK_PIPELINE_CACHE_CREATE_EXTERNALLY_SYNCHRONIZED_BIT};
    VK_CHECK(vkCreatePipelineCache(device_, &pcci, nullptr, &cache_));
  }

  void TearDown() override {
    if (device_) {
      vkDestroyPipelineCache(device_, cache_, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
      vkDestroyShaderModule(device_, module_, nullptr);
    }
    VkTest::TearDown();
  }

  VkComputePipelineCreateInfo info(VkPipelineCreateFlags flags) const {
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.flags = flags;
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                module_, "main", nullptr};
    ci.layout = layout_;
    return ci;
  }
};

constexpr VkPipelineCreateFlags kFailOnCompile = VK_PIPELINE_CREATE_FAIL_ON_PIPELINE_COMPILE_REQUIRED_BIT;
constexpr VkPipelineCreateFlags kEarlyReturn = VK_PIPELINE_CREATE_EARLY_RETURN_ON_FAILURE_BIT;

}  // namespace

TEST_F(PipelineCacheControl, CompileRequiredIsReportedAndTheOthersAreCreated) {
  VkComputePipelineCreateInfo ci[3] = {info(0), info(kFailOnCompile), info(0)};
  VkPipeline p[3];
  std::memset(p, 0xab, sizeof(p));  // every entry must be written
  EXPECT_EQ(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 3, ci, nullptr, p), VK_PIPELINE_COMPILE_REQUIRED);
  EXPECT_NE(p[0], VK_NULL_HANDLE);
  EXPECT_EQ(p[1], VK_NULL_HANDLE);
  EXPECT_NE(p[2], VK_NULL_HANDLE);
  for (VkPipeline x : p) vkDestroyPipeline(device_, x, nullptr);
}

TEST_F(PipelineCacheControl, EarlyReturnLeavesTheRestNull) {
  VkComputePipelineCreateInfo ci[3] = {info(0), info(kFailOnCompile | kEarlyReturn), info(0)};
  VkPipeline p[3];
  std::memset(p, 0xab, sizeof(p));
  EXPECT_EQ(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 3, ci, nullptr, p), VK_PIPELINE_COMPILE_REQUIRED);
  EXPECT_NE(p[0], VK_NULL_HANDLE);
  EXPECT_EQ(p[1], VK_NULL_HANDLE);
  EXPECT_EQ(p[2], VK_NULL_HANDLE);
  for (VkPipeline x : p) vkDestroyPipeline(device_, x, nullptr);
}

// Without the flag the same pipeline is compiled and works: the flag, not the
// shader, decides.
TEST_F(PipelineCacheControl, WithoutTheFlagThePipelineIsCompiled) {
  VkComputePipelineCreateInfo ci = info(0);
  VkPipeline p = VK_NULL_HANDLE;
  EXPECT_EQ(vkCreateComputePipelines(device_, cache_, 1, &ci, nullptr, &p), VK_SUCCESS);
  EXPECT_NE(p, VK_NULL_HANDLE);
  vkDestroyPipeline(device_, p, nullptr);
}

// An empty cache does not hold the code: compile required. After a pipeline
// was created with the cache, it does, and the flagged pipeline is created.
TEST_F(PipelineCacheControl, MachineCodeInTheCacheNeedsNoCompile) {
  const char* backend = std::getenv("MOSAIC_BACKEND");
  const bool jit = !(backend && std::string(backend) == "interp");
  VkComputePipelineCreateInfo flagged = info(kFailOnCompile), plain = info(0);
  VkPipeline p = VK_NULL_HANDLE, q = VK_NULL_HANDLE;
  EXPECT_EQ(vkCreateComputePipelines(device_, cache_, 1, &flagged, nullptr, &p), VK_PIPELINE_COMPILE_REQUIRED);
  EXPECT_EQ(p, VK_NULL_HANDLE);
  EXPECT_EQ(vkCreateComputePipelines(device_, cache_, 1, &plain, nullptr, &q), VK_SUCCESS);
  EXPECT_EQ(vkCreateComputePipelines(device_, cache_, 1, &flagged, nullptr, &p),
            jit ? VK_SUCCESS : VK_PIPELINE_COMPILE_REQUIRED);
  EXPECT_EQ(p != VK_NULL_HANDLE, jit);
  vkDestroyPipeline(device_, p, nullptr);
  vkDestroyPipeline(device_, q, nullptr);
}
