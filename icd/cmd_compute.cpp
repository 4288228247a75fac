// The dispatch commands: they run the workgroups on the device's workers.
#include <cstring>
#include <vector>

#include "icd/command_buffer.h"
#include "icd/bound_resources.h"
#include "icd/pipeline.h"
#include "icd/resource.h"
#include "raster/compute.h"

using namespace mosaic;

namespace {

void run_dispatch(ExecContext& ctx, const uint32_t base[3], const uint32_t groups[3]) {
  const Pipeline* p = ctx.compute_pipeline;
  if (!p || !p->compute || ctx.discarding) return;
  ResolvedResources r;
  r.build(ctx.push_constants, ctx.compute_descriptors, *ctx.device);
  raster::ComputeDispatch d;
  d.entry = p->compute->entry();
  d.resources = &r.res;
  d.shared_memory_size = p->shared_memory_size;
  d.zero_shared_memory = p->compute->reflection().zero_shared_memory;
  for (int k = 0; k < 3; ++k) {
    d.base_group[k] = base[k];
    d.group_count[k] = groups[k];
  }
  const uint32_t* ls = p->compute->reflection().local_size;
  count_compute_invocations(ctx, uint64_t(groups[0]) * groups[1] * groups[2] * ls[0] * ls[1] * ls[2]);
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
