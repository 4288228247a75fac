// Compute: binding pipelines, descriptor sets and push constants, and the
// dispatch commands, which run the workgroups on the device's workers.
#include <cstring>
#include <vector>

#include "icd/command_buffer.h"
#include "icd/descriptor.h"
#include "icd/pipeline.h"
#include "icd/resource.h"
#include "raster/compute.h"

using namespace mosaic;

namespace {

struct CmdBindPipeline : Cmd {
  const Pipeline* pipeline;
  void run(ExecContext& ctx) const {
    if (pipeline->bind_point == VK_PIPELINE_BIND_POINT_COMPUTE) ctx.compute_pipeline = pipeline;
  }
};

struct CmdBindDescriptorSets : Cmd {
  VkPipelineBindPoint bind_point;
  uint32_t first_set, count;
  const DescriptorSet* const* sets;
  const uint32_t* dynamic_offsets;  // in set order, then binding order
  void run(ExecContext& ctx) const {
    if (bind_point != VK_PIPELINE_BIND_POINT_COMPUTE) return;
    BoundDescriptors& b = ctx.compute_descriptors;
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

// The ABI view of the bound sets, with dynamic offsets applied to copies of the
// dynamic descriptors (the sets themselves stay untouched).
struct ResolvedResources {
  abi::DescriptorSet sets[BoundDescriptors::kMaxSets];
  std::vector<abi::DescriptorBinding> bindings;
  std::vector<abi::Descriptor> elements;
  abi::Resources res;

  void build(const ExecContext& ctx, const BoundDescriptors& b) {
    size_t nb = 0, ne = 0;
    for (const DescriptorSet* s : b.sets)
      if (s && s->dynamic_count) {
        nb += s->binding_count;
        ne += s->element_count;
      }
    bindings.resize(nb);
    elements.resize(ne);
    size_t bi = 0, ei = 0;
    for (uint32_t i = 0; i < BoundDescriptors::kMaxSets; ++i) {
      const DescriptorSet* s = b.sets[i];
      if (!s) {
        sets[i] = {};
        continue;
      }
      if (!s->dynamic_count) {
        sets[i] = s->abi_set();
        continue;
      }
      abi::DescriptorBinding* bind = &bindings[bi];
      abi::Descriptor* elem = &elements[ei];
      std::memcpy(elem, s->elements, sizeof(abi::Descriptor) * s->element_count);
      for (uint32_t k = 0; k < s->binding_count; ++k) {
        const DescriptorBindingInfo& info = s->info[k];
        bind[k] = {elem + info.first_element, info.count};
        if (!is_dynamic_buffer(info.type)) continue;
        for (uint32_t e = 0; e < info.count; ++e) {
          abi::BufferDescriptor& d = elem[info.first_element + e].buffer;
          if (d.data) d.data += b.dynamic_offsets[i][info.first_dynamic + e];
        }
      }
      sets[i] = {bind, s->binding_count};
      bi += s->binding_count;
      ei += s->element_count;
    }
    res.sets = sets;
    res.set_count = BoundDescriptors::kMaxSets;
    res.push_constants = ctx.push_constants;
    res.push_constant_size = sizeof(ctx.push_constants);
  }
};

void run_dispatch(ExecContext& ctx, const uint32_t base[3], const uint32_t groups[3]) {
  const Pipeline* p = ctx.compute_pipeline;
  if (!p || !p->compute) return;
  ResolvedResources r;
  r.build(ctx, ctx.compute_descriptors);
  raster::ComputeDispatch d;
  d.entry = p->compute->entry();
  d.resources = &r.res;
  d.shared_memory_size = p->shared_memory_size;
  for (int k = 0; k < 3; ++k) {
    d.base_group[k] = base[k];
    d.group_count[k] = groups[k];
  }
  int status = raster::dispatch_compute(*ctx.device->workers, d);
  if (status != 0 && debug_enabled()) debug_message("vkCmdDispatch: a workgroup stopped with status %d", status);
}

struct CmdDispatch : Cmd {
  uint32_t base[3], groups[3];
  void run(ExecContext& ctx) const { run_dispatch(ctx, base, groups); }
};

struct CmdDispatchIndirect : Cmd {
  const Buffer* buffer;
  VkDeviceSize offset;
  void run(ExecContext& ctx) const {
    VkDispatchIndirectCommand c;
    std::memcpy(&c, buffer->data + offset, sizeof(c));
    const uint32_t base[3] = {0, 0, 0}, groups[3] = {c.x, c.y, c.z};
    run_dispatch(ctx, base, groups);
  }
};

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBindPipeline(VkCommandBuffer commandBuffer, VkPipelineBindPoint,
                                                  VkPipeline pipeline) {
  auto* c = record<CmdBindPipeline>(cmd_buffer(commandBuffer));
  if (c) c->pipeline = from_handle<Pipeline>(pipeline);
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

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDispatchBase(VkCommandBuffer commandBuffer, uint32_t bx, uint32_t by, uint32_t bz,
                                                  uint32_t gx, uint32_t gy, uint32_t gz) {
  auto* c = record<CmdDispatch>(cmd_buffer(commandBuffer));
  if (!c) return;
  c->base[0] = bx, c->base[1] = by, c->base[2] = bz;
  c->groups[0] = gx, c->groups[1] = gy, c->groups[2] = gz;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDispatch(VkCommandBuffer commandBuffer, uint32_t gx, uint32_t gy, uint32_t gz) {
  mosaic_CmdDispatchBase(commandBuffer, 0, 0, 0, gx, gy, gz);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdDispatchIndirect(VkCommandBuffer commandBuffer, VkBuffer buffer,
                                                      VkDeviceSize offset) {
  auto* c = record<CmdDispatchIndirect>(cmd_buffer(commandBuffer));
  if (!c) return;
  c->buffer = from_handle<Buffer>(buffer);
  c->offset = offset;
}
