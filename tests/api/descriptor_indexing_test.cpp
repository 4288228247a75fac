// Descriptor indexing (Vulkan 1.2) through the loader with the validation
// layer on: a bindless compute kernel whose 16 invocations each pick their own
// uniform buffer, sampled image and storage buffer (non-uniform indices, so
// the lanes of one SIMD group name different descriptors), from a runtime
// array allocated with a variable descriptor count and a partially bound image
// array; the array descriptors are written after the set was bound in the
// recorded command buffer (update-after-bind). Expected values are computed
// here from the buffer and image contents. Also layouts over
// maxPerSetDescriptors and variable counts over a binding's count (bad input).
#include <vector>

#include "api/graphics_util.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

constexpr uint32_t kInvocations = 16, kUbos = 4, kTexSlots = 6, kTexs = 4, kSsboMax = 8, kSsbos = 5;
constexpr uint32_t kSsboWords = 32;

class DescriptorIndexing : public VkTest {
 protected:
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES, &f12_};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13_};
  std::vector<VkImageView> views_;

  DescriptorIndexing() {
    f2_.features.shaderUniformBufferArrayDynamicIndexing = VK_TRUE;
    f2_.features.shaderSampledImageArrayDynamicIndexing = VK_TRUE;
    f2_.features.shaderStorageBufferArrayDynamicIndexing = VK_TRUE;
    f12_.shaderUniformBufferArrayNonUniformIndexing = VK_TRUE;
    f12_.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
    f12_.shaderStorageBufferArrayNonUniformIndexing = VK_TRUE;
    f12_.descriptorBindingUniformBufferUpdateAfterBind = VK_TRUE;
    f12_.descriptorBindingSampledImageUpdateAfterBind = VK_TRUE;
    f12_.descriptorBindingStorageBufferUpdateAfterBind = VK_TRUE;
    f12_.descriptorBindingPartiallyBound = VK_TRUE;
    f12_.descriptorBindingVariableDescriptorCount = VK_TRUE;
    f12_.runtimeDescriptorArray = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
    }
    VkTest::TearDown();
  }

  // A 1x1 RGBA8_UINT sampled image in GENERAL layout holding `texel`, and its view.
  VkImageView texel_image(uint32_t texel) {
    TestImage img = upload_image_2d(VK_FORMAT_R8G8B8A8_UINT, 1, 1, VK_IMAGE_USAGE_SAMPLED_BIT, &texel, 4);
    VkImageViewCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    ci.image = img.image;
    ci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    ci.format = VK_FORMAT_R8G8B8A8_UINT;
    ci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &ci, nullptr, &v));
    views_.push_back(v);
    return v;
  }
};

}  // namespace

TEST_F(DescriptorIndexing, VariableCountSupportIsReported) {
  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1000, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorBindingFlags flag = VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT;
  VkDescriptorSetLayoutBindingFlagsCreateInfo fci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO,
                                                  nullptr, 1, &flag};
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, &fci, 0, 1, &b};
  VkDescriptorSetVariableDescriptorCountLayoutSupport v{
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_LAYOUT_SUPPORT};
  VkDescriptorSetLayoutSupport s{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_SUPPORT, &v};
  vkGetDescriptorSetLayoutSupport(device_, &ci, &s);
  EXPECT_TRUE(s.supported);
  VkPhysicalDeviceVulkan11Properties p11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p11};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_EQ(v.maxVariableDescriptorCount, p11.maxPerSetDescriptors);
}

