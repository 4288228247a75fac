// VK_EXT_conditional_rendering: the predicate is the 32-bit value in a buffer,
// read when vkCmdBeginConditionalRenderingEXT executes on the queue (so an
// earlier command of the same submission may write it). While it discards,
// draws, dispatches and vkCmdClearAttachments do nothing; secondaries run
// inline, so they inherit the state.
#include <cstring>

#include "icd/command_buffer.h"
#include "icd/resource.h"

using namespace mosaic;

namespace {

struct CmdBeginConditionalRendering : Cmd {
  const Buffer* buffer;
  VkDeviceSize offset;
  bool inverted;
  void run(ExecContext& ctx) const {
    uint32_t v = 0;
    if (buffer && buffer->data) std::memcpy(&v, buffer->data + offset, 4);
    ctx.discarding = inverted ? v != 0 : v == 0;
  }
};

struct CmdEndConditionalRendering : Cmd {
  void run(ExecContext& ctx) const { ctx.discarding = false; }
};

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBeginConditionalRenderingEXT(
    VkCommandBuffer commandBuffer, const VkConditionalRenderingBeginInfoEXT* pBegin) {
  auto* c = record<CmdBeginConditionalRendering>(cmd_buffer(commandBuffer));
  if (!c) return;
  c->buffer = from_handle<Buffer>(pBegin->buffer);
  c->offset = pBegin->offset;
  c->inverted = pBegin->flags & VK_CONDITIONAL_RENDERING_INVERTED_BIT_EXT;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdEndConditionalRenderingEXT(VkCommandBuffer commandBuffer) {
  record<CmdEndConditionalRendering>(cmd_buffer(commandBuffer));
}
