// Binding pipelines, descriptor sets, push constants, vertex and index buffers.
#include <cstring>

#include "icd/command_buffer.h"
#include "icd/descriptor.h"
#include "icd/dynamic_state.h"
#include "icd/pipeline.h"
#include "icd/resource.h"

using namespace mosaic;

namespace {

struct CmdBindPipeline : Cmd {
  const Pipeline* pipeline;
  void run(ExecContext& ctx) const {
    if (pipeline->bind_point == VK_PIPELINE_BIND_POINT_COMPUTE) {
      ctx.compute_pipeline = pipeline;
      return;
    }
    // The pipeline's static state replaces the current one; its dynamic groups
    // keep what vkCmdSet* gave them.
    ctx.graphics_pipeline = pipeline;
    raster::DrawState current = ctx.draw_state;
    ctx.draw_state = pipeline->state;
    copy_dynamic(pipeline->dynamic_mask, current, ctx.draw_state);
  }
};

struct CmdBindDescriptorSets : Cmd {
  VkPipelineBindPoint bind_point;
  uint32_t first_set, count;
  const DescriptorSet* const* sets;
  const uint32_t* dynamic_offsets;  // in set order, then binding order
  void run(ExecContext& ctx) const {
    BoundDescriptors& b =
        bind_point == VK_PIPELINE_BIND_POINT_COMPUTE ? ctx.compute_descriptors : ctx.graphics_descriptors;
    uint32_t next = 0;
    for (uint32_t i = 0; i < count; ++i) {
      const DescriptorSet* s = sets[i];
      b.sets[first_set + i] = s;
      if (!s) continue;
      for (uint32_t k = 0; k < s->dynamic_count && k < BoundDescriptors::kMaxDynamic; ++k)
        b.dynamic_offsets[first_set + i][k] = dynamic_offsets[next++];
    }
  }
};

struct CmdPushConstants : Cmd {
  uint32_t offset, size;
  const uint8_t* bytes;
  void run(ExecContext& ctx) const { std::memcpy(ctx.push_constants + offset, bytes, size); }
};

struct CmdBindVertexBuffers : Cmd {
  uint32_t first, count;
  const BoundBuffer* buffers;
  const VkDeviceSize* strides;  // null unless vkCmdBindVertexBuffers2 gave strides
  void run(ExecContext& ctx) const {
    for (uint32_t i = 0; i < count; ++i) {
      ctx.vertex_buffers[first + i] = buffers[i];
      if (strides) ctx.draw_state.bindings[first + i].stride = uint32_t(strides[i]);
    }
  }
};

struct CmdBindIndexBuffer : Cmd {
  BoundBuffer buffer;
  VkIndexType type;
  void run(ExecContext& ctx) const {
    ctx.index_buffer = buffer;
    ctx.index_type = type;
  }
};

void record_vertex_buffers(VkCommandBuffer commandBuffer, uint32_t first, uint32_t count, const VkBuffer* pBuffers,
                           const VkDeviceSize* pOffsets, const VkDeviceSize* pSizes, const VkDeviceSize* pStrides) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  if (first + count > raster::kMaxVertexBindings) return;
  auto* bufs = static_cast<BoundBuffer*>(cb->arena.alloc(sizeof(BoundBuffer) * count, alignof(BoundBuffer)));
  const VkDeviceSize* strides = pStrides ? cb->copy_array(pStrides, count) : nullptr;
  if (!bufs || (pStrides && !strides)) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return;
  }
  for (uint32_t i = 0; i < count; ++i) {
    const Buffer* b = from_handle<Buffer>(pBuffers[i]);
    VkDeviceSize whole = b ? b->size - pOffsets[i] : 0;  // null buffers (robustness2) read zeros
    VkDeviceSize size = (pSizes && pSizes[i] != VK_WHOLE_SIZE) ? pSizes[i] : whole;
    bufs[i] = {b, pOffsets[i], size};
  }
  auto* c = record<CmdBindVertexBuffers>(cb);
  if (!c) return;
  c->first = first;
  c->count = count;
  c->buffers = bufs;
  c->strides = strides;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBindVertexBuffers(VkCommandBuffer cb, uint32_t first, uint32_t count,
                                                       const VkBuffer* pBuffers, const VkDeviceSize* pOffsets) {
  record_vertex_buffers(cb, first, count, pBuffers, pOffsets, nullptr, nullptr);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBindVertexBuffers2(VkCommandBuffer cb, uint32_t first, uint32_t count,
                                                        const VkBuffer* pBuffers, const VkDeviceSize* pOffsets,
                                                        const VkDeviceSize* pSizes, const VkDeviceSize* pStrides) {
  record_vertex_buffers(cb, first, count, pBuffers, pOffsets, pSizes, pStrides);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBindIndexBuffer(VkCommandBuffer commandBuffer, VkBuffer buffer,
                                                     VkDeviceSize offset, VkIndexType type) {
  auto* c = record<CmdBindIndexBuffer>(cmd_buffer(commandBuffer));
  if (!c) return;
  const Buffer* b = from_handle<Buffer>(buffer);
  c->buffer = {b, offset, b ? b->size - offset : 0};
  c->type = type;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBindPipeline(VkCommandBuffer commandBuffer, VkPipelineBindPoint,
                                                  VkPipeline pipeline) {
  const Pipeline* p = from_handle<Pipeline>(pipeline);
  if (!p) return;
  // A pipeline library is not a pipeline one can draw with (invalid usage): binding it does nothing.
  if (p->is_library) {
    if (debug_enabled()) debug_message("vkCmdBindPipeline: a pipeline library cannot be bound; ignored");
    return;
  }
  auto* c = record<CmdBindPipeline>(cmd_buffer(commandBuffer));
  if (c) c->pipeline = p;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBindDescriptorSets(VkCommandBuffer commandBuffer, VkPipelineBindPoint bindPoint,
                                                        VkPipelineLayout, uint32_t firstSet, uint32_t count,
                                                        const VkDescriptorSet* pSets, uint32_t dynamicCount,
                                                        const uint32_t* pDynamicOffsets) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const auto* sets = cb->copy_array(reinterpret_cast<const DescriptorSet* const*>(pSets), count);
  const uint32_t* offsets = cb->copy_array(pDynamicOffsets, dynamicCount);
  if ((count && !sets) || (dynamicCount && !offsets)) return;
  auto* c = record<CmdBindDescriptorSets>(cb);
  if (!c) return;
  c->bind_point = bindPoint;
  c->first_set = firstSet;
  c->count = count;
  c->sets = sets;
  c->dynamic_offsets = offsets;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdPushConstants(VkCommandBuffer commandBuffer, VkPipelineLayout, VkShaderStageFlags,
                                                   uint32_t offset, uint32_t size, const void* pValues) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const uint8_t* bytes = cb->copy_array(static_cast<const uint8_t*>(pValues), size);
  if (!bytes) return;
  auto* c = record<CmdPushConstants>(cb);
  if (!c) return;
  c->offset = offset;
  c->size = size;
  c->bytes = bytes;
}

