// The VK_EXT_extended_dynamic_state3 tests' fixture (dynamic_state3_util.h).
#include "api/dynamic_state3_util.h"

#include "api/graphics_util.h"

namespace mosaic_test::eds3 {

ExtendedDynamicState3::ExtendedDynamicState3() {
  device_extensions_ = {VK_EXT_EXTENDED_DYNAMIC_STATE_3_EXTENSION_NAME, VK_EXT_DEPTH_CLIP_ENABLE_EXTENSION_NAME,
                        VK_EXT_PROVOKING_VERTEX_EXTENSION_NAME, VK_KHR_PIPELINE_LIBRARY_EXTENSION_NAME,
                        VK_EXT_GRAPHICS_PIPELINE_LIBRARY_EXTENSION_NAME, VK_EXT_LINE_RASTERIZATION_EXTENSION_NAME};
  features2_.pNext = &features13_;
  features13_.dynamicRendering = VK_TRUE;
  features13_.synchronization2 = VK_TRUE;
  features13_.pNext = &eds3_;
  eds3_.pNext = &depth_clip_;
  depth_clip_.depthClipEnable = VK_TRUE;
  depth_clip_.pNext = &provoking_;
  provoking_.provokingVertexLast = VK_TRUE;
  provoking_.pNext = &gpl_;
  gpl_.graphicsPipelineLibrary = VK_TRUE;
  gpl_.pNext = &lines_;
  lines_.rectangularLines = VK_TRUE;
  lines_.bresenhamLines = VK_TRUE;
  eds3_.extendedDynamicState3TessellationDomainOrigin = VK_TRUE;
  eds3_.extendedDynamicState3DepthClampEnable = VK_TRUE;
  eds3_.extendedDynamicState3PolygonMode = VK_TRUE;
  eds3_.extendedDynamicState3RasterizationSamples = VK_TRUE;
  eds3_.extendedDynamicState3SampleMask = VK_TRUE;
  eds3_.extendedDynamicState3AlphaToCoverageEnable = VK_TRUE;
  eds3_.extendedDynamicState3AlphaToOneEnable = VK_TRUE;
  eds3_.extendedDynamicState3LogicOpEnable = VK_TRUE;
  eds3_.extendedDynamicState3ColorBlendEnable = VK_TRUE;
  eds3_.extendedDynamicState3ColorBlendEquation = VK_TRUE;
  eds3_.extendedDynamicState3ColorWriteMask = VK_TRUE;
  eds3_.extendedDynamicState3DepthClipEnable = VK_TRUE;
  eds3_.extendedDynamicState3ProvokingVertexMode = VK_TRUE;
  eds3_.extendedDynamicState3LineRasterizationMode = VK_TRUE;
  features2_.features.depthClamp = VK_TRUE;
  features2_.features.fillModeNonSolid = VK_TRUE;
  features2_.features.alphaToOne = VK_TRUE;
  features2_.features.logicOp = VK_TRUE;
  features2_.features.tessellationShader = VK_TRUE;
  device_features_chain_ = &features2_;
}

void ExtendedDynamicState3::SetUp() {
  VkTest::SetUp();
  if (HasFatalFailure()) return;
  const char* names[6] = {"point_size.vert", "flat_color.frag",   "tess.vert",
                          "tess_tri.tesc",   "tess_tri_ccw.tese", "geom.frag"};
  for (int i = 0; i < 6; ++i) {
    std::vector<uint32_t> code = load_spirv(names[i]);
    ASSERT_FALSE(code.empty()) << names[i];
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &modules_[i]));
  }
  VkPushConstantRange levels{VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, 0, 32};  // tess_tri.tesc's levels
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 0, nullptr, 1, &levels};
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
#define MOSAIC_LOAD(name)                                                          \
  name = reinterpret_cast<PFN_vk##name>(vkGetDeviceProcAddr(device_, "vk" #name)); \
  ASSERT_NE(name, nullptr) << #name;
  MOSAIC_EDS3_COMMANDS(MOSAIC_LOAD)
#undef MOSAIC_LOAD
}

void ExtendedDynamicState3::TearDown() {
  if (device_) {
    for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
    for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    for (VkShaderModule m : modules_) vkDestroyShaderModule(device_, m, nullptr);
  }
  VkTest::TearDown();
}

