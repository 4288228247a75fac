// Subgroups through the loader: the reported properties agree across the
// structures that carry them; vertex and fragment stages run subgroup
// operations (checked against what the test derives from each invocation's
// position and the subgroup membership the results reveal); compute pipelines
// honour a required subgroup size with full subgroups.
#include <algorithm>
#include <bit>
#include <map>

#include "api/graphics_util.h"

namespace mosaic_test {
namespace {

constexpr uint32_t kDim = 16;  // render target size

class Subgroups : public VkTest {
 protected:
  Subgroups() {
    f12_.pNext = &f13_;
    f13_.dynamicRendering = VK_TRUE;
    f13_.subgroupSizeControl = VK_TRUE;
    f13_.computeFullSubgroups = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;  // glslang writes LocalSizeId
    f12_.subgroupBroadcastDynamicId = VK_TRUE;
    features2_.pNext = &f12_;
    device_features_chain_ = &features2_;
  }
  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
      for (VkShaderModule m : modules_) vkDestroyShaderModule(device_, m, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyDescriptorPool(device_, pool_ds_, nullptr);
      vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
    }
    VkTest::TearDown();
  }
  // A layout with one storage buffer at set 0, binding 0 (subgroup_full.comp, invocations.comp).
  void make_compute_layout() {
    VkDescriptorSetLayoutBinding bind{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &bind};
    ASSERT_EQ(VK_SUCCESS, vkCreateDescriptorSetLayout(device_, &dci, nullptr, &dsl_));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_};
    ASSERT_EQ(VK_SUCCESS, vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
  }
  VkShaderModule module(const char* name) {
    std::vector<uint32_t> code = load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &m));
    modules_.push_back(m);
    return m;
  }

  // Draws `count` vertices of `topology` with vs/fs into two 16x16 RGBA32UI
  // attachments cleared to ~0 and returns their texels (attachment-major).
  std::vector<uint32_t> draw(const char* vs, const char* fs, VkPrimitiveTopology topology, uint32_t count) {
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    EXPECT_EQ(VK_SUCCESS, vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    const VkFormat fmt = VK_FORMAT_R32G32B32A32_UINT;
    TestImage img[2];
    VkImageView view[2];
    for (int i = 0; i < 2; ++i) {
      img[i] = make_image_2d(fmt, kDim, kDim, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
      VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
      vci.image = img[i].image;
      vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
      vci.format = fmt;
      vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, &view[i]));
      views_.push_back(view[i]);
    }
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, module(vs), "main"},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, module(fs),
         "main"}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = topology;
    VkViewport vp{0, 0, float(kDim), float(kDim), 0, 1};
    VkRect2D sc{{0, 0}, {kDim, kDim}};
    VkPipelineViewportStateCreateInfo vps{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1, &vp, 1, &sc};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineColorBlendAttachmentState cba[2] = {};
    cba[0].colorWriteMask = cba[1].colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 2;
    cb.pAttachments = cba;
    VkFormat formats[2] = {fmt, fmt};
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 2;
    ri.pColorAttachmentFormats = formats;
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
    gp.stageCount = 2;
    gp.pStages = stages;
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pViewportState = &vps;
    gp.pRasterizationState = &rs;
    gp.pMultisampleState = &ms;
    gp.pColorBlendState = &cb;
    gp.layout = layout_;
    VkPipeline pipe = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &pipe));
    pipelines_.push_back(pipe);
    if (!pipe) return {};

    TestBuffer out = make_buffer(2 * kDim * kDim * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkCommandBuffer cmd = begin_commands();
    VkImageMemoryBarrier b[2] = {{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}, {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}};
    for (int i = 0; i < 2; ++i) {
      b[i].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
      b[i].oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
      b[i].newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      b[i].srcQueueFamilyIndex = b[i].dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      b[i].image = img[i].image;
      b[i].subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    }
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                         nullptr, 0, nullptr, 2, b);
    VkRenderingAttachmentInfo ca[2] = {{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO},
                                       {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO}};
    for (int i = 0; i < 2; ++i) {
      ca[i].imageView = view[i];
      ca[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      ca[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      ca[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      for (int k = 0; k < 4; ++k) ca[i].clearValue.color.uint32[k] = ~0u;
    }
    VkRenderingInfo rinfo{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rinfo.renderArea = sc;
    rinfo.layerCount = 1;
    rinfo.colorAttachmentCount = 2;
    rinfo.pColorAttachments = ca;
    vkCmdBeginRendering(cmd, &rinfo);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
    vkCmdDraw(cmd, count, 1, 0, 0);
    vkCmdEndRendering(cmd);
    for (int i = 0; i < 2; ++i) {
      b[i].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
      b[i].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
      b[i].oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      b[i].newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    }
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                         nullptr, 0, nullptr, 2, b);
    for (int i = 0; i < 2; ++i) {
      VkBufferImageCopy region{};
      region.bufferOffset = VkDeviceSize(i) * kDim * kDim * 16;
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageExtent = {kDim, kDim, 1};
      vkCmdCopyImageToBuffer(cmd, img[i].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
    }
    submit_and_wait(cmd);
    std::vector<uint32_t> texels(2 * kDim * kDim * 4);
    std::memcpy(texels.data(), out.data, texels.size() * 4);
    return texels;
  }

  VkPhysicalDeviceFeatures2 features2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ds_ = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines_;
  std::vector<VkImageView> views_;
  std::vector<VkShaderModule> modules_;
};

TEST_F(Subgroups, PropertiesAgree) {
  VkPhysicalDeviceSubgroupSizeControlProperties sc{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties sp{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES, &sc};
  VkPhysicalDeviceVulkan13Properties p13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_PROPERTIES, &sp};
  VkPhysicalDeviceVulkan11Properties p11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES, &p13};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p11};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_EQ(p11.subgroupSize, 8u);
  EXPECT_EQ(sp.subgroupSize, p11.subgroupSize);
  EXPECT_EQ(sp.supportedStages, p11.subgroupSupportedStages);
  EXPECT_EQ(sp.supportedOperations, p11.subgroupSupportedOperations);
  EXPECT_EQ(sp.quadOperationsInAllStages, p11.subgroupQuadOperationsInAllStages);
  const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
  EXPECT_EQ(p11.subgroupSupportedStages, stages);
  EXPECT_EQ(p11.subgroupSupportedOperations, VkSubgroupFeatureFlags(0xff));  // BASIC..QUAD
  EXPECT_TRUE(p11.subgroupQuadOperationsInAllStages);
  for (const auto* s : {&sc.minSubgroupSize, &sc.maxSubgroupSize, &p13.minSubgroupSize, &p13.maxSubgroupSize})
    EXPECT_EQ(*s, p11.subgroupSize);
  EXPECT_EQ(sc.maxComputeWorkgroupSubgroups, p13.maxComputeWorkgroupSubgroups);
  EXPECT_EQ(p13.maxComputeWorkgroupSubgroups, p2.properties.limits.maxComputeWorkGroupInvocations / 8);
  EXPECT_EQ(sc.requiredSubgroupSizeStages, VkShaderStageFlags(VK_SHADER_STAGE_COMPUTE_BIT));
  EXPECT_EQ(p13.requiredSubgroupSizeStages, sc.requiredSubgroupSizeStages);
}

