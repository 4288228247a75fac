// Query commands: begin/end (occlusion, pipeline statistics), timestamps,
// resets and copies of results into buffers. Draws are shaded when their
// render pass flushes, so each draw carries a query slot (the pair of active
// queries it counts for) and the Renderer's per-slot counters are added to the
// queries after the flush; what ended or was stamped inside the pass becomes
// available then.
#include <cstring>

#include "icd/command_buffer.h"
#include "icd/query_pool.h"
#include "icd/resource.h"

using namespace mosaic;

namespace {

bool in_pass(const ExecContext& ctx) { return ctx.pass.pass || ctx.pass.dynamic_rendering; }

ActiveQuery& active_of(ExecContext& ctx, const QueryPool* p) {
  return p->type == VK_QUERY_TYPE_OCCLUSION ? ctx.queries.occlusion : ctx.queries.statistics;
}

// Inside a multiview subpass a query uses as many consecutive queries as the
// view mask has views (pass_query_count); past the pool's end is invalid usage.
uint32_t queries_used(const ExecContext& ctx, const QueryPool* pool, uint32_t query) {
  return query < pool->count ? std::min(pass_query_count(ctx), pool->count - query) : 0;
}

struct CmdBeginQuery : Cmd {
  QueryPool* pool;
  uint32_t query;
  void run(ExecContext& ctx) const {
    uint32_t n = queries_used(ctx, pool, query);
    if (n == 0) return;
    for (uint32_t i = 0; i < n; ++i)
      std::memset(pool->entries[query + i].values, 0, sizeof(pool->entries[query + i].values));
    active_of(ctx, pool) = ActiveQuery{pool, query};
  }
};

struct CmdEndQuery : Cmd {
  QueryPool* pool;
  uint32_t query;
  void run(ExecContext& ctx) const {
    ActiveQuery& a = active_of(ctx, pool);
    if (a == ActiveQuery{pool, query}) a = ActiveQuery{};
    // Inside a pass the draws so far are shaded only when it flushes.
    for (uint32_t i = 0, n = std::max(1u, queries_used(ctx, pool, query)); i < n; ++i) {
      if (in_pass(ctx)) ctx.queries.ended.push_back(ActiveQuery{pool, query + i});
      else pool->make_available(query + i);
    }
  }
};

struct CmdWriteTimestamp : Cmd {
  QueryPool* pool;
  uint32_t query;
  void run(ExecContext& ctx) const {
    if (query >= pool->count) return;
    // Any stage: the commands before it are done when it is written, so a
    // timestamp inside a pass waits for the pass's flush (one per view).
    if (in_pass(ctx)) {
      for (uint32_t i = 0, n = queries_used(ctx, pool, query); i < n; ++i)
        ctx.queries.timestamps.push_back(ActiveQuery{pool, query + i});
      return;
    }
    pool->entries[query].values[0] = timestamp_now();
    pool->make_available(query);
  }
};

struct CmdResetQueryPool : Cmd {
  QueryPool* pool;
  uint32_t first, count;
  void run(ExecContext&) const { pool->reset(first, count); }
};

struct CmdCopyQueryPoolResults : Cmd {
  const QueryPool* pool;
  uint32_t first, count;
  const Buffer* dst;
  VkDeviceSize offset, stride;
  VkQueryResultFlags flags;
  void run(ExecContext&) const {
    // Queries this queue ended are available by now (copies are outside
    // passes); WAIT cannot wait here for another queue, so it reads as without.
    if (uint64_t(first) + count > pool->count || !dst || !dst->data || count == 0) return;
    VkDeviceSize one = VkDeviceSize(pool->result_count() + ((flags & VK_QUERY_RESULT_WITH_AVAILABILITY_BIT) ? 1 : 0)) *
                       ((flags & VK_QUERY_RESULT_64_BIT) ? 8 : 4);
    if (offset + VkDeviceSize(count - 1) * stride + one > dst->size) return;  // past the buffer: invalid usage
    write_query_results(*pool, first, count, dst->data + offset, stride, flags);
  }
};

template <class T>
T* record_query(VkCommandBuffer cb, VkQueryPool pool, uint32_t query) {
  auto* c = record<T>(cmd_buffer(cb));
  if (!c) return nullptr;
  c->pool = from_handle<QueryPool>(pool);
  c->query = query;
  return c;
}

}  // namespace

