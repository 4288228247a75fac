// inlineUniformBlock: VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK bindings hold
// their bytes in the descriptor set. Written in parts (byte offsets) with
// VkWriteDescriptorSetInlineUniformBlock, copied between sets, and written
// through an update template; a compute shader reads them as uniform blocks.
#include <fstream>
#include <iterator>

#include "api/vk_fixture.h"

using mosaic_test::TestBuffer;
using mosaic_test::VkTest;

namespace {

std::vector<uint32_t> load_spirv(const char* name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

class InlineUniformBlock : public VkTest {
 protected:
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  InlineUniformBlock() {
    f13_.inlineUniformBlock = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    device_features_chain_ = &f13_;
  }
};

void write_inline(VkDevice dev, VkDescriptorSet set, uint32_t binding, uint32_t offset, const std::vector<uint32_t>& v) {
  VkWriteDescriptorSetInlineUniformBlock data{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_INLINE_UNIFORM_BLOCK, nullptr,
                                              uint32_t(v.size() * 4), v.data()};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, &data, set, binding, offset, uint32_t(v.size() * 4),
                         VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, nullptr, nullptr, nullptr};
  vkUpdateDescriptorSets(dev, 1, &w, 0, nullptr);
}

}  // namespace

TEST_F(InlineUniformBlock, WritesCopiesAndTemplates) {
  VkPhysicalDeviceVulkan13Properties p13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p13};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  ASSERT_GE(p13.maxInlineUniformBlockSize, 32u);

  std::vector<uint32_t> code = load_spirv("inline_block");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module));
  VkDescriptorSetLayoutBinding b[3] = {
      {0, VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, 32, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, 16, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 3, b};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline));

  VkDescriptorPoolInlineUniformBlockCreateInfo inline_pool{
      VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_INLINE_UNIFORM_BLOCK_CREATE_INFO, nullptr, 4};
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, 96}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, &inline_pool, 0, 2, 2, sizes};
  VkDescriptorPool dpool;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool));
  VkDescriptorSetLayout layouts[2] = {dsl, dsl};
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool, 2, layouts};
  VkDescriptorSet sets[2];
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, sets));
  TestBuffer out = make_buffer(48, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorBufferInfo bi{out.buffer, 0, VK_WHOLE_SIZE};
  for (VkDescriptorSet s : sets) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, s, 2, 0, 1,
                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &bi, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }

  auto run = [&](VkDescriptorSet s) {
    std::memset(out.data, 0, 48);
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &s, 0, nullptr);
    vkCmdDispatch(cb, 1, 1, 1);
    submit_and_wait(cb);
    std::vector<uint32_t> got(12);
    std::memcpy(got.data(), out.data, 48);
    return got;
  };

  // Set 0: block A in two parts, block B whole.
  write_inline(device_, sets[0], 0, 0, {1, 2, 3, 4});
  write_inline(device_, sets[0], 0, 16, {5, 6, 7, 8});
  write_inline(device_, sets[0], 1, 0, {9, 10, 11, 12});
  EXPECT_EQ(run(sets[0]), (std::vector<uint32_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  // An overwrite of bytes 4..11 only.
  write_inline(device_, sets[0], 0, 4, {20, 30});
  EXPECT_EQ(run(sets[0]), (std::vector<uint32_t>{1, 20, 30, 4, 5, 6, 7, 8, 9, 10, 11, 12}));

  // Set 1: bytes 8..31 of A copied from set 0, bytes 0..7 written; B through a template.
  VkCopyDescriptorSet copy{VK_STRUCTURE_TYPE_COPY_DESCRIPTOR_SET, nullptr, sets[0], 0, 8, sets[1], 0, 8, 24};
  vkUpdateDescriptorSets(device_, 0, nullptr, 1, &copy);
  write_inline(device_, sets[1], 0, 0, {100, 101});
  VkDescriptorUpdateTemplateEntry entry{1, 4, 12, VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, 0, 0};
  VkDescriptorUpdateTemplateCreateInfo tci{VK_STRUCTURE_TYPE_DESCRIPTOR_UPDATE_TEMPLATE_CREATE_INFO};
  tci.descriptorUpdateEntryCount = 1;
  tci.pDescriptorUpdateEntries = &entry;
  tci.templateType = VK_DESCRIPTOR_UPDATE_TEMPLATE_TYPE_DESCRIPTOR_SET;
  tci.descriptorSetLayout = dsl;
  VkDescriptorUpdateTemplate tmpl;
  VK_CHECK(vkCreateDescriptorUpdateTemplate(device_, &tci, nullptr, &tmpl));
  const uint32_t raw[3] = {7000, 7001, 7002};  // to bytes 4..15 of B; bytes 0..3 stay zero
  vkUpdateDescriptorSetWithTemplate(device_, sets[1], tmpl, raw);
  EXPECT_EQ(run(sets[1]), (std::vector<uint32_t>{100, 101, 30, 4, 5, 6, 7, 8, 0, 7000, 7001, 7002}));
  // Set 0 is unchanged by all of it.
  EXPECT_EQ(run(sets[0]), (std::vector<uint32_t>{1, 20, 30, 4, 5, 6, 7, 8, 9, 10, 11, 12}));

  vkDestroyDescriptorUpdateTemplate(device_, tmpl, nullptr);
  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
}
