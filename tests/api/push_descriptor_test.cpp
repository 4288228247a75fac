// VK_KHR_push_descriptor through the loader with the validation layer on:
// compute dispatches whose set 1 is pushed, re-pushed in part between
// dispatches of one command buffer (pushes update incrementally) and pushed
// with an update template; draws whose fragment uniform buffer is re-pushed
// between them. Expected buffer words and pixels are computed here.
#include <vector>

#include "api/graphics_util.h"

using mosaic_test::GraphicsTest;
using mosaic_test::TestBuffer;

namespace {

constexpr uint32_t kLanes = 8;

class PushDescriptor : public GraphicsTest {
 protected:
  PushDescriptor() { device_extensions_.push_back(VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME); }
  void SetUp() override {
    GraphicsTest::SetUp();
    if (HasFatalFailure()) return;
    push_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
    push_template_ = reinterpret_cast<PFN_vkCmdPushDescriptorSetWithTemplateKHR>(
        vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetWithTemplateKHR"));
    ASSERT_NE(push_, nullptr);
    ASSERT_NE(push_template_, nullptr);
  }
  PFN_vkCmdPushDescriptorSetKHR push_ = nullptr;
  PFN_vkCmdPushDescriptorSetWithTemplateKHR push_template_ = nullptr;

  VkDescriptorSetLayout push_layout(const std::vector<VkDescriptorSetLayoutBinding>& b) {
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr,
                                       VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR, uint32_t(b.size()),
                                       b.data()};
    VkDescriptorSetLayout l = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorSetLayout(device_, &ci, nullptr, &l));
    return l;
  }
  VkShaderModule module(const char* name) {
    std::vector<uint32_t> code = mosaic_test::load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &m));
    return m;
  }
  static void barrier(VkCommandBuffer cb) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
  }
  static uint32_t word(const TestBuffer& b, uint32_t i) {
    uint32_t v;
    std::memcpy(&v, b.data + i * 4, 4);
    return v;
  }
};

}  // namespace

TEST_F(PushDescriptor, ReportedMaxPushDescriptors) {
  VkPhysicalDevicePushDescriptorPropertiesKHR p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PUSH_DESCRIPTOR_PROPERTIES_KHR};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_EQ(p.maxPushDescriptors, 32u);
}