// 203 points (not a multiple of 8): every vertex reports its subgroup's
// results; the test groups vertices by subgroupBroadcastFirst and checks each
// result against the members it finds.
TEST_F(Subgroups, VertexStage) {
  const uint32_t n = 203;
  std::vector<uint32_t> t = draw("subgroup_points.vert", "subgroup_points.frag", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, n);
  ASSERT_EQ(t.size(), size_t(2 * kDim * kDim * 4));
  auto at = [&](uint32_t att, uint32_t v, uint32_t k) { return t[(size_t(att) * kDim * kDim + v) * 4 + k]; };
  struct Member { uint32_t vid, id; };
  std::map<uint32_t, std::vector<Member>> groups;
  for (uint32_t v = 0; v < n; ++v) {
    ASSERT_EQ(at(0, v, 0) & 0xffffu, v) << "point " << v << " not drawn";
    EXPECT_EQ(at(0, v, 0) >> 24, 8u);
    groups[at(0, v, 1)].push_back({v, (at(0, v, 0) >> 16) & 0xffu});
  }
  for (uint32_t v = n; v < kDim * kDim; ++v) EXPECT_EQ(at(0, v, 0), ~0u);
  size_t largest = 0;
  for (const auto& [first, m] : groups) {
    largest = std::max(largest, m.size());
    ASSERT_LE(m.size(), 8u);
    uint32_t sum = 0, max = 0, ballot = 0;
    const Member* lowest = &m[0];
    for (const Member& e : m) {
      sum += e.vid;
      max = std::max(max, e.vid);
      ASSERT_LT(e.id, 8u);
      EXPECT_FALSE(ballot & (1u << e.id)) << "two vertices with invocation id " << e.id;
      ballot |= 1u << e.id;
      if (e.id < lowest->id) lowest = &e;
    }
    EXPECT_EQ(lowest->vid, first);
    auto partner = [&](uint32_t id) -> const Member* {
      for (const Member& e : m)
        if (e.id == id) return &e;
      return nullptr;
    };
    for (const Member& e : m) {
      EXPECT_EQ(at(0, e.vid, 2), sum) << "vertex " << e.vid;
      if (const Member* x = partner(e.id ^ 1u)) {
        EXPECT_EQ(at(0, e.vid, 3), x->vid) << "vertex " << e.vid;
      }
      EXPECT_EQ(at(1, e.vid, 0), ballot) << "vertex " << e.vid;
      EXPECT_EQ(at(1, e.vid, 1), uint32_t(std::popcount(ballot & ((2u << e.id) - 1u)))) << "vertex " << e.vid;
      if (const Member* x = partner(e.id ^ 3u)) {
        EXPECT_EQ(at(1, e.vid, 2), x->vid) << "vertex " << e.vid;
      }
      EXPECT_EQ(at(1, e.vid, 3), max) << "vertex " << e.vid;
    }
  }
  EXPECT_EQ(largest, 8u);  // SIMD groups of vertices fill whole subgroups
}

