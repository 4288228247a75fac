// The raster extension tests' draw helper (raster_ext_util.h).
#include "api/raster_ext_util.h"

#include "api/graphics_util.h"

namespace mosaic_test {

FlatVertex flat_vertex(float x, float y, uint32_t size, uint32_t red, float z, float step_px) {
  float s = float(size);
  return {{2.0f * x / s - 1.0f, 2.0f * y / s - 1.0f, z, 2.0f * step_px / s},
          {float(red) / 255.0f, 1.0f, 0.0f, 1.0f}};
}

RasterExtTest::RasterExtTest() {
  features2_.pNext = &features13_;
  features13_.dynamicRendering = VK_TRUE;
  features13_.synchronization2 = VK_TRUE;
  features13_.maintenance4 = VK_TRUE;
  device_features_chain_ = &features2_;
}

std::vector<uint32_t> RasterExtTest::render(const PipelineSpec& p, const DrawSpec& d) {
  std::vector<uint32_t> pixels;
  VkShaderModule modules[2] = {};
  const char* names[2] = {p.vertex_shader, p.fragment_shader};
  for (int i = 0; i < 2; ++i) {
    std::vector<uint32_t> code = load_spirv(names[i]);
    EXPECT_FALSE(code.empty()) << names[i];
    if (code.empty()) return pixels;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &modules[i]));
  }
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  VkPipelineLayout layout = VK_NULL_HANDLE;
  EXPECT_EQ(VK_SUCCESS, vkCreatePipelineLayout(device_, &plci, nullptr, &layout));

  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, modules[0], "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, modules[1],
       "main"}};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO,
                                          p.vertex_input_next, 0, uint32_t(p.bindings.size()), p.bindings.data(),
                                          uint32_t(p.attributes.size()), p.attributes.data()};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = p.topology;
  ia.primitiveRestartEnable = p.primitive_restart;
  VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
  VkRect2D scissor{{0, 0}, {kSize, kSize}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                       &viewport, 1, &scissor};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
                                            p.rasterization_next};
  rs.depthClampEnable = p.depth_clamp;
  rs.polygonMode = p.polygon_mode;
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &p.blend;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = 1;
  ri.pColorAttachmentFormats = &format;
  VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  gp.stageCount = 2;
  gp.pStages = stages;
  gp.pVertexInputState = &vi;
  gp.pInputAssemblyState = &ia;
  gp.pViewportState = &vp;
  gp.pRasterizationState = &rs;
  gp.pMultisampleState = &ms;
  gp.pColorBlendState = &cb;
  gp.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkResult r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &pipeline);
  EXPECT_EQ(VK_SUCCESS, r);

  if (r == VK_SUCCESS) {
    TestImage color = make_image_2d(format, kSize, kSize,
                                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = color.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, &view));
    std::vector<TestBuffer> vbufs;
    for (const std::vector<uint8_t>& data : d.vertex_data) {
      TestBuffer b = make_buffer(data.size() ? data.size() : 16, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
      std::memcpy(b.data, data.data(), data.size());
      vbufs.push_back(b);
    }
    TestBuffer ibuf{};
    if (!d.indices.empty()) {
      ibuf = make_buffer(d.indices.size(), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
      std::memcpy(ibuf.data, d.indices.data(), d.indices.size());
    }
    TestBuffer out = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);

    VkCommandBuffer cmd = begin_commands();
    mosaic_test::begin_color_rendering(cmd, color.image, view, kSize, {{d.clear[0], d.clear[1], d.clear[2], d.clear[3]}});
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    std::vector<VkBuffer> handles;
    std::vector<VkDeviceSize> offsets(vbufs.size(), 0);
    for (const TestBuffer& v : vbufs) handles.push_back(v.buffer);
    if (!handles.empty()) vkCmdBindVertexBuffers(cmd, 0, uint32_t(handles.size()), handles.data(), offsets.data());
    if (!d.indices.empty()) {
      vkCmdBindIndexBuffer(cmd, ibuf.buffer, 0, d.index_type);
      vkCmdDrawIndexed(cmd, d.count, d.instances, 0, 0, d.first_instance);
    } else {
      vkCmdDraw(cmd, d.count, d.instances, 0, d.first_instance);
    }
    mosaic_test::end_color_rendering(cmd, color.image);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {kSize, kSize, 1};
    vkCmdCopyImageToBuffer(cmd, color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
    submit_and_wait(cmd);
    pixels.resize(kSize * kSize);
    std::memcpy(pixels.data(), out.data, pixels.size() * 4);
    vkDestroyImageView(device_, view, nullptr);
  }
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  for (VkShaderModule m : modules) vkDestroyShaderModule(device_, m, nullptr);
  return pixels;
}

}  // namespace mosaic_test
