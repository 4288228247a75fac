// The first pass of a two-pass shadow-mapped scene: the scene's geometry drawn
// depth-only from the light into a D32_SFLOAT map, which the main pass samples
// through a depth-compare sampler at set 0 binding 2.
#pragma once
#include <vulkan/vulkan.h>

#include <functional>
#include <string>

#include "tools/render/scene_runner.h"
#include "tools/render/vk_objects.h"

namespace mosaic_tools {

class ShadowMapPass {
 public:
  // The map, its render pass, framebuffer and pipeline (the main pass's vertex
  // input and pipeline layout), and the compare sampler.
  bool create(const Driver& d, const Scene& s, const VkPipelineVertexInputStateCreateInfo& vertex_input,
              VkPipelineLayout layout, std::string& error);
  // Records the pass; `draw` records the scene's draw call with its buffers bound.
  void record(VkCommandBuffer cb, VkPipelineLayout layout, VkDescriptorSet set,
              const std::function<void(VkCommandBuffer)>& draw) const;
  // The map as the main pass reads it.
  VkDescriptorImageInfo descriptor() const;
  void destroy(const Driver& d);
  double pipeline_ms = 0;

 private:
  uint32_t size_ = 0;
  Image map_;
  VkRenderPass pass_ = VK_NULL_HANDLE;
  VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace mosaic_tools