namespace mosaic {

uint32_t draw_query_slot(ExecContext& ctx) {
  QueryState& q = ctx.queries;
  if (!q.occlusion.pool && !q.statistics.pool) return raster::kNoQuerySlot;
  // Consecutive draws with the same queries share a slot.
  if (q.slots.empty() || !(q.slots.back().occlusion == q.occlusion) || !(q.slots.back().statistics == q.statistics))
    q.slots.push_back(QueryState::Slot{q.occlusion, q.statistics});
  return uint32_t(q.slots.size() - 1);
}

void finish_pass_queries(ExecContext& ctx) {
  QueryState& q = ctx.queries;
  for (uint32_t i = 0; i < q.slots.size(); ++i) {
    // Under multiview the first of a query's consecutive queries gets every
    // view's counts and the others stay 0 (an allowed distribution).
    raster::QueryCounters c;
    for (uint32_t k = 0; k < ctx.view_count; ++k) c.add(ctx.renderers[k]->query_counters(i));
    if (ActiveQuery a = q.slots[i].occlusion; a.pool) a.pool->add_counters(a.query, c);
    if (ActiveQuery a = q.slots[i].statistics; a.pool) a.pool->add_counters(a.query, c);
  }
  q.slots.clear();
  for (const ActiveQuery& t : q.timestamps) {
    t.pool->entries[t.query].values[0] = timestamp_now();
    t.pool->make_available(t.query);
  }
  q.timestamps.clear();
  for (const ActiveQuery& e : q.ended) e.pool->make_available(e.query);
  q.ended.clear();
}

void count_compute_invocations(ExecContext& ctx, uint64_t invocations) {
  if (ActiveQuery a = ctx.queries.statistics; a.pool) a.pool->add_compute_invocations(a.query, invocations);
}

}  // namespace mosaic

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBeginQuery(VkCommandBuffer cb, VkQueryPool pool, uint32_t query,
                                                VkQueryControlFlags) {
  record_query<CmdBeginQuery>(cb, pool, query);  // every count is exact: PRECISE or not
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdEndQuery(VkCommandBuffer cb, VkQueryPool pool, uint32_t query) {
  record_query<CmdEndQuery>(cb, pool, query);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdWriteTimestamp2(VkCommandBuffer cb, VkPipelineStageFlags2, VkQueryPool pool,
                                                     uint32_t query) {
  record_query<CmdWriteTimestamp>(cb, pool, query);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdWriteTimestamp(VkCommandBuffer cb, VkPipelineStageFlagBits stage, VkQueryPool pool,
                                                    uint32_t query) {
  mosaic_CmdWriteTimestamp2(cb, VkPipelineStageFlags2(stage), pool, query);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdResetQueryPool(VkCommandBuffer cb, VkQueryPool pool, uint32_t firstQuery,
                                                    uint32_t queryCount) {
  auto* c = record<CmdResetQueryPool>(cmd_buffer(cb));
  if (!c) return;
  c->pool = from_handle<QueryPool>(pool);
  c->first = firstQuery;
  c->count = queryCount;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyQueryPoolResults(VkCommandBuffer cb, VkQueryPool pool, uint32_t firstQuery,
                                                          uint32_t queryCount, VkBuffer dstBuffer,
                                                          VkDeviceSize dstOffset, VkDeviceSize stride,
                                                          VkQueryResultFlags flags) {
  auto* c = record<CmdCopyQueryPoolResults>(cmd_buffer(cb));
  if (!c) return;
  c->pool = from_handle<QueryPool>(pool);
  c->first = firstQuery;
  c->count = queryCount;
  c->dst = from_handle<Buffer>(dstBuffer);
  c->offset = dstOffset;
  c->stride = stride;
  c->flags = flags;
}
