// Render pass instances: vkCmdBeginRenderPass(2) / NextSubpass / End, dynamic
// rendering (vkCmdBeginRendering), and vkCmdClearAttachments. Each subpass is
// one Renderer pass (one per view under multiview: begin_render_pass):
// begin() with the subpass's attachments, end() flushes.
#include <cstring>

#include "icd/bound_resources.h"
#include "icd/command_buffer.h"
#include "icd/render_pass.h"
#include "icd/resource.h"

using namespace mosaic;

namespace {

raster::LoadOp load_op(VkAttachmentLoadOp op) {
  switch (op) {
    case VK_ATTACHMENT_LOAD_OP_CLEAR: return raster::LoadOp::Clear;
    case VK_ATTACHMENT_LOAD_OP_DONT_CARE: return raster::LoadOp::DontCare;
    default: return raster::LoadOp::Load;
  }
}

raster::StoreOp store_op(VkAttachmentStoreOp op) {
  return op == VK_ATTACHMENT_STORE_OP_DONT_CARE ? raster::StoreOp::DontCare : raster::StoreOp::Store;
}

// A surface over the view's first mip level and its layers, in the view's format.
// A 2D-array view of a 3D image has the depth slices as its layers.
raster::Surface view_surface(const ImageView* v, VkImageAspectFlags aspect) {
  const bool slices = v->image->type == VK_IMAGE_TYPE_3D && v->view_type != VK_IMAGE_VIEW_TYPE_3D;
  raster::Surface s = v->image->surface(aspect, v->range.baseMipLevel, slices ? 0 : v->range.baseArrayLayer);
  if (aspect == VK_IMAGE_ASPECT_COLOR_BIT) s.format = raster::FormatId(v->format);
  if (slices) {
    s.base += v->range.baseArrayLayer * s.slice_pitch;
    s.layer_pitch = s.slice_pitch;
    s.depth = 1;
  }
  s.layers = v->range.layerCount;
  return s;
}

raster::TexelValue clear_color(const VkClearValue& c) {
  raster::TexelValue v;
  std::memcpy(&v, &c.color, sizeof(v));
  return v;
}

void set_area(raster::RenderTarget& t, const VkRect2D& a) {
  t.area_x = a.offset.x;
  t.area_y = a.offset.y;
  t.area_width = a.extent.width;
  t.area_height = a.extent.height;
}

// Attachments of the current subpass of a render pass object.
void subpass_target(const PassInstance& p, raster::RenderTarget& t) {
  const Subpass& sp = p.pass->subpasses[p.subpass];
  set_area(t, p.area);
  t.samples = uint32_t(sp.samples);
  t.layer_count = sp.view_mask ? 1 : p.layers;  // begin_render_pass bounds it by the attachments' layers
  t.color_count = uint32_t(sp.color.size());
  for (uint32_t i = 0; i < sp.color.size(); ++i) {
    uint32_t a = sp.color[i];
    if (a == kUnusedAttachment) continue;
    const PassAttachment& pa = p.pass->attachments[a];
    raster::Attachment& ta = t.color[i];
    ta.surface = view_surface(p.views[a], VK_IMAGE_ASPECT_COLOR_BIT);
    ta.load = pa.first_use == p.subpass ? load_op(pa.load) : raster::LoadOp::Load;
    ta.store = pa.last_use == p.subpass ? store_op(pa.store) : raster::StoreOp::Store;
    ta.clear = clear_color(p.clears[a]);
    if (i < sp.resolve.size() && sp.resolve[i] != kUnusedAttachment)
      ta.resolve = view_surface(p.views[sp.resolve[i]], VK_IMAGE_ASPECT_COLOR_BIT);
  }
  if (sp.depth_stencil != kUnusedAttachment) {
    uint32_t a = sp.depth_stencil;
    const PassAttachment& pa = p.pass->attachments[a];
    const ImageView* v = p.views[a];
    bool first = pa.first_use == p.subpass, last = pa.last_use == p.subpass;
    if (v->image->plane(VK_IMAGE_ASPECT_DEPTH_BIT)) {
      t.depth.surface = view_surface(v, VK_IMAGE_ASPECT_DEPTH_BIT);
      t.depth.load = first ? load_op(pa.load) : raster::LoadOp::Load;
      t.depth.store = last ? store_op(pa.store) : raster::StoreOp::Store;
    }
    if (v->image->plane(VK_IMAGE_ASPECT_STENCIL_BIT)) {
      t.stencil.surface = view_surface(v, VK_IMAGE_ASPECT_STENCIL_BIT);
      t.stencil.load = first ? load_op(pa.stencil_load) : raster::LoadOp::Load;
      t.stencil.store = last ? store_op(pa.stencil_store) : raster::StoreOp::Store;
    }
    t.clear_depth = p.clears[a].depthStencil.depth;
    t.clear_stencil = p.clears[a].depthStencil.stencil;
  }
}

void begin_subpass(ExecContext& ctx) {
  raster::RenderTarget t;
  subpass_target(ctx.pass, t);
  ctx.pass.view_mask = ctx.pass.pass->subpasses[ctx.pass.subpass].view_mask;
  begin_render_pass(ctx, t, ctx.pass.view_mask);
}

struct CmdBeginRenderPass : Cmd {
  const RenderPass* pass;
  const ImageView* const* views;
  uint32_t view_count;
  VkRect2D area;
  const VkClearValue* clears;
  uint32_t clear_count;
  uint32_t layers;  // the framebuffer's
  void run(ExecContext& ctx) const {
    PassInstance& p = ctx.pass;
    p = PassInstance{};
    p.pass = pass;
    p.layers = layers;
    p.attachment_count = std::min<uint32_t>(view_count, 16);
    for (uint32_t i = 0; i < p.attachment_count; ++i) p.views[i] = views[i];
    for (uint32_t i = 0; i < clear_count && i < 16; ++i) p.clears[i] = clears[i];
    p.area = area;
    begin_subpass(ctx);
  }
};

struct CmdNextSubpass : Cmd {
  void run(ExecContext& ctx) const {
    if (!ctx.pass.pass || ctx.pass.subpass + 1 >= ctx.pass.pass->subpasses.size()) return;
    end_render_pass(ctx);
    ++ctx.pass.subpass;
    begin_subpass(ctx);
  }
};

struct CmdEndRenderPass : Cmd {
  void run(ExecContext& ctx) const {
    if (!ctx.pass.pass && !ctx.pass.dynamic_rendering) return;
    end_render_pass(ctx);
    ctx.pass = PassInstance{};
  }
};

// Dynamic rendering: the target is built at record time except for nothing
// that can change later (views and their images are fixed by then).
struct CmdBeginRendering : Cmd {
  raster::RenderTarget target;
  uint32_t view_mask;
  void run(ExecContext& ctx) const {
    ctx.pass = PassInstance{};
    ctx.pass.dynamic_rendering = true;
    ctx.pass.view_mask = view_mask;
    begin_render_pass(ctx, target, view_mask);
  }
};

raster::Attachment rendering_attachment(const VkRenderingAttachmentInfo& a, VkImageAspectFlags aspect, bool resuming) {
  raster::Attachment t;
  const ImageView* v = from_handle<ImageView>(a.imageView);
  if (!v) return t;
  t.surface = view_surface(v, aspect);
  t.load = resuming ? raster::LoadOp::Load : load_op(a.loadOp);
  t.store = store_op(a.storeOp);
  if (aspect == VK_IMAGE_ASPECT_COLOR_BIT) t.clear = clear_color(a.clearValue);
  if (a.resolveMode != VK_RESOLVE_MODE_NONE && a.resolveImageView)
    t.resolve = view_surface(from_handle<ImageView>(a.resolveImageView), aspect);
  return t;
}

struct CmdClearAttachments : Cmd {
  const VkClearAttachment* attachments;
  uint32_t attachment_count;
  const VkClearRect* rects;
  uint32_t rect_count;
  // Under multiview the clear applies to every view (the rectangles' layers are 0..1 then);
  // else to the rectangles' layers of the (maybe layered) pass.
  void run(ExecContext& ctx) const {
    if (ctx.discarding) return;
    for (uint32_t k = 0; k < ctx.view_count; ++k) clear_view(*ctx.renderers[k], ctx.pass.view_mask != 0);
  }
  void clear_view(raster::Renderer& renderer, bool multiview) const {
    for (uint32_t r = 0; r < rect_count; ++r) {
      const VkRect2D& rc = rects[r].rect;
      raster::Rect rect{rc.offset.x, rc.offset.y, rc.extent.width, rc.extent.height};
      const uint32_t base = multiview ? 0 : rects[r].baseArrayLayer, count = multiview ? 1 : rects[r].layerCount;
      for (uint32_t i = 0; i < attachment_count; ++i) {
        const VkClearAttachment& a = attachments[i];
        if (a.aspectMask & VK_IMAGE_ASPECT_COLOR_BIT)
          renderer.clear_color(a.colorAttachment, clear_color(a.clearValue), rect, base, count);
        bool d = a.aspectMask & VK_IMAGE_ASPECT_DEPTH_BIT, s = a.aspectMask & VK_IMAGE_ASPECT_STENCIL_BIT;
        if (d || s)
          renderer.clear_depth_stencil(d, a.clearValue.depthStencil.depth, s, a.clearValue.depthStencil.stencil,
                                       rect, base, count);
      }
    }
  }
};

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBeginRenderPass2(VkCommandBuffer commandBuffer,
                                                      const VkRenderPassBeginInfo* pBegin,
                                                      const VkSubpassBeginInfo*) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const Framebuffer* fb = from_handle<Framebuffer>(pBegin->framebuffer);
  const ImageView* const* views = nullptr;
  uint32_t count = 0;
  if (auto* ai = find_in_chain<VkRenderPassAttachmentBeginInfo>(pBegin->pNext,
                                                                VK_STRUCTURE_TYPE_RENDER_PASS_ATTACHMENT_BEGIN_INFO)) {
    count = ai->attachmentCount;
    views = cb->copy_array(reinterpret_cast<const ImageView* const*>(ai->pAttachments), count);
  } else {
    count = uint32_t(fb->attachments.size());
    views = cb->copy_array(const_cast<const ImageView* const*>(fb->attachments.data()), count);
  }
  const VkClearValue* clears = cb->copy_array(pBegin->pClearValues, pBegin->clearValueCount);
  if ((count && !views) || (pBegin->clearValueCount && !clears)) return;
  auto* c = record<CmdBeginRenderPass>(cb);
  if (!c) return;
  c->pass = from_handle<RenderPass>(pBegin->renderPass);
  c->views = views;
  c->view_count = count;
  c->area = pBegin->renderArea;
  c->clears = clears;
  c->clear_count = pBegin->clearValueCount;
  c->layers = fb ? fb->layers : 1;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBeginRenderPass(VkCommandBuffer cb, const VkRenderPassBeginInfo* pBegin,
                                                     VkSubpassContents) {
  mosaic_CmdBeginRenderPass2(cb, pBegin, nullptr);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdNextSubpass2(VkCommandBuffer cb, const VkSubpassBeginInfo*,
                                                  const VkSubpassEndInfo*) {
  record<CmdNextSubpass>(cmd_buffer(cb));
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdNextSubpass(VkCommandBuffer cb, VkSubpassContents) {
  record<CmdNextSubpass>(cmd_buffer(cb));
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdEndRenderPass2(VkCommandBuffer cb, const VkSubpassEndInfo*) {
  record<CmdEndRenderPass>(cmd_buffer(cb));
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdEndRenderPass(VkCommandBuffer cb) { record<CmdEndRenderPass>(cmd_buffer(cb)); }

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBeginRendering(VkCommandBuffer commandBuffer, const VkRenderingInfo* pInfo) {
  auto* c = record<CmdBeginRendering>(cmd_buffer(commandBuffer));
  if (!c) return;
  bool resuming = pInfo->flags & VK_RENDERING_RESUMING_BIT;
  c->view_mask = pInfo->viewMask;
  raster::RenderTarget& t = c->target;
  t = raster::RenderTarget{};
  set_area(t, pInfo->renderArea);
  t.layer_count = pInfo->viewMask ? 1 : pInfo->layerCount;
  t.color_count = std::min<uint32_t>(pInfo->colorAttachmentCount, raster::kMaxColorAttachments);
  for (uint32_t i = 0; i < t.color_count; ++i) {
    t.color[i] = rendering_attachment(pInfo->pColorAttachments[i], VK_IMAGE_ASPECT_COLOR_BIT, resuming);
    if (t.color[i].surface.base) t.samples = t.color[i].surface.samples;
  }
  if (const VkRenderingAttachmentInfo* d = pInfo->pDepthAttachment) {
    t.depth = rendering_attachment(*d, VK_IMAGE_ASPECT_DEPTH_BIT, resuming);
    t.clear_depth = d->clearValue.depthStencil.depth;
    if (t.depth.surface.base) t.samples = t.depth.surface.samples;
  }
  if (const VkRenderingAttachmentInfo* s = pInfo->pStencilAttachment) {
    t.stencil = rendering_attachment(*s, VK_IMAGE_ASPECT_STENCIL_BIT, resuming);
    t.clear_stencil = s->clearValue.depthStencil.stencil;
  }
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdEndRendering(VkCommandBuffer cb) { record<CmdEndRenderPass>(cmd_buffer(cb)); }

VKAPI_ATTR void VKAPI_CALL mosaic_CmdClearAttachments(VkCommandBuffer commandBuffer, uint32_t attachmentCount,
                                                      const VkClearAttachment* pAttachments, uint32_t rectCount,
                                                      const VkClearRect* pRects) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const VkClearAttachment* atts = cb->copy_array(pAttachments, attachmentCount);
  const VkClearRect* rects = cb->copy_array(pRects, rectCount);
  if ((attachmentCount && !atts) || (rectCount && !rects)) return;
  auto* c = record<CmdClearAttachments>(cb);
  if (!c) return;
  c->attachments = atts;
  c->attachment_count = attachmentCount;
  c->rects = rects;
  c->rect_count = rectCount;
}