// A full-target quad of two triangles: along the diagonal, quads are partly
// covered by each triangle and their helper lanes take part.
TEST_F(Subgroups, FragmentQuads) {
  std::vector<uint32_t> t = draw("subgroup_fullscreen.vert", "subgroup_quads.frag", VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, 6);
  ASSERT_EQ(t.size(), size_t(2 * kDim * kDim * 4));
  auto at = [&](uint32_t att, uint32_t x, uint32_t y, uint32_t k) {
    return t[(size_t(att) * kDim * kDim + y * kDim + x) * 4 + k];
  };
  auto p = [](uint32_t x, uint32_t y) { return y * 256u + x; };
  for (uint32_t y = 0; y < kDim; ++y)
    for (uint32_t x = 0; x < kDim; ++x) {
      SCOPED_TRACE(testing::Message() << "pixel " << x << "," << y);
      EXPECT_EQ(at(0, x, y, 0), p(x ^ 1u, y));
      EXPECT_EQ(at(0, x, y, 1), p(x, y ^ 1u));
      EXPECT_EQ(at(0, x, y, 2), p(x ^ 1u, y ^ 1u));
      EXPECT_EQ(at(0, x, y, 3), p(x & ~1u, y & ~1u));
      const uint32_t id = at(1, x, y, 0) & 0xffu, ballot = at(1, x, y, 1);
      EXPECT_EQ(at(1, x, y, 0) >> 8, 8u);
      EXPECT_EQ(id & 3u, (x & 1u) | ((y & 1u) << 1));  // quad index: (x,y) (x+1,y) (x,y+1) (x+1,y+1)
      EXPECT_TRUE(ballot & (1u << id));
      EXPECT_EQ(ballot & ~0xffu, 0u);
      // Whole quads are active: helpers included.
      EXPECT_EQ((ballot >> (id & ~3u)) & 0xfu, 0xfu);
      EXPECT_EQ(at(1, x, y, 2), uint32_t(std::popcount(ballot)));
      EXPECT_EQ(at(1, x, y, 3), 1u);
    }
}