VkPipeline ExtendedDynamicState3::pipeline(const Spec& p) {
  std::vector<VkPipelineShaderStageCreateInfo> stages;
  auto stage = [&](VkShaderStageFlagBits s, int m) {
    // A library holds the stages of its parts only.
    const VkGraphicsPipelineLibraryFlagsEXT part = s == VK_SHADER_STAGE_FRAGMENT_BIT
                                                       ? VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT
                                                       : VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT;
    if (p.library_parts && !(p.library_parts & part)) return;
    stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, s, modules_[m], "main"});
  };
  if (p.tessellation) {
    stage(VK_SHADER_STAGE_VERTEX_BIT, 2);
    stage(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, 3);
    stage(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, 4);
    stage(VK_SHADER_STAGE_FRAGMENT_BIT, 5);
  } else {
    stage(VK_SHADER_STAGE_VERTEX_BIT, 0);
    stage(VK_SHADER_STAGE_FRAGMENT_BIT, 1);
  }
  VkPipelineTessellationDomainOriginStateCreateInfo origin{
      VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_DOMAIN_ORIGIN_STATE_CREATE_INFO};
  origin.domainOrigin = VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT;
  VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO,
                                           p.lower_left ? &origin : nullptr};
  ts.patchControlPoints = 3;
  VkVertexInputBindingDescription vb{0, sizeof(FlatVertex), VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
                                             {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
  VkPipelineVertexInputStateCreateInfo vi{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0, 1, &vb, 2, va};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = p.tessellation ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST : p.topology;
  VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
  VkRect2D scissor{{0, 0}, {kSize, kSize}};
  VkPipelineViewportStateCreateInfo vp{
      VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1, &viewport, 1, &scissor};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
                                            p.rasterization_next};
  rs.depthClampEnable = p.depth_clamp;
  rs.polygonMode = p.polygon_mode;
  rs.cullMode = p.cull;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = p.samples;
  ms.pSampleMask = &p.sample_mask;
  ms.alphaToCoverageEnable = p.alpha_to_coverage;
  ms.alphaToOneEnable = p.alpha_to_one;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.logicOpEnable = p.logic_op_enable;
  cb.logicOp = p.logic_op;
  cb.attachmentCount = 1;
  cb.pAttachments = &p.blend;
  VkPipelineDynamicStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO, nullptr, 0,
                                      uint32_t(p.dynamic.size()), p.dynamic.data()};
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = 1;
  ri.pColorAttachmentFormats = &kFormat;
  // The attachment formats go to the fragment parts only: the validation
  // layer (1.3.239) misreads them in the other libraries.
  constexpr VkGraphicsPipelineLibraryFlagsEXT kFragmentParts =
      VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT |
      VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT;
  VkGraphicsPipelineLibraryCreateInfoEXT lib{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_LIBRARY_CREATE_INFO_EXT,
                                             (p.library_parts & kFragmentParts) ? &ri : nullptr, p.library_parts};
  VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, p.library_parts ? &lib : (void*)&ri};
  if (p.library_parts) gp.flags = VK_PIPELINE_CREATE_LIBRARY_BIT_KHR;
  gp.stageCount = uint32_t(stages.size());
  gp.pStages = stages.data();
  gp.pTessellationState = p.tessellation ? &ts : nullptr;
  gp.pVertexInputState = &vi;
  gp.pInputAssemblyState = &ia;
  gp.pViewportState = &vp;
  gp.pRasterizationState = &rs;
  gp.pMultisampleState = &ms;
  gp.pColorBlendState = &cb;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  gp.pDepthStencilState = &depth;  // tests off; the validation layer (1.3.239) wants it in a fragment shader library
  gp.pDynamicState = &ds;
  gp.layout = layout_;
  VkPipeline out = VK_NULL_HANDLE;
  EXPECT_EQ(p.expect, vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &out));
  pipelines_.push_back(out);
  return out;
}

