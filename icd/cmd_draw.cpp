// The draw commands: vkCmdDraw, DrawIndexed, their Indirect and IndirectCount
// forms. Each builds a raster::DrawCall from the bound buffers and hands it,
// with the current draw state, to the subpass's Renderer (one per view under
// multiview).
#include <cstring>

#include "icd/bound_resources.h"
#include "icd/command_buffer.h"
#include "icd/pipeline.h"
#include "icd/resource.h"

using namespace mosaic;

namespace {

struct DrawArgs {
  uint32_t count, instance_count, first;
  int32_t vertex_offset;
  uint32_t first_instance;
  uint32_t draw_index = 0;  // within a multi-draw
};

void run_draw(ExecContext& ctx, const DrawArgs& a, bool indexed) {
  if (ctx.view_count == 0 || !ctx.graphics_pipeline || ctx.discarding || a.count == 0 || a.instance_count == 0) return;
  auto res = std::make_unique<ResolvedResources>();
  res->build(ctx.push_constants, ctx.graphics_descriptors, *ctx.device);
  raster::DrawState& s = ctx.draw_state;
  s.resources = &res->res;
  s.query_slot = draw_query_slot(ctx);
  raster::DrawCall call;
  for (uint32_t b = 0; b < s.binding_count; ++b) {
    const BoundBuffer& vb = ctx.vertex_buffers[b];
    call.vertex_buffers[b] = vb.buffer ? vb.buffer->data + vb.offset : nullptr;
    call.vertex_buffer_sizes[b] = vb.buffer ? vb.size : 0;
    // robustBufferAccess2: an attribute is out of bounds past the last whole
    // stride of the range (the spec's vertex input address rule).
    const uint32_t stride = s.bindings[b].stride;
    if (ctx.device->robust_buffer_access2 && stride) call.vertex_buffer_sizes[b] -= call.vertex_buffer_sizes[b] % stride;
  }
  if (indexed) {
    const BoundBuffer& ib = ctx.index_buffer;
    if (!ib.buffer) return;
    call.index_buffer = ib.buffer->data + ib.offset;
    call.index_size = ctx.index_type == VK_INDEX_TYPE_UINT16 ? 2 : ctx.index_type == VK_INDEX_TYPE_UINT8_EXT ? 1 : 4;
  }
  call.count = a.count;
  call.instance_count = a.instance_count;
  call.first = a.first;
  call.vertex_offset = a.vertex_offset;
  call.first_instance = a.first_instance;
  call.draw_index = a.draw_index;
  // Multiview: the draw runs once per view, each into its view's layer.
  for (uint32_t k = 0; k < ctx.view_count; ++k) {
    s.view_index = ctx.view_index[k];
    ctx.renderers[k]->draw(s, call);
  }
  ctx.draw_resources.push_back(std::move(res));
}

struct CmdDraw : Cmd {
  DrawArgs args;
  bool indexed;
  void run(ExecContext& ctx) const { run_draw(ctx, args, indexed); }
};

// Indirect draws read their parameters when they execute; the count form reads
// the draw count from a second buffer.
struct CmdDrawIndirect : Cmd {
  const Buffer* buffer;
  VkDeviceSize offset;
  uint32_t draw_count, stride;
  const Buffer* count_buffer;
  VkDeviceSize count_offset;
  bool indexed;
  void run(ExecContext& ctx) const {
    uint32_t n = draw_count;
    if (count_buffer) {
      uint32_t c;
      std::memcpy(&c, count_buffer->data + count_offset, 4);
      n = std::min(n, c);
    }
    for (uint32_t i = 0; i < n; ++i) {
      const uint8_t* p = buffer->data + offset + VkDeviceSize(i) * stride;
      DrawArgs a;
      if (indexed) {
        VkDrawIndexedIndirectCommand c;
        std::memcpy(&c, p, sizeof(c));
        a = {c.indexCount, c.instanceCount, c.firstIndex, c.vertexOffset, c.firstInstance};
      } else {
        VkDrawIndirectCommand c;
        std::memcpy(&c, p, sizeof(c));
        a = {c.vertexCount, c.instanceCount, c.firstVertex, 0, c.firstInstance};
      }
      a.draw_index = i;
      run_draw(ctx, a, indexed);
    }
  }
};

void record_draw(VkCommandBuffer cb, const DrawArgs& a, bool indexed) {
  auto* c = record<CmdDraw>(cmd_buffer(cb));
  if (!c) return;
  c->args = a;
  c->indexed = indexed;
}

void record_indirect(VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset, uint32_t count, uint32_t stride,
                     VkBuffer count_buffer, VkDeviceSize count_offset, bool indexed) {
  auto* c = record<CmdDrawIndirect>(cmd_buffer(cb));
  if (!c) return;
  c->buffer = from_handle<Buffer>(buffer);
  c->offset = offset;
  c->draw_count = count;
  c->stride = stride;
  c->count_buffer = from_handle<Buffer>(count_buffer);
  c->count_offset = count_offset;
  c->indexed = indexed;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDraw(VkCommandBuffer cb, uint32_t vertexCount, uint32_t instanceCount,
                                          uint32_t firstVertex, uint32_t firstInstance) {
  record_draw(cb, {vertexCount, instanceCount, firstVertex, 0, firstInstance}, false);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDrawIndexed(VkCommandBuffer cb, uint32_t indexCount, uint32_t instanceCount,
                                                 uint32_t firstIndex, int32_t vertexOffset, uint32_t firstInstance) {
  record_draw(cb, {indexCount, instanceCount, firstIndex, vertexOffset, firstInstance}, true);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDrawIndirect(VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset,
                                                  uint32_t drawCount, uint32_t stride) {
  record_indirect(cb, buffer, offset, drawCount, stride, VK_NULL_HANDLE, 0, false);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDrawIndexedIndirect(VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset,
                                                         uint32_t drawCount, uint32_t stride) {
  record_indirect(cb, buffer, offset, drawCount, stride, VK_NULL_HANDLE, 0, true);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDrawIndirectCount(VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset,
                                                       VkBuffer countBuffer, VkDeviceSize countOffset,
                                                       uint32_t maxDrawCount, uint32_t stride) {
  record_indirect(cb, buffer, offset, maxDrawCount, stride, countBuffer, countOffset, false);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDrawIndexedIndirectCount(VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset,
                                                              VkBuffer countBuffer, VkDeviceSize countOffset,
                                                              uint32_t maxDrawCount, uint32_t stride) {
  record_indirect(cb, buffer, offset, maxDrawCount, stride, countBuffer, countOffset, true);
}
