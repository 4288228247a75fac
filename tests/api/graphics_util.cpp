// The drawing helpers of the API tests (graphics_util.h).
#include "api/graphics_util.h"

#include <algorithm>
#include <fstream>
#include <iterator>

namespace mosaic_test {

std::vector<uint32_t> load_spirv(const char* name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  if (!words.empty()) std::memcpy(words.data(), bytes.data(), words.size() * 4);  // a missing file gives no words
  return words;
}

int overlap_area(const PixelRect& a, const PixelRect& b) {
  PixelRect o{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  return o.area();
}

void begin_color_rendering(VkCommandBuffer cb, VkImage image, VkImageView view, uint32_t size,
                           const VkClearColorValue& clear) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  b.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &b);
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue.color = clear;
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {size, size}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  vkCmdBeginRendering(cb, &ri);
}

void end_color_rendering(VkCommandBuffer cb, VkImage image) {
  vkCmdEndRendering(cb);
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &b);
}

VkPipeline make_vertexless_pipeline(VkDevice device, VkShaderModule vs, VkShaderModule fs, VkPipelineLayout layout,
                                    uint32_t size, VkRenderPass pass, uint32_t subpass,
                                    const VkPipelineRenderingCreateInfo* rendering, VkSampleCountFlagBits samples,
                                    const VkSampleMask* sample_mask,
                                    const std::vector<VkPipelineShaderStageCreateInfo>& middle) {
  std::vector<VkPipelineShaderStageCreateInfo> stages = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"}};
  stages.insert(stages.end(), middle.begin(), middle.end());
  stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main"});
  bool tess = false;
  for (const VkPipelineShaderStageCreateInfo& s : middle) tess |= s.stage == VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = tess ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
  ts.patchControlPoints = 3;
  VkViewport viewport{0, 0, float(size), float(size), 0, 1};
  VkRect2D scissor{{0, 0}, {size, size}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                       &viewport, 1, &scissor};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = samples;
  ms.pSampleMask = sample_mask;
  VkPipelineColorBlendAttachmentState cba{};
  cba.colorWriteMask = 0xf;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &cba;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};  // tests off
  VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, pass ? nullptr : rendering};
  gp.pDepthStencilState = &ds;  // for a rendering info with a depth format
  gp.stageCount = uint32_t(stages.size());
  gp.pStages = stages.data();
  gp.pVertexInputState = &vi;
  gp.pInputAssemblyState = &ia;
  gp.pTessellationState = tess ? &ts : nullptr;
  gp.pViewportState = &vp;
  gp.pRasterizationState = &rs;
  gp.pMultisampleState = &ms;
  gp.pColorBlendState = &cb;
  gp.layout = layout;
  gp.renderPass = pass;
  gp.subpass = subpass;
  VkPipeline p = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &gp, nullptr, &p));
  return p;
}

GraphicsTest::GraphicsTest() {
  features2_.pNext = &features12_;
  features12_.pNext = &features13_;
  features13_.dynamicRendering = VK_TRUE;
  features13_.synchronization2 = VK_TRUE;
  features13_.maintenance4 = VK_TRUE;  // glslang writes LocalSizeId
  device_features_chain_ = &features2_;
}

void GraphicsTest::SetUp() {
  VkTest::SetUp();
  if (HasFatalFailure()) return;
  auto module = [&](const char* name, VkShaderModule* out) {
    std::vector<uint32_t> code = load_spirv(name);
    ASSERT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, out));
  };
  module("query.vert", &vs_);
  module("query.frag", &fs_);
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
  vertices_ = make_buffer(1 << 16, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
}

void GraphicsTest::TearDown() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    for (Target* t : targets_) {
      vkDestroyPipeline(device_, t->pipeline, nullptr);
      vkDestroyPipeline(device_, t->depth_only, nullptr);
      vkDestroyImageView(device_, t->color_view, nullptr);
      vkDestroyImageView(device_, t->depth_view, nullptr);
      delete t;
    }
    vkDestroyPipeline(device_, cpipe_, nullptr);
    vkDestroyDescriptorPool(device_, cdp_, nullptr);
    vkDestroyPipelineLayout(device_, cpl_, nullptr);
    vkDestroyDescriptorSetLayout(device_, cdsl_, nullptr);
    vkDestroyShaderModule(device_, cs_, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    vkDestroyShaderModule(device_, vs_, nullptr);
    vkDestroyShaderModule(device_, fs_, nullptr);
  }
  VkTest::TearDown();
}

GraphicsTest::Target& GraphicsTest::make_target(VkSampleCountFlagBits samples) {
  Target* t = new Target;
  targets_.push_back(t);
  t->samples = samples;
  auto image = [&](VkFormat f, VkImageUsageFlags usage) {
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = f;
    ici.extent = {kSize, kSize, 1};
    ici.mipLevels = 1;
    ici.arrayLayers = 1;
    ici.samples = samples;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = usage;
    return make_image(ici);
  };
  t->color = image(VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  t->depth = image(VK_FORMAT_D32_SFLOAT, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
  auto view = [&](VkImage img, VkFormat f, VkImageAspectFlags aspect, VkImageView* out) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = f;
    vci.subresourceRange = {aspect, 0, 1, 0, 1};
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, out));
  };
  view(t->color.image, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_ASPECT_COLOR_BIT, &t->color_view);
  view(t->depth.image, VK_FORMAT_D32_SFLOAT, VK_IMAGE_ASPECT_DEPTH_BIT, &t->depth_view);

  t->pipeline = make_pipeline(samples, 0xf);
  t->depth_only = make_pipeline(samples, 0);
  return *t;
}

