// Render passes and framebuffers. Both vkCreateRenderPass forms become one
// RenderPass; dynamic rendering (vkCmdBeginRendering) builds a one-subpass pass
// instance of the same shape at execution time.
#pragma once
#include <vector>

#include "icd/device.h"

namespace mosaic {

struct ImageView;

struct PassAttachment {
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_LOAD, stencil_load = VK_ATTACHMENT_LOAD_OP_LOAD;
  VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE, stencil_store = VK_ATTACHMENT_STORE_OP_STORE;
  uint32_t first_use = UINT32_MAX, last_use = 0;  // subpass indices, for load and store ops
};

inline constexpr uint32_t kUnusedAttachment = VK_ATTACHMENT_UNUSED;

struct Subpass {
  std::vector<uint32_t> color;    // attachment index per colour location, or kUnusedAttachment
  std::vector<uint32_t> resolve;  // empty, or one per colour location
  std::vector<uint32_t> input;
  uint32_t depth_stencil = kUnusedAttachment;
  uint32_t depth_stencil_resolve = kUnusedAttachment;
  VkResolveModeFlagBits depth_resolve_mode = VK_RESOLVE_MODE_NONE, stencil_resolve_mode = VK_RESOLVE_MODE_NONE;
  uint32_t view_mask = 0;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
};

struct RenderPass : Object {
  RenderPass() : Object(VK_OBJECT_TYPE_RENDER_PASS) {}
  std::vector<PassAttachment> attachments;
  std::vector<Subpass> subpasses;
};

struct Framebuffer : Object {
  Framebuffer() : Object(VK_OBJECT_TYPE_FRAMEBUFFER) {}
  std::vector<ImageView*> attachments;  // empty for imageless framebuffers
  bool imageless = false;
  uint32_t width = 0, height = 0, layers = 1;
};

}  // namespace mosaic