TEST_F(DescriptorIndexing, NonUniformIndicesIntoVariableAndPartiallyBoundArraysUpdatedAfterBind) {
  // Layout: 0 output, 1 uniform buffers[4], 2 sampled images[6] (partially
  // bound), 3 storage buffers[variable, up to 8].
  const VkDescriptorType types[4] = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                     VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  const uint32_t counts[4] = {1, kUbos, kTexSlots, kSsboMax};
  VkDescriptorSetLayoutBinding b[4];
  VkDescriptorPoolSize sizes[4];
  for (uint32_t i = 0; i < 4; ++i) {
    b[i] = {i, types[i], counts[i], VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    sizes[i] = {types[i], counts[i]};
  }
  const VkDescriptorBindingFlags uab = VK_DESCRIPTOR_BINDING_UPDATE_AFTER_BIND_BIT;
  VkDescriptorBindingFlags flags[4] = {0, uab, uab | VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT,
                                       uab | VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT};
  VkDescriptorSetLayoutBindingFlagsCreateInfo fci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO,
                                                  nullptr, 4, flags};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, &fci,
                                        VK_DESCRIPTOR_SET_LAYOUT_CREATE_UPDATE_AFTER_BIND_POOL_BIT, 4, b};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  std::vector<uint32_t> code = mosaic_test::load_spirv("bindless");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module));
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline));
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr,
                                  VK_DESCRIPTOR_POOL_CREATE_UPDATE_AFTER_BIND_BIT, 1, 4, sizes};
  VkDescriptorPool dpool;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool));
  const uint32_t variable = kSsbos;
  VkDescriptorSetVariableDescriptorCountAllocateInfo vai{
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO, nullptr, 1, &variable};
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, &vai, dpool, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));

  TestBuffer o = make_buffer(kInvocations * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::vector<TestBuffer> ubos, ssbos;
  for (uint32_t k = 0; k < kUbos; ++k) {
    ubos.push_back(make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT));
    uint32_t v = 700 + k;
    std::memcpy(ubos.back().data, &v, 4);
  }
  for (uint32_t k = 0; k < kSsbos; ++k) {
    ssbos.push_back(make_buffer(kSsboWords * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT));
    for (uint32_t j = 0; j < kSsboWords; ++j) {
      uint32_t v = 1000 * k + j;
      std::memcpy(ssbos.back().data + j * 4, &v, 4);
    }
  }
  std::vector<VkImageView> texs;
  for (uint32_t k = 0; k < kTexs; ++k) texs.push_back(texel_image(50 + 3 * k));
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  VkSampler sampler;
  VK_CHECK(vkCreateSampler(device_, &sci, nullptr, &sampler));

  VkDescriptorBufferInfo ob{o.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet wo{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1, types[0], nullptr, &ob, nullptr};
  vkUpdateDescriptorSets(device_, 1, &wo, 0, nullptr);
  VkCommandBuffer cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cb, 1, 1, 1);
  // Update-after-bind: the arrays get their descriptors only now, after the
  // set was bound and the dispatch recorded; the dispatch must see them.
  std::vector<VkDescriptorBufferInfo> ub, sb;
  for (const TestBuffer& u : ubos) ub.push_back({u.buffer, 0, VK_WHOLE_SIZE});
  for (const TestBuffer& s : ssbos) sb.push_back({s.buffer, 0, VK_WHOLE_SIZE});
  std::vector<VkDescriptorImageInfo> ti;
  for (VkImageView v : texs) ti.push_back({sampler, v, VK_IMAGE_LAYOUT_GENERAL});
  VkWriteDescriptorSet w[3] = {
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 1, 0, kUbos, types[1], nullptr, ub.data(), nullptr},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 2, 0, kTexs, types[2], ti.data(), nullptr, nullptr},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 3, 0, kSsbos, types[3], nullptr, sb.data(), nullptr}};
  vkUpdateDescriptorSets(device_, 3, w, 0, nullptr);
  submit_and_wait(cb);

  auto word = [](const TestBuffer& buf, uint32_t i) {
    uint32_t v;
    std::memcpy(&v, buf.data + i * 4, 4);
    return v;
  };
  for (uint32_t i = 0; i < kInvocations; ++i) {
    const uint32_t bi = (i * 7) % kSsbos, t = (i * 3 + 1) % kTexs;
    EXPECT_EQ(word(o, i * 4 + 0), 1000 * bi + i) << i;
    EXPECT_EQ(word(o, i * 4 + 1), 700 + t) << i;
    EXPECT_EQ(word(o, i * 4 + 2), 50 + 3 * t) << i;
    EXPECT_EQ(word(o, i * 4 + 3), kSsboWords) << i;
    EXPECT_EQ(word(ssbos[bi], 16 + i), i * 10 + bi) << i;
  }
  // Words 16.. of each storage buffer: written only by the invocations that chose it.
  for (uint32_t k = 0; k < kSsbos; ++k)
    for (uint32_t i = 0; i < kInvocations; ++i) {
      if ((i * 7) % kSsbos == k) continue;
      EXPECT_EQ(word(ssbos[k], 16 + i), 1000 * k + 16 + i) << k << " " << i;
    }

  vkDestroySampler(device_, sampler, nullptr);
  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
}

namespace {

// Invalid and over-limit input, without the validation layer (it would stop
// the calls before they reach Mosaic).
class DescriptorIndexingBadInput : public VkTest {
 protected:
  DescriptorIndexingBadInput() { use_validation_ = false; }
  uint32_t max_per_set() {
    VkPhysicalDeviceVulkan11Properties p11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p11};
    vkGetPhysicalDeviceProperties2(physical_, &p2);
    return p11.maxPerSetDescriptors;
  }
};

}  // namespace