VkPipeline ExtendedDynamicState3::link(const std::vector<VkPipeline>& libs) {
  VkPipelineLibraryCreateInfoKHR li{VK_STRUCTURE_TYPE_PIPELINE_LIBRARY_CREATE_INFO_KHR, nullptr, uint32_t(libs.size()),
                                    libs.data()};
  VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &li};
  gp.layout = layout_;
  // Ignored (the libraries give these parts), but the validation layer
  // (1.3.239) wants them in a link too; they differ from the libraries' state.
  VkPipelineDepthStencilStateCreateInfo ignored_ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  VkPipelineColorBlendAttachmentState ignored_cba{};
  ignored_cba.colorWriteMask = 0x2;
  VkPipelineColorBlendStateCreateInfo ignored_cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  ignored_cb.attachmentCount = 1;
  ignored_cb.pAttachments = &ignored_cba;
  gp.pDepthStencilState = &ignored_ds;
  gp.pColorBlendState = &ignored_cb;
  VkPipeline out = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &out));
  pipelines_.push_back(out);
  return out;
}

VkImageView ExtendedDynamicState3::view_of(VkImage image) {
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = image;
  vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vci.format = kFormat;
  vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView v = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, &v));
  views_.push_back(v);
  return v;
}

std::vector<uint32_t> ExtendedDynamicState3::render(VkSampleCountFlagBits samples, const VkClearColorValue& clear,
                                                    const std::function<void(VkCommandBuffer)>& record) {
  const bool ms = samples != VK_SAMPLE_COUNT_1_BIT;
  TestImage single =
      make_image_2d(kFormat, kSize, kSize, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  TestImage multi{};
  if (ms) {
    VkImageCreateInfo ici = single.info;
    ici.samples = samples;
    ici.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    multi = make_image(ici);
  }
  TestBuffer out = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandBuffer cmd = begin_commands();
  VkImageMemoryBarrier b[2] = {{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}, {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}};
  for (int i = 0; i < 2; ++i) {
    b[i].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    b[i].oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b[i].newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    b[i].srcQueueFamilyIndex = b[i].dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b[i].image = i ? multi.image : single.image;
    b[i].subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  }
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                       nullptr, 0, nullptr, ms ? 2 : 1, b);
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = view_of(ms ? multi.image : single.image);
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = ms ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue.color = clear;
  if (ms) {
    ca.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
    ca.resolveImageView = view_of(single.image);
    ca.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  }
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {kSize, kSize}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  vkCmdBeginRendering(cmd, &ri);
  record(cmd);
  vkCmdEndRendering(cmd);
  b[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  b[0].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b[0].oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  b[0].newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, b);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {kSize, kSize, 1};
  vkCmdCopyImageToBuffer(cmd, single.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
  submit_and_wait(cmd);
  std::vector<uint32_t> pixels(kSize * kSize);
  std::memcpy(pixels.data(), out.data, pixels.size() * 4);
  return pixels;
}

void ExtendedDynamicState3::draw(VkCommandBuffer cb, const std::vector<FlatVertex>& v) {
  TestBuffer vb = make_buffer(v.size() * sizeof(FlatVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  std::memcpy(vb.data, v.data(), v.size() * sizeof(FlatVertex));
  VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(cb, 0, 1, &vb.buffer, &offset);
  vkCmdDraw(cb, uint32_t(v.size()), 1, 0, 0);
}

std::vector<uint32_t> ExtendedDynamicState3::same_as_static(VkPipeline ps, VkPipeline pd, VkSampleCountFlagBits samples,
                                                            const VkClearColorValue& clear,
                                                            const std::vector<FlatVertex>& v,
                                                            const std::function<void(VkCommandBuffer)>& set) {
  auto a = render(samples, clear, [&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, ps);
    draw(cb, v);
  });
  auto b = render(samples, clear, [&](VkCommandBuffer cb) {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pd);
    set(cb);
    draw(cb, v);
  });
  EXPECT_EQ(a, b) << "static and dynamic state differ";
  return b;
}

void ExtendedDynamicState3::expect_pixels(const std::vector<uint32_t>& img,
                                          const std::function<uint32_t(int, int)>& want, const char* what) {
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  int wrong = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      uint32_t w = want(x, y), got = img[size_t(y) * kSize + size_t(x)];
      if (got != w && wrong++ < 5)
        ADD_FAILURE() << what << ": pixel " << x << "," << y << " is " << std::hex << got << ", expected " << w;
    }
  EXPECT_EQ(wrong, 0) << what;
}

}  // namespace mosaic_test::eds3
