// Barriers and events inside command buffers. A queue worker executes commands
// one after another, each to completion, so a pipeline barrier has nothing to
// wait for yet; it becomes a flush point once rendering is deferred (DESIGN §2.4).
#include "icd/command_buffer.h"
#include "icd/sync.h"

using namespace mosaic;

namespace {

struct CmdSetEvent : Cmd {
  Event* event;
  bool set;
  void run(ExecContext& ctx) const { set_event(ctx.device, event, set); }
};

struct CmdWaitEvents : Cmd {
  Event* const* events;
  uint32_t count;
  void run(ExecContext& ctx) const {
    for (uint32_t i = 0; i < count; ++i) wait_event(ctx.device, events[i]);
  }
};

void record_set(VkCommandBuffer commandBuffer, VkEvent event, bool set) {
  auto* c = record<CmdSetEvent>(cmd_buffer(commandBuffer));
  if (!c) return;
  c->event = from_handle<Event>(event);
  c->set = set;
}

void record_wait(VkCommandBuffer commandBuffer, uint32_t count, const VkEvent* pEvents) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  Event* const* events = cb->copy_array(reinterpret_cast<Event* const*>(pEvents), count);
  if (!events && count) return;
  auto* c = record<CmdWaitEvents>(cb);
  if (!c) return;
  c->events = events;
  c->count = count;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdPipelineBarrier(VkCommandBuffer, VkPipelineStageFlags, VkPipelineStageFlags,
                                                     VkDependencyFlags, uint32_t, const VkMemoryBarrier*, uint32_t,
                                                     const VkBufferMemoryBarrier*, uint32_t,
                                                     const VkImageMemoryBarrier*) {}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdPipelineBarrier2(VkCommandBuffer, const VkDependencyInfo*) {}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetEvent(VkCommandBuffer cb, VkEvent event, VkPipelineStageFlags) {
  record_set(cb, event, true);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetEvent2(VkCommandBuffer cb, VkEvent event, const VkDependencyInfo*) {
  record_set(cb, event, true);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdResetEvent(VkCommandBuffer cb, VkEvent event, VkPipelineStageFlags) {
  record_set(cb, event, false);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdResetEvent2(VkCommandBuffer cb, VkEvent event, VkPipelineStageFlags2) {
  record_set(cb, event, false);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdWaitEvents(VkCommandBuffer cb, uint32_t count, const VkEvent* pEvents,
                                                VkPipelineStageFlags, VkPipelineStageFlags, uint32_t,
                                                const VkMemoryBarrier*, uint32_t, const VkBufferMemoryBarrier*,
                                                uint32_t, const VkImageMemoryBarrier*) {
  record_wait(cb, count, pEvents);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdWaitEvents2(VkCommandBuffer cb, uint32_t count, const VkEvent* pEvents,
                                                 const VkDependencyInfo*) {
  record_wait(cb, count, pEvents);
}