VkPipeline GraphicsTest::make_pipeline(VkSampleCountFlagBits samples, uint32_t color_mask, VkRenderPass pass,
                                       uint32_t subpass) {
  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs_, "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs_, "main"}};
  VkVertexInputBindingDescription bind{0, 16, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attr{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0, 1,
                                          &bind, 1, &attr};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = samples;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  VkPipelineColorBlendAttachmentState cba{};
  cba.colorWriteMask = color_mask;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &cba;
  VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_DEPTH_TEST_ENABLE,
                          VK_DYNAMIC_STATE_DEPTH_WRITE_ENABLE, VK_DYNAMIC_STATE_DEPTH_COMPARE_OP};
  VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO, nullptr, 0, 5, dyn};
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = 1;
  ri.pColorAttachmentFormats = &color_format;
  ri.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
  VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  gp.stageCount = 2;
  gp.pStages = stages;
  gp.pVertexInputState = &vi;
  gp.pInputAssemblyState = &ia;
  gp.pViewportState = &vp;
  gp.pRasterizationState = &rs;
  gp.pMultisampleState = &ms;
  gp.pDepthStencilState = &ds;
  gp.pColorBlendState = &cb;
  gp.pDynamicState = &dy;
  gp.layout = layout_;
  if (pass) {
    gp.pNext = nullptr;
    gp.renderPass = pass;
    gp.subpass = subpass;
  }
  VkPipeline p = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &p));
  return p;
}

void GraphicsTest::prepare(VkCommandBuffer cb, Target& t) {
  VkImageMemoryBarrier b[2] = {{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}, {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}};
  b[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b[0].oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  b[0].newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b[0].srcQueueFamilyIndex = b[0].dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b[0].image = t.color.image;
  b[0].subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  b[1] = b[0];
  b[1].dstAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  b[1].newLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  b[1].image = t.depth.image;
  b[1].subresourceRange.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                       VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT, 0, 0,
                       nullptr, 0, nullptr, 2, b);
}

void GraphicsTest::begin_rendering(VkCommandBuffer cb, Target& t, bool load) {
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = t.color_view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo da = ca;
  da.imageView = t.depth_view;
  da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  da.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {kSize, kSize}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  ri.pDepthAttachment = &da;
  vkCmdBeginRendering(cb, &ri);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, t.pipeline);
  VkViewport v{0, 0, float(kSize), float(kSize), 0, 1};
  VkRect2D s{{0, 0}, {kSize, kSize}};
  vkCmdSetViewport(cb, 0, 1, &v);
  vkCmdSetScissor(cb, 0, 1, &s);
  set_depth(cb, false, false);
  bind_vertices(cb);
}

void GraphicsTest::set_depth(VkCommandBuffer cb, bool test, bool write, VkCompareOp op) {
  vkCmdSetDepthTestEnable(cb, test);
  vkCmdSetDepthWriteEnable(cb, write);
  vkCmdSetDepthCompareOp(cb, op);
}

void GraphicsTest::bind_vertices(VkCommandBuffer cb) {
  VkDeviceSize zero = 0;
  vkCmdBindVertexBuffers(cb, 0, 1, &vertices_.buffer, &zero);
}

uint32_t GraphicsTest::add_rect_vertices(const PixelRect& r, float z) {
  auto nx = [](int x) { return 2.0f * float(x) / float(kSize) - 1.0f; };
  float x0 = nx(r.x0), x1 = nx(r.x1), y0 = nx(r.y0), y1 = nx(r.y1);
  const float v[6][4] = {{x0, y0, z, 1}, {x1, y0, z, 1}, {x1, y1, z, 1},
                         {x0, y0, z, 1}, {x1, y1, z, 1}, {x0, y1, z, 1}};
  uint32_t first = vertex_count_;
  std::memcpy(vertices_.data + size_t(first) * 16, v, sizeof(v));
  vertex_count_ += 6;
  return first;
}

void GraphicsTest::draw_rect(VkCommandBuffer cb, const PixelRect& r, float z, uint32_t instances) {
  uint32_t first = add_rect_vertices(r, z);
  vkCmdDraw(cb, 6, instances, first, 0);
}

std::vector<uint8_t> GraphicsTest::read_red(Target& t) {
  TestBuffer out = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandBuffer cb = begin_commands();
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = t.color.image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr,
                       0, nullptr, 1, &b);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {kSize, kSize, 1};
  vkCmdCopyImageToBuffer(cb, t.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
  submit_and_wait(cb);
  std::vector<uint8_t> red(kSize * kSize);
  for (uint32_t i = 0; i < kSize * kSize; ++i) red[i] = out.data[i * 4];
  return red;
}

void GraphicsTest::make_counter_pipeline() {
  std::vector<uint32_t> code = load_spirv("invocations");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &cs_));
  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &cdsl_));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &cdsl_};
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &cpl_));
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, cs_, "main"};
  cpci.layout = cpl_;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &cpipe_));
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &cdp_));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, cdp_, 1, &cdsl_};
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &cset_));
  counter_ = make_buffer(4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(counter_.data, 0, 4);
  VkDescriptorBufferInfo dbi{counter_.buffer, 0, 4};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, cset_, 0, 0, 1,
                         VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &dbi};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
}

void GraphicsTest::bind_counter(VkCommandBuffer cb) {
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, cpipe_);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, cpl_, 0, 1, &cset_, 0, nullptr);
}

uint32_t GraphicsTest::counter_value() const {
  uint32_t v;
  std::memcpy(&v, counter_.data, 4);
  return v;
}

}  // namespace mosaic_test
