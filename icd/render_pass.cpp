// vkCreateRenderPass(2), vkCreateFramebuffer and the render-area granularity.
#include "icd/render_pass.h"

using namespace mosaic;

namespace {

uint32_t ref_index(const VkAttachmentReference2& r) { return r.attachment; }

// Records in which subpasses each attachment is used, for its load and store ops.
void note_use(RenderPass* rp, uint32_t attachment, uint32_t subpass) {
  if (attachment == kUnusedAttachment || attachment >= rp->attachments.size()) return;
  PassAttachment& a = rp->attachments[attachment];
  a.first_use = std::min(a.first_use, subpass);
  a.last_use = std::max(a.last_use, subpass);
}

VkResult build(RenderPass* rp, const VkRenderPassCreateInfo2& ci) {
  rp->attachments.resize(ci.attachmentCount);
  for (uint32_t i = 0; i < ci.attachmentCount; ++i) {
    const VkAttachmentDescription2& d = ci.pAttachments[i];
    PassAttachment& a = rp->attachments[i];
    a.format = d.format;
    a.samples = d.samples;
    a.load = d.loadOp;
    a.store = d.storeOp;
    a.stencil_load = d.stencilLoadOp;
    a.stencil_store = d.stencilStoreOp;
  }
  rp->subpasses.resize(ci.subpassCount);
  for (uint32_t s = 0; s < ci.subpassCount; ++s) {
    const VkSubpassDescription2& d = ci.pSubpasses[s];
    Subpass& sp = rp->subpasses[s];
    for (uint32_t k = 0; k < d.colorAttachmentCount; ++k) {
      sp.color.push_back(ref_index(d.pColorAttachments[k]));
      note_use(rp, sp.color.back(), s);
      if (d.pResolveAttachments) {
        sp.resolve.push_back(ref_index(d.pResolveAttachments[k]));
        note_use(rp, sp.resolve.back(), s);
      }
    }
    for (uint32_t k = 0; k < d.inputAttachmentCount; ++k) {
      sp.input.push_back(ref_index(d.pInputAttachments[k]));
      note_use(rp, sp.input.back(), s);
    }
    if (d.pDepthStencilAttachment) {
      sp.depth_stencil = ref_index(*d.pDepthStencilAttachment);
      note_use(rp, sp.depth_stencil, s);
    }
    if (auto* r = find_in_chain<VkSubpassDescriptionDepthStencilResolve>(
            d.pNext, VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_DEPTH_STENCIL_RESOLVE)) {
      if (r->pDepthStencilResolveAttachment) {
        sp.depth_stencil_resolve = r->pDepthStencilResolveAttachment->attachment;
        note_use(rp, sp.depth_stencil_resolve, s);
      }
      sp.depth_resolve_mode = r->depthResolveMode;
      sp.stencil_resolve_mode = r->stencilResolveMode;
    }
    for (uint32_t k = 0; k < d.preserveAttachmentCount; ++k) note_use(rp, d.pPreserveAttachments[k], s);
    sp.view_mask = d.viewMask;
    for (uint32_t a : sp.color)
      if (a != kUnusedAttachment) sp.samples = rp->attachments[a].samples;
    if (sp.depth_stencil != kUnusedAttachment) sp.samples = rp->attachments[sp.depth_stencil].samples;
  }
  return VK_SUCCESS;
}

VkResult create(VkDevice device, const VkRenderPassCreateInfo2& ci, const VkAllocationCallbacks* pAllocator,
                VkRenderPass* pRenderPass) {
  RenderPass* rp;
  if (VkResult r = create_object(device, pAllocator, &rp)) return r;
  VkResult r;
  try {
    r = build(rp, ci);
  } catch (const std::bad_alloc&) {
    r = VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  if (r != VK_SUCCESS) {
    destroy_object(rp, pAllocator);
    return r;
  }
  *pRenderPass = to_handle<VkRenderPass>(rp);
  return VK_SUCCESS;
}

VkAttachmentReference2 to2(const VkAttachmentReference& r) {
  return {VK_STRUCTURE_TYPE_ATTACHMENT_REFERENCE_2, nullptr, r.attachment, r.layout, 0};
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateRenderPass2(VkDevice device, const VkRenderPassCreateInfo2* pCreateInfo,
                                                        const VkAllocationCallbacks* pAllocator,
                                                        VkRenderPass* pRenderPass) {
  return create(device, *pCreateInfo, pAllocator, pRenderPass);
}

// The 1.0 form is converted to the 2 structures (the references live on the stack).
VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateRenderPass(VkDevice device, const VkRenderPassCreateInfo* ci,
                                                       const VkAllocationCallbacks* pAllocator,
                                                       VkRenderPass* pRenderPass) {
  try {
    std::vector<VkAttachmentDescription2> atts(ci->attachmentCount);
    for (uint32_t i = 0; i < ci->attachmentCount; ++i) {
      const VkAttachmentDescription& a = ci->pAttachments[i];
      atts[i] = {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, a.flags, a.format, a.samples, a.loadOp,
                 a.storeOp, a.stencilLoadOp, a.stencilStoreOp, a.initialLayout, a.finalLayout};
    }
    std::vector<std::vector<VkAttachmentReference2>> refs(ci->subpassCount * 4);
    std::vector<VkSubpassDescription2> subs(ci->subpassCount);
    // Multiview: the view masks. View offsets and correlation masks are hints
    // for tiling GPUs; every view here is its own pass anyway.
    auto* mv = find_in_chain<VkRenderPassMultiviewCreateInfo>(ci->pNext,
                                                              VK_STRUCTURE_TYPE_RENDER_PASS_MULTIVIEW_CREATE_INFO);
    bool masks = mv && mv->subpassCount == ci->subpassCount && mv->pViewMasks;
    for (uint32_t s = 0; s < ci->subpassCount; ++s) {
      const VkSubpassDescription& d = ci->pSubpasses[s];
      auto& color = refs[s * 4], &resolve = refs[s * 4 + 1], &input = refs[s * 4 + 2], &ds = refs[s * 4 + 3];
      for (uint32_t k = 0; k < d.colorAttachmentCount; ++k) {
        color.push_back(to2(d.pColorAttachments[k]));
        if (d.pResolveAttachments) resolve.push_back(to2(d.pResolveAttachments[k]));
      }
      for (uint32_t k = 0; k < d.inputAttachmentCount; ++k) input.push_back(to2(d.pInputAttachments[k]));
      if (d.pDepthStencilAttachment) ds.push_back(to2(*d.pDepthStencilAttachment));
      subs[s] = {VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2, nullptr, d.flags, d.pipelineBindPoint,
                 masks ? mv->pViewMasks[s] : 0u,
                 d.inputAttachmentCount, input.data(), d.colorAttachmentCount, color.data(),
                 d.pResolveAttachments ? resolve.data() : nullptr, ds.empty() ? nullptr : ds.data(),
                 d.preserveAttachmentCount, d.pPreserveAttachments};
    }
    VkRenderPassCreateInfo2 ci2{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO_2};
    ci2.attachmentCount = ci->attachmentCount;
    ci2.pAttachments = atts.data();
    ci2.subpassCount = ci->subpassCount;
    ci2.pSubpasses = subs.data();
    return create(device, ci2, pAllocator, pRenderPass);
  } catch (const std::bad_alloc&) {
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyRenderPass(VkDevice, VkRenderPass renderPass,
                                                    const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<RenderPass>(renderPass), pAllocator);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetRenderAreaGranularity(VkDevice, VkRenderPass, VkExtent2D* pGranularity) {
  *pGranularity = {1, 1};  // tiles are clipped to any render area at no cost
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateFramebuffer(VkDevice device, const VkFramebufferCreateInfo* pCreateInfo,
                                                        const VkAllocationCallbacks* pAllocator,
                                                        VkFramebuffer* pFramebuffer) {
  Framebuffer* fb;
  if (VkResult r = create_object(device, pAllocator, &fb)) return r;
  fb->width = pCreateInfo->width;
  fb->height = pCreateInfo->height;
  fb->layers = pCreateInfo->layers;
  fb->imageless = pCreateInfo->flags & VK_FRAMEBUFFER_CREATE_IMAGELESS_BIT;
  try {
    if (!fb->imageless)
      for (uint32_t i = 0; i < pCreateInfo->attachmentCount; ++i)
        fb->attachments.push_back(from_handle<ImageView>(pCreateInfo->pAttachments[i]));
  } catch (const std::bad_alloc&) {
    destroy_object(fb, pAllocator);
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  *pFramebuffer = to_handle<VkFramebuffer>(fb);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyFramebuffer(VkDevice, VkFramebuffer framebuffer,
                                                     const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Framebuffer>(framebuffer), pAllocator);
}
