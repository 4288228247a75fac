// texelFetch through the loader with the validation layer on: an array of
// combined image samplers indexed with dynamically uniform values
// (shaderSampledImageArrayDynamicIndexing), and coordinates, levels and layers
// out of range, which must give zero texels (robustImageAccess). Expected
// texels are computed here from how the images were filled.
#include <array>
#include <fstream>
#include <iterator>

#include "api/vk_fixture.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

std::vector<uint32_t> load_spirv(const char* name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

constexpr uint32_t kSize = 4, kLevels = 2, kLayers = 2, kImages = 3;
constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UINT;

// The texel every image holds at (x, y) of a level and layer.
std::array<uint32_t, 4> texel(uint32_t image, uint32_t level, uint32_t layer, uint32_t x, uint32_t y) {
  return {x + 16 * image, y + 16 * level, layer + 100, 7 + image};
}

class ImageFetch : public VkTest {
 protected:
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13_};
  ImageFetch() {
    f2_.features.shaderSampledImageArrayDynamicIndexing = VK_TRUE;
    f13_.robustImageAccess = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    device_features_chain_ = &f2_;
  }
};

}  // namespace

TEST_F(ImageFetch, DynamicallyIndexedArrayAndOutOfRangeTexels) {
  // Images and their contents, uploaded level by level.
  const size_t level_bytes[2] = {kSize * kSize * 4 * kLayers, (kSize / 2) * (kSize / 2) * 4 * kLayers};
  TestBuffer staging = make_buffer(kImages * (level_bytes[0] + level_bytes[1]), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::vector<TestImage> images;
  std::vector<VkImageView> views;
  VkCommandBuffer cb = begin_commands();
  size_t at = 0;
  for (uint32_t d = 0; d < kImages; ++d) {
    images.push_back(make_image_2d(kFormat, kSize, kSize, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                   kLevels, kLayers));
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = images.back().image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, kLevels, 0, kLayers};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
    for (uint32_t level = 0; level < kLevels; ++level) {
      const uint32_t s = kSize >> level;
      VkBufferImageCopy region{at, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, kLayers}, {0, 0, 0}, {s, s, 1}};
      for (uint32_t layer = 0; layer < kLayers; ++layer)
        for (uint32_t y = 0; y < s; ++y)
          for (uint32_t x = 0; x < s; ++x) {
            std::array<uint32_t, 4> t = texel(d, level, layer, x, y);
            for (int c = 0; c < 4; ++c) staging.data[at++] = uint8_t(t[c]);
          }
      vkCmdCopyBufferToImage(cb, staging.buffer, images.back().image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    }
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.newLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = images.back().image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, kLevels, 0, kLayers};
    VkImageView v;
    VK_CHECK(vkCreateImageView(device_, &vci, nullptr, &v));
    views.push_back(v);
  }
  submit_and_wait(cb);

  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler;
  VK_CHECK(vkCreateSampler(device_, &sci, nullptr, &sampler));

  // Pipeline: binding 0 = 3 combined image samplers, binding 1 = output, push = permutation.
  std::vector<uint32_t> code = load_spirv("fetch");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module));
  VkDescriptorSetLayoutBinding bindings[2] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kImages, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 2, bindings};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, 12};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 1, &pcr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline));
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kImages},
                                   {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 2, sizes};
  VkDescriptorPool dpool;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  TestBuffer out = make_buffer(kImages * 64 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(out.data, 0xcd, kImages * 64 * 16);
  VkDescriptorImageInfo ii[kImages];
  for (uint32_t d = 0; d < kImages; ++d) ii[d] = {sampler, views[d], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkDescriptorBufferInfo bi{out.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w[2] = {
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, kImages, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
       ii, nullptr, nullptr},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 1, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &bi,
       nullptr}};
  vkUpdateDescriptorSets(device_, 2, w, 0, nullptr);

  const uint32_t perm[3] = {1, 2, 0};
  cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cb, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(perm), perm);
  vkCmdDispatch(cb, 1, 1, 1);
  submit_and_wait(cb);

  uint32_t in_range = 0, outside = 0;
  for (uint32_t k = 0; k < kImages; ++k)
    for (uint32_t i = 0; i < 64; ++i) {
      const int32_t x = int32_t(i % 8) - 1, y = int32_t(i / 8) - 1, layer = int32_t(i % 3), level = int32_t((i / 3) % 3);
      std::array<uint32_t, 4> want = {0, 0, 0, 0};
      const int32_t s = level < int32_t(kLevels) ? int32_t(kSize >> level) : 0;
      const bool inside = x >= 0 && y >= 0 && x < s && y < s && layer < int32_t(kLayers);
      if (inside) want = texel(perm[k], uint32_t(level), uint32_t(layer), uint32_t(x), uint32_t(y));
      (inside ? in_range : outside)++;
      uint32_t got[4];
      std::memcpy(got, out.data + (k * 64 + i) * 16, 16);
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(got[c], want[c]) << "tex[" << perm[k] << "] at (" << x << "," << y << ") level " << level
                                   << " layer " << layer << " channel " << c;
    }
  EXPECT_GT(in_range, 20u);  // both kinds of fetch are exercised
  EXPECT_GT(outside, 20u);

  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
  vkDestroySampler(device_, sampler, nullptr);
  for (VkImageView v : views) vkDestroyImageView(device_, v, nullptr);
}