TEST_F(PushDescriptor, ComputeRepushedIncrementallyAndWithTemplate) {
  VkDescriptorSetLayoutCreateInfo eci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  VkDescriptorSetLayout empty;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &eci, nullptr, &empty));
  VkDescriptorSetLayout pl = push_layout(
      {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
       {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}});
  VkDescriptorSetLayout sets[2] = {empty, pl};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 2, sets, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkShaderModule cs = module("push");
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, cs,
                "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline));
  VkDescriptorUpdateTemplateEntry entries[2] = {
      {0, 0, 1, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 0, sizeof(VkDescriptorBufferInfo)},
      {1, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, sizeof(VkDescriptorBufferInfo), sizeof(VkDescriptorBufferInfo)}};
  VkDescriptorUpdateTemplateCreateInfo tci{VK_STRUCTURE_TYPE_DESCRIPTOR_UPDATE_TEMPLATE_CREATE_INFO};
  tci.descriptorUpdateEntryCount = 2;
  tci.pDescriptorUpdateEntries = entries;
  tci.templateType = VK_DESCRIPTOR_UPDATE_TEMPLATE_TYPE_PUSH_DESCRIPTORS_KHR;
  tci.pipelineBindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
  tci.pipelineLayout = layout;
  tci.set = 1;
  VkDescriptorUpdateTemplate tmpl;
  VK_CHECK(vkCreateDescriptorUpdateTemplate(device_, &tci, nullptr, &tmpl));

  TestBuffer u5 = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
             u100 = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
             a = make_buffer(kLanes * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT),
             b = make_buffer(kLanes * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  uint32_t five = 5, hundred = 100;
  std::memcpy(u5.data, &five, 4);
  std::memcpy(u100.data, &hundred, 4);
  for (uint32_t i = 0; i < kLanes; ++i) {
    uint32_t va = 10 + i, vb = 1000 + 3 * i;
    std::memcpy(a.data + i * 4, &va, 4);
    std::memcpy(b.data + i * 4, &vb, 4);
  }
  VkDescriptorBufferInfo info[4] = {{u5.buffer, 0, VK_WHOLE_SIZE}, {a.buffer, 0, VK_WHOLE_SIZE},
                                    {b.buffer, 0, VK_WHOLE_SIZE}, {u100.buffer, 0, VK_WHOLE_SIZE}};
  auto write = [&](uint32_t binding, const VkDescriptorBufferInfo* bi) {
    return VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, VK_NULL_HANDLE, binding, 0, 1,
                                binding ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                nullptr, bi, nullptr};
  };
  VkCommandBuffer cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  VkWriteDescriptorSet both[2] = {write(0, &info[0]), write(1, &info[1])};
  push_(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 1, 2, both);  // add 5, A
  vkCmdDispatch(cb, 1, 1, 1);
  barrier(cb);
  VkWriteDescriptorSet only_b = write(1, &info[2]);
  push_(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 1, 1, &only_b);  // add 5 kept, B
  vkCmdDispatch(cb, 1, 1, 1);
  barrier(cb);
  VkWriteDescriptorSet only_u = write(0, &info[3]);
  push_(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 1, 1, &only_u);  // add 100, B kept
  vkCmdDispatch(cb, 1, 1, 1);
  barrier(cb);
  push_template_(cb, tmpl, layout, 1, info);  // add 5, A
  vkCmdDispatch(cb, 1, 1, 1);
  submit_and_wait(cb);
  for (uint32_t i = 0; i < kLanes; ++i) {
    uint32_t va = 10 + i, vb = 1000 + 3 * i;
    va = va * 2 + 5 + i;
    vb = vb * 2 + 5 + i;
    vb = vb * 2 + 100 + i;
    va = va * 2 + 5 + i;
    EXPECT_EQ(word(a, i), va) << i;
    EXPECT_EQ(word(b, i), vb) << i;
  }
  vkDestroyDescriptorUpdateTemplate(device_, tmpl, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyShaderModule(device_, cs, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, empty, nullptr);
  vkDestroyDescriptorSetLayout(device_, pl, nullptr);
}

TEST_F(PushDescriptor, DrawsWithRepushedUniformBuffer) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  VkDescriptorSetLayout pl =
      push_layout({{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &pl, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkShaderModule vs = module("fullscreen.vert"), fs = module("push.frag");
  VkFormat color = VK_FORMAT_R8G8B8A8_UNORM;
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO, nullptr, 0, 1, &color,
                                   VK_FORMAT_D32_SFLOAT};
  VkPipeline pipeline = mosaic_test::make_vertexless_pipeline(device_, vs, fs, layout, kSize, VK_NULL_HANDLE, 0, &ri);
  // {split column, red}: everything 51, then the right half 204.
  TestBuffer p0 = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT), p1 = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  const uint32_t split[2] = {0, kSize / 2};
  const float red[2] = {51.0f / 255.0f, 204.0f / 255.0f};
  TestBuffer* p[2] = {&p0, &p1};
  for (int k = 0; k < 2; ++k) {
    std::memcpy(p[k]->data, &split[k], 4);
    std::memcpy(p[k]->data + 4, &red[k], 4);
  }
  VkCommandBuffer cb = begin_commands();
  prepare(cb, t);
  begin_rendering(cb, t);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
  for (int k = 0; k < 2; ++k) {
    VkDescriptorBufferInfo bi{p[k]->buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, VK_NULL_HANDLE, 0, 0, 1,
                           VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, nullptr, &bi, nullptr};
    push_(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &w);
    vkCmdDraw(cb, 3, 1, 0, 0);
  }
  vkCmdEndRendering(cb);
  submit_and_wait(cb);
  std::vector<uint8_t> r = read_red(t);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) ASSERT_EQ(r[y * kSize + x], x < kSize / 2 ? 51 : 204) << x << "," << y;
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyShaderModule(device_, vs, nullptr);
  vkDestroyShaderModule(device_, fs, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, pl, nullptr);
}
