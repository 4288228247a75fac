// Command pools, command buffer allocation, begin/end/reset, and execution.
#include "icd/command_buffer.h"

#include "icd/bound_resources.h"

#include <algorithm>

using namespace mosaic;

namespace mosaic {

void CommandBuffer::clear() {
  arena.reset();
  first = last = nullptr;
  pushed[0] = pushed[1] = nullptr;
  record_result = VK_SUCCESS;
  usage = 0;
  state = State::Initial;
}

ExecContext::~ExecContext() {
  for (raster::Renderer* r : renderers) delete r;
}

namespace {
// Layers every attachment of `t` has from its base layer on.
uint32_t target_layers(const raster::RenderTarget& t) {
  uint32_t n = UINT32_MAX;
  auto bound = [&](const raster::Surface& s) {
    if (s.base) n = std::min(n, s.layers);
  };
  for (uint32_t i = 0; i < t.color_count && i < raster::kMaxColorAttachments; ++i) {
    bound(t.color[i].surface);
    bound(t.color[i].resolve);
  }
  for (const raster::Attachment* a : {&t.depth, &t.stencil}) {
    bound(a->surface);
    bound(a->resolve);
  }
  return n;
}
}  // namespace

void begin_render_pass(ExecContext& ctx, const raster::RenderTarget& target, uint32_t view_mask) {
  uint32_t n = 0;
  uint32_t layer_count = 1;
  if (view_mask == 0) {
    ctx.view_index[n++] = 0;
    // Layered rendering: no more layers than every attachment has.
    layer_count = std::max(1u, std::min(target.layer_count, target_layers(target)));
  } else {
    uint32_t layers = target_layers(target);
    for (uint32_t v = 0; v < 32 && n < kMaxViews; ++v)
      if ((view_mask >> v & 1) && v < layers) ctx.view_index[n++] = v;
  }
  ctx.view_count = n;
  for (uint32_t k = 0; k < n; ++k) {
    ctx.targets[k] = target;
    ctx.targets[k].layer = ctx.view_index[k];
    ctx.targets[k].layer_count = layer_count;
    if (!ctx.renderers[k]) ctx.renderers[k] = new raster::Renderer(*ctx.device->workers);
    ctx.renderers[k]->begin(ctx.targets[k]);
  }
}

void execute_commands(const CommandBuffer* cb, ExecContext& ctx) {
  for (const Cmd* c = cb->first; c; c = c->next) c->execute(c, ctx);
}

void end_render_pass(ExecContext& ctx) {
  for (uint32_t k = 0; k < ctx.view_count; ++k) {
    raster::Renderer& r = *ctx.renderers[k];
    r.end();
    if (r.status() != 0 && debug_enabled())
      debug_message("render pass: a shader stopped with status %d (e.g. its instruction budget ran out)", r.status());
    if (ctx.stats) ctx.stats->add(r.stats());
  }
  finish_pass_queries(ctx);
  ctx.view_count = 0;
  ctx.draw_resources.clear();
}

uint32_t pass_query_count(const ExecContext& ctx) {
  return ctx.pass.view_mask ? std::max(1, __builtin_popcount(ctx.pass.view_mask)) : 1;
}

void execute_command_buffer(Queue* q, CommandBuffer* cb, raster::RenderStats* stats) {
  ExecContext ctx{q, q->device};  // every primary command buffer starts with no state bound
  ctx.stats = stats;
  execute_commands(cb, ctx);
}

void command_buffer_submitted(CommandBuffer* cb) {
  if (cb->usage & VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT) cb->state = CommandBuffer::State::Invalid;
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateCommandPool(VkDevice device, const VkCommandPoolCreateInfo* pCreateInfo,
                                                        const VkAllocationCallbacks* pAllocator,
                                                        VkCommandPool* pPool) {
  if (pCreateInfo->flags & VK_COMMAND_POOL_CREATE_PROTECTED_BIT)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateCommandPool: protected memory is not supported");
  CommandPool* pool;
  if (VkResult r = create_object(device, pAllocator, &pool)) return r;
  pool->device = from_handle<Device>(device);
  pool->flags = pCreateInfo->flags;
  *pPool = to_handle<VkCommandPool>(pool);
  return VK_SUCCESS;
}

static void free_buffer(CommandBuffer* cb) {
  cb->arena.release();
  host_delete(cb->pool->allocator, cb);
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyCommandPool(VkDevice, VkCommandPool commandPool,
                                                     const VkAllocationCallbacks* pAllocator) {
  CommandPool* pool = from_handle<CommandPool>(commandPool);
  if (!pool) return;
  for (CommandBuffer* cb : pool->buffers) free_buffer(cb);
  destroy_object(pool, pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_ResetCommandPool(VkDevice, VkCommandPool commandPool,
                                                       VkCommandPoolResetFlags flags) {
  CommandPool* pool = from_handle<CommandPool>(commandPool);
  for (CommandBuffer* cb : pool->buffers) {
    cb->clear();
    if (flags & VK_COMMAND_POOL_RESET_RELEASE_RESOURCES_BIT) cb->arena.release();
  }
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_TrimCommandPool(VkDevice, VkCommandPool commandPool, VkCommandPoolTrimFlags) {
  // Initial-state buffers give back their kept chunk.
  for (CommandBuffer* cb : from_handle<CommandPool>(commandPool)->buffers)
    if (cb->state == CommandBuffer::State::Initial) cb->arena.release();
}

VKAPI_ATTR void VKAPI_CALL mosaic_FreeCommandBuffers(VkDevice, VkCommandPool commandPool, uint32_t count,
                                                     const VkCommandBuffer* pBuffers) {
  CommandPool* pool = from_handle<CommandPool>(commandPool);
  for (uint32_t i = 0; i < count; ++i) {
    CommandBuffer* cb = cmd_buffer(pBuffers[i]);
    if (!cb) continue;
    auto it = std::find(pool->buffers.begin(), pool->buffers.end(), cb);
    if (it != pool->buffers.end()) pool->buffers.erase(it);
    free_buffer(cb);
  }
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_AllocateCommandBuffers(VkDevice device, const VkCommandBufferAllocateInfo* pInfo,
                                                             VkCommandBuffer* pBuffers) {
  CommandPool* pool = from_handle<CommandPool>(pInfo->commandPool);
  uint32_t made = 0;
  VkResult result = VK_SUCCESS;
  try {
    pool->buffers.reserve(pool->buffers.size() + pInfo->commandBufferCount);
  } catch (const std::bad_alloc&) {
    result = VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  for (; result == VK_SUCCESS && made < pInfo->commandBufferCount; ++made) {
    auto* cb = host_new<CommandBuffer>(pool->allocator, VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
    if (!cb) {
      result = VK_ERROR_OUT_OF_HOST_MEMORY;
      break;
    }
    cb->allocator = pool->allocator;
    cb->device = from_handle<Device>(device);
    cb->pool = pool;
    cb->level = pInfo->level;
    cb->arena.set_allocator(pool->allocator);
    pool->buffers.push_back(cb);  // capacity reserved above: cannot throw
    pBuffers[made] = to_handle<VkCommandBuffer>(cb);
  }
  if (result != VK_SUCCESS) {
    // The spec wants all or nothing: free the ones made and null every handle.
    mosaic_FreeCommandBuffers(device, pInfo->commandPool, made, pBuffers);
    for (uint32_t i = 0; i < pInfo->commandBufferCount; ++i) pBuffers[i] = VK_NULL_HANDLE;
    MOSAIC_FAIL(result, "vkAllocateCommandBuffers: out of host memory");
  }
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_BeginCommandBuffer(VkCommandBuffer commandBuffer,
                                                         const VkCommandBufferBeginInfo* pBeginInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  if (cb->state != CommandBuffer::State::Initial) cb->clear();  // implicit reset
  cb->usage = pBeginInfo->flags;
  cb->state = CommandBuffer::State::Recording;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EndCommandBuffer(VkCommandBuffer commandBuffer) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  if (cb->record_result != VK_SUCCESS) {
    cb->state = CommandBuffer::State::Invalid;
    MOSAIC_FAIL(cb->record_result, "vkEndCommandBuffer: recording failed");
  }
  cb->state = CommandBuffer::State::Executable;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_ResetCommandBuffer(VkCommandBuffer commandBuffer,
                                                         VkCommandBufferResetFlags flags) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  cb->clear();
  if (flags & VK_COMMAND_BUFFER_RESET_RELEASE_RESOURCES_BIT) cb->arena.release();
  return VK_SUCCESS;
}

// vkCmdExecuteCommands: the secondaries' commands run inline, in order.
struct CmdExecuteCommands : Cmd {
  const CommandBuffer* const* buffers;
  uint32_t count;
  void run(ExecContext& ctx) const {
    for (uint32_t i = 0; i < count; ++i) execute_commands(buffers[i], ctx);
  }
};

VKAPI_ATTR void VKAPI_CALL mosaic_CmdExecuteCommands(VkCommandBuffer commandBuffer, uint32_t count,
                                                     const VkCommandBuffer* pBuffers) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* c = record<CmdExecuteCommands>(cb);
  if (!c) return;
  c->count = count;
  c->buffers = cb->copy_array(reinterpret_cast<const CommandBuffer* const*>(pBuffers), count);
}