// maxPerSetDescriptors holds over all bindings: one more is unsupported, and
// counts whose sum passes 2^32 are too (no wrap-around); creating such a
// layout fails with a VkResult. A variable-count binding may have what the
// other bindings leave.
TEST_F(DescriptorIndexingBadInput, DescriptorCountsOverTheLimit) {
  const uint32_t max = max_per_set();
  ASSERT_GE(max, 1024u);
  VkDescriptorSetLayoutBinding b[2] = {
      {0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, max - 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 2, b};
  VkDescriptorSetLayoutSupport s{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_SUPPORT};
  vkGetDescriptorSetLayoutSupport(device_, &ci, &s);
  EXPECT_TRUE(s.supported);  // exactly max
  b[1].descriptorCount = 2;
  vkGetDescriptorSetLayoutSupport(device_, &ci, &s);
  EXPECT_FALSE(s.supported);
  VkDescriptorSetLayout dsl = VK_NULL_HANDLE;
  b[0].descriptorCount = 0x80000000u;
  b[1].descriptorCount = 0x80000000u;  // the sum is 2^32: 0 in 32 bits
  vkGetDescriptorSetLayoutSupport(device_, &ci, &s);
  EXPECT_FALSE(s.supported);
  EXPECT_EQ(VK_ERROR_OUT_OF_HOST_MEMORY, vkCreateDescriptorSetLayout(device_, &ci, nullptr, &dsl));
  b[0].descriptorCount = UINT32_MAX;
  b[1].descriptorCount = 1;
  EXPECT_EQ(VK_ERROR_OUT_OF_HOST_MEMORY, vkCreateDescriptorSetLayout(device_, &ci, nullptr, &dsl));

  b[0].descriptorCount = 1000;
  b[1].descriptorCount = 2000;
  const VkDescriptorBindingFlags flags[2] = {0, VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT};
  VkDescriptorSetLayoutBindingFlagsCreateInfo fci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO,
                                                  nullptr, 2, flags};
  ci.pNext = &fci;
  VkDescriptorSetVariableDescriptorCountLayoutSupport v{
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_LAYOUT_SUPPORT};
  s.pNext = &v;
  vkGetDescriptorSetLayoutSupport(device_, &ci, &s);
  EXPECT_TRUE(s.supported);
  EXPECT_EQ(v.maxVariableDescriptorCount, max - 1000);
  b[1].descriptorCount = max;  // requested over what is left
  vkGetDescriptorSetLayoutSupport(device_, &ci, &s);
  EXPECT_FALSE(s.supported);
  EXPECT_EQ(v.maxVariableDescriptorCount, 0u);
}

// A variable count larger than the binding's descriptorCount (invalid) gives
// the binding its full count, never more: its last element can be written and
// copied, and the set is freed cleanly (ASan checks the bounds).
TEST_F(DescriptorIndexingBadInput, VariableCountOverTheBindingsCount) {
  VkDescriptorSetLayoutBinding b[2] = {
      {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 4, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  const VkDescriptorBindingFlags flags[2] = {0, VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT |
                                                    VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT};
  VkDescriptorSetLayoutBindingFlagsCreateInfo fci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO,
                                                  nullptr, 2, flags};
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, &fci, 0, 2, b};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &ci, nullptr, &dsl));
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}, {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 8}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr,
                                  VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT, 2, 2, sizes};
  VkDescriptorPool dp;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dp));
  const uint32_t counts[2] = {1000000, UINT32_MAX};
  VkDescriptorSetLayout layouts[2] = {dsl, dsl};
  VkDescriptorSetVariableDescriptorCountAllocateInfo vai{
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO, nullptr, 2, counts};
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, &vai, dp, 2, layouts};
  VkDescriptorSet sets[2];
  ASSERT_EQ(VK_SUCCESS, vkAllocateDescriptorSets(device_, &dsai, sets));
  TestBuffer tb = make_buffer(64, VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT);
  VkBufferViewCreateInfo bvci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO, nullptr, 0, tb.buffer, VK_FORMAT_R32_UINT, 0,
                              VK_WHOLE_SIZE};
  VkBufferView view;
  VK_CHECK(vkCreateBufferView(device_, &bvci, nullptr, &view));
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, sets[0], 1, 3, 1,
                         VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, nullptr, nullptr, &view};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  VkCopyDescriptorSet c{VK_STRUCTURE_TYPE_COPY_DESCRIPTOR_SET, nullptr, sets[0], 1, 0, sets[1], 1, 0, 4};
  vkUpdateDescriptorSets(device_, 0, nullptr, 1, &c);
  EXPECT_EQ(VK_SUCCESS, vkFreeDescriptorSets(device_, dp, 2, sets));
  vkDestroyBufferView(device_, view, nullptr);
  vkDestroyDescriptorPool(device_, dp, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
}