// VkPipelineShaderStageRequiredSubgroupSizeCreateInfo (8) with
// REQUIRE_FULL_SUBGROUPS: three full subgroups per 24-invocation workgroup.
TEST_F(Subgroups, RequiredSubgroupSizeWithFullSubgroups) {
  make_compute_layout();
  VkPipelineShaderStageRequiredSubgroupSizeCreateInfo req{
      VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_REQUIRED_SUBGROUP_SIZE_CREATE_INFO, nullptr, 8};
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, &req,
              VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT, VK_SHADER_STAGE_COMPUTE_BIT,
              module("subgroup_full"), "main"};
  ci.layout = layout_;
  VkPipeline pipe = VK_NULL_HANDLE;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipe));
  pipelines_.push_back(pipe);
  // ALLOW_VARYING_SUBGROUP_SIZE is accepted too (the size is always 8).
  ci.stage.flags |= VK_PIPELINE_SHADER_STAGE_CREATE_ALLOW_VARYING_SUBGROUP_SIZE_BIT;
  ci.stage.pNext = nullptr;
  VkPipeline varying = VK_NULL_HANDLE;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &varying));
  pipelines_.push_back(varying);

  const uint32_t groups = 3, n = 24 * groups;
  TestBuffer out = make_buffer(n * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(out.data, 0xff, n * 16);
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
  VK_CHECK(vkCreateDescriptorPool(device_, &pci, nullptr, &pool_ds_));
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_ds_, 1, &dsl_};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &ai, &set));
  VkDescriptorBufferInfo bi{out.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                         nullptr, &bi};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  VkCommandBuffer cmd = begin_commands();
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipe);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cmd, groups, 1, 1);
  submit_and_wait(cmd);
  const auto* o = reinterpret_cast<const uint32_t*>(out.data);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t local = i % 24;
    EXPECT_EQ(o[i * 4 + 0], 8u) << i;
    EXPECT_EQ(o[i * 4 + 1], 8u) << i;  // every subgroup is full
    EXPECT_EQ(o[i * 4 + 2], (local / 8) * 100 + local % 8) << i;
    EXPECT_EQ(o[i * 4 + 3], 3u) << i;
  }
}

// Invalid requests (no validation layer: they break valid-usage rules) give a
// clear error, not a pipeline.
class SubgroupsInvalid : public Subgroups {
 protected:
  SubgroupsInvalid() { use_validation_ = false; }
};

TEST_F(SubgroupsInvalid, UnsupportedSizeAndPartialSubgroupsAreRejected) {
  make_compute_layout();
  VkPipelineShaderStageRequiredSubgroupSizeCreateInfo req{
      VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_REQUIRED_SUBGROUP_SIZE_CREATE_INFO, nullptr, 16};
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, &req, 0, VK_SHADER_STAGE_COMPUTE_BIT,
              module("subgroup_full"), "main"};
  ci.layout = layout_;
  VkPipeline pipe = VK_NULL_HANDLE;
  // The same request with size 8 is valid: the failures below are the checks'.
  req.requiredSubgroupSize = 8;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipe));
  pipelines_.push_back(pipe);
  pipe = VK_NULL_HANDLE;
  req.requiredSubgroupSize = 16;
  EXPECT_NE(VK_SUCCESS, vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipe));
  EXPECT_EQ(pipe, VkPipeline(VK_NULL_HANDLE));
  // Full subgroups need a workgroup X size that is a multiple of 8: invocations.comp has 4 x 2.
  ci.stage.pNext = nullptr;
  ci.stage.flags = VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT;
  ci.stage.module = module("invocations");
  ci.stage.flags = 0;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipe));
  pipelines_.push_back(pipe);
  pipe = VK_NULL_HANDLE;
  ci.stage.flags = VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT;
  EXPECT_NE(VK_SUCCESS, vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &ci, nullptr, &pipe));
  EXPECT_EQ(pipe, VkPipeline(VK_NULL_HANDLE));
}

}  // namespace
}  // namespace mosaic_test
