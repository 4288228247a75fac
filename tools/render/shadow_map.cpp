#include "tools/render/shadow_map.h"

#include <chrono>

namespace mosaic_tools {

namespace {
constexpr VkFormat kMapFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkImageLayout kReadLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL;
}  // namespace

bool ShadowMapPass::create(const Driver& d, const Scene& s, const VkPipelineVertexInputStateCreateInfo& vertex_input,
                           VkPipelineLayout layout, std::string& error) {
  size_ = s.shadow.size;
  map_ = make_image(d, kMapFormat, size_, size_, VK_SAMPLE_COUNT_1_BIT,
                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
  // Cleared to the far plane, stored, and left readable by the main pass's fragment shader.
  VkAttachmentDescription att{0, kMapFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                              VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                              VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, kReadLayout};
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, 0, nullptr, nullptr, &ref, 0, nullptr};
  VkSubpassDependency dep{0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                          VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                          VK_ACCESS_SHADER_READ_BIT, 0};
  VkRenderPassCreateInfo rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, nullptr, 0, 1, &att, 1, &sub, 1, &dep};
  vkCreateRenderPass(d.device, &rpci, nullptr, &pass_);
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass_, 1, &map_.view, size_,
                              size_, 1};
  vkCreateFramebuffer(d.device, &fci, nullptr, &framebuffer_);

  // Nearest compare taps (neither driver reports linear filtering of depth
  // formats; the shader averages taps instead); outside the map everything is
  // lit (depth 1 on the border).
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.magFilter = sci.minFilter = VK_FILTER_NEAREST;
  sci.addressModeU = sci.addressModeV = sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
  sci.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
  sci.compareEnable = VK_TRUE;
  sci.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  vkCreateSampler(d.device, &sci, nullptr, &sampler_);

  // Depth only: no fragment shader, no colour attachment, slope-scaled bias against acne.
  VkShaderModule vs = make_module(d, s.shadow.vertex_spirv);
  VkPipelineShaderStageCreateInfo stage{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                                        VK_SHADER_STAGE_VERTEX_BIT, vs, "main", nullptr};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO, nullptr, 0,
                                            s.topology, VK_FALSE};
  VkViewport viewport{0, 0, float(size_), float(size_), 0, 1};
  VkRect2D scissor{{0, 0}, {size_, size_}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1, &viewport,
                                       1, &scissor};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = VK_CULL_MODE_NONE;
  rs.lineWidth = 1.0f;
  rs.depthBiasEnable = VK_TRUE;
  rs.depthBiasConstantFactor = s.shadow.depth_bias_constant;
  rs.depthBiasSlopeFactor = s.shadow.depth_bias_slope;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = ds.depthWriteEnable = VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  VkGraphicsPipelineCreateInfo gpci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  gpci.stageCount = 1;
  gpci.pStages = &stage;
  gpci.pVertexInputState = &vertex_input;
  gpci.pInputAssemblyState = &ia;
  gpci.pViewportState = &vp;
  gpci.pRasterizationState = &rs;
  gpci.pMultisampleState = &ms;
  gpci.pDepthStencilState = &ds;
  gpci.pColorBlendState = &cb;
  gpci.layout = layout;
  gpci.renderPass = pass_;
  auto t0 = std::chrono::steady_clock::now();
  VkResult r = vkCreateGraphicsPipelines(d.device, VK_NULL_HANDLE, 1, &gpci, nullptr, &pipeline_);
  pipeline_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  vkDestroyShaderModule(d.device, vs, nullptr);
  if (r != VK_SUCCESS || !pipeline_) {
    error = "vkCreateGraphicsPipelines failed for the shadow pass";
    return false;
  }
  return true;
}

void ShadowMapPass::record(VkCommandBuffer cb, VkPipelineLayout layout, VkDescriptorSet set,
                           const std::function<void(VkCommandBuffer)>& draw) const {
  VkClearValue clear{};
  clear.depthStencil = {1.0f, 0};
  VkRenderPassBeginInfo rpbi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass_, framebuffer_,
                             {{0, 0}, {size_, size_}}, 1, &clear};
  vkCmdBeginRenderPass(cb, &rpbi, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  if (set) vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
  draw(cb);
  vkCmdEndRenderPass(cb);
}

VkDescriptorImageInfo ShadowMapPass::descriptor() const { return {sampler_, map_.view, kReadLayout}; }

void ShadowMapPass::destroy(const Driver& d) {
  vkDestroyPipeline(d.device, pipeline_, nullptr);
  vkDestroySampler(d.device, sampler_, nullptr);
  vkDestroyFramebuffer(d.device, framebuffer_, nullptr);
  vkDestroyRenderPass(d.device, pass_, nullptr);
  if (map_.image) mosaic_tools::destroy(d, map_);
}

}  // namespace mosaic_tools
