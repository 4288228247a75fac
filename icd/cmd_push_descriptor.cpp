// VK_KHR_push_descriptor: vkCmdPushDescriptorSetKHR and its template form.
// A push builds a descriptor set of the pipeline layout's push set layout in
// the command buffer's arena at record time (the writes' buffers and views are
// read then, as vkUpdateDescriptorSets reads them) and records a command that
// binds it, so the queue sees it like any bound set. Pushes update
// incrementally: each starts from a copy of the bind point's previous push
// when that has the same layout shape.
#include <cstring>

#include "icd/command_buffer.h"
#include "icd/descriptor.h"

using namespace mosaic;

namespace {

struct CmdBindPushedSet : Cmd {
  VkPipelineBindPoint bind_point;
  uint32_t set;
  const DescriptorSet* pushed;
  void run(ExecContext& ctx) const {
    BoundDescriptors& b =
        bind_point == VK_PIPELINE_BIND_POINT_COMPUTE ? ctx.compute_descriptors : ctx.graphics_descriptors;
    b.sets[set] = pushed;
  }
};

bool same_shape(const DescriptorSet& s, const DescriptorSetLayout& l) {
  if (s.binding_count != l.bindings.size() || s.element_count != l.element_count || s.inline_bytes != l.inline_bytes)
    return false;
  for (uint32_t b = 0; b < s.binding_count; ++b)
    if (s.info[b].type != l.bindings[b].type || s.info[b].count != l.bindings[b].count) return false;
  return true;
}

// The set the push writes into, recorded as bound; nullptr (nothing recorded)
// when `set` is not the layout's push set or memory runs out.
DescriptorSet* begin_push(VkCommandBuffer commandBuffer, VkPipelineBindPoint bind_point, VkPipelineLayout layout,
                          uint32_t set) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const PipelineLayout* pl = from_handle<PipelineLayout>(layout);
  if (!pl || set != pl->push_set) {
    if (debug_enabled()) debug_message("vkCmdPushDescriptorSetKHR: set %u is not the layout's push descriptor set", set);
    return nullptr;
  }
  const DescriptorSetLayout& l = pl->push_layout;
  void* mem = cb->arena.alloc(descriptor_set_bytes(&l), alignof(std::max_align_t));
  auto* c = mem ? record<CmdBindPushedSet>(cb) : nullptr;
  if (!c) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return nullptr;
  }
  DescriptorSet* s = construct_descriptor_set(mem, &l);
  DescriptorSet*& previous = cb->pushed[bind_point == VK_PIPELINE_BIND_POINT_COMPUTE ? 1 : 0];
  if (previous && same_shape(*previous, l)) {
    std::memcpy(s->elements, previous->elements, sizeof(abi::Descriptor) * s->element_count);
    std::memcpy(s->inline_data, previous->inline_data, s->inline_bytes);
  }
  previous = s;
  c->bind_point = bind_point;
  c->set = set;
  c->pushed = s;
  return s;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdPushDescriptorSetKHR(VkCommandBuffer commandBuffer,
                                                          VkPipelineBindPoint pipelineBindPoint,
                                                          VkPipelineLayout layout, uint32_t set,
                                                          uint32_t descriptorWriteCount,
                                                          const VkWriteDescriptorSet* pDescriptorWrites) {
  DescriptorSet* s = begin_push(commandBuffer, pipelineBindPoint, layout, set);
  if (!s) return;
  for (uint32_t i = 0; i < descriptorWriteCount; ++i) write_descriptor_set(s, pDescriptorWrites[i]);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdPushDescriptorSetWithTemplateKHR(VkCommandBuffer commandBuffer,
                                                                      VkDescriptorUpdateTemplate descriptorUpdateTemplate,
                                                                      VkPipelineLayout layout, uint32_t set,
                                                                      const void* pData) {
  const auto* t = from_handle<DescriptorUpdateTemplate>(descriptorUpdateTemplate);
  if (!t) return;
  DescriptorSet* s = begin_push(commandBuffer, t->bind_point, layout, set);
  if (s) write_with_template(s, t, pData);
}
