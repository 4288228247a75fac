// vkCreateQueryPool, vkResetQueryPool (hostQueryReset) and vkGetQueryPoolResults,
// with the result layout both the host read and vkCmdCopyQueryPoolResults use.
#include "icd/query_pool.h"

#include <chrono>
#include <cstring>

using namespace mosaic;

namespace mosaic {

uint64_t timestamp_now() {
  return uint64_t(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
}

uint32_t QueryPool::result_count() const {
  return type == VK_QUERY_TYPE_PIPELINE_STATISTICS ? uint32_t(__builtin_popcount(statistics)) : 1;
}

void QueryPool::reset(uint32_t first, uint32_t n) {
  for (uint32_t q = first; q < first + n && q < count; ++q) {
    entries[q].available.store(false, std::memory_order_relaxed);
    std::memset(entries[q].values, 0, sizeof(entries[q].values));
  }
}

void QueryPool::make_available(uint32_t query) {
  if (query >= count) return;
  {
    std::lock_guard<std::mutex> lock(mutex);
    entries[query].available.store(true, std::memory_order_release);
  }
  cv.notify_all();
}

void QueryPool::add_counters(uint32_t query, const raster::QueryCounters& c) {
  if (query >= count) return;
  uint64_t* v = entries[query].values;
  if (type == VK_QUERY_TYPE_OCCLUSION) {
    v[0] += c.samples_passed;
    return;
  }
  v[0] += c.ia_vertices;       // INPUT_ASSEMBLY_VERTICES
  v[1] += c.ia_primitives;     // INPUT_ASSEMBLY_PRIMITIVES
  v[2] += c.vs_invocations;    // VERTEX_SHADER_INVOCATIONS
  v[3] += c.gs_invocations;    // GEOMETRY_SHADER_INVOCATIONS
  v[4] += c.gs_primitives;     // GEOMETRY_SHADER_PRIMITIVES
  v[5] += c.clip_invocations;  // CLIPPING_INVOCATIONS
  v[6] += c.clip_primitives;   // CLIPPING_PRIMITIVES
  v[7] += c.fs_invocations;    // FRAGMENT_SHADER_INVOCATIONS
  v[8] += c.tcs_patches;       // TESSELLATION_CONTROL_SHADER_PATCHES
  v[9] += c.tes_invocations;   // TESSELLATION_EVALUATION_SHADER_INVOCATIONS
}

void QueryPool::add_compute_invocations(uint32_t query, uint64_t n) {
  if (query < count) entries[query].values[10] += n;  // COMPUTE_SHADER_INVOCATIONS
}

bool write_query_results(const QueryPool& p, uint32_t first, uint32_t n, uint8_t* dst, VkDeviceSize stride,
                         VkQueryResultFlags flags) {
  const bool wide = flags & VK_QUERY_RESULT_64_BIT;
  const uint32_t results = p.result_count();
  bool all = true;
  auto put = [&](uint8_t* at, uint32_t i, uint64_t v) {
    if (wide) {
      std::memcpy(at + size_t(i) * 8, &v, 8);
    } else {
      uint32_t w = uint32_t(v);  // the spec allows wrapping on overflow
      std::memcpy(at + size_t(i) * 4, &w, 4);
    }
  };
  for (uint32_t k = 0; k < n; ++k) {
    const QueryEntry& e = p.entries[first + k];
    uint8_t* at = dst + VkDeviceSize(k) * stride;
    bool avail = e.available.load(std::memory_order_acquire);
    all &= avail;
    if (avail || (flags & VK_QUERY_RESULT_PARTIAL_BIT)) {
      uint32_t i = 0;
      if (p.type == VK_QUERY_TYPE_PIPELINE_STATISTICS) {
        for (uint32_t bit = 0; bit < kStatisticCount; ++bit)
          if (p.statistics >> bit & 1) put(at, i++, avail ? e.values[bit] : 0);
      } else {
        put(at, 0, avail ? e.values[0] : 0);
      }
    }
    if (flags & VK_QUERY_RESULT_WITH_AVAILABILITY_BIT) put(at, results, avail ? 1 : 0);
  }
  return all;
}

}  // namespace mosaic

namespace {

bool device_idle(Device* d) {
  for (uint32_t i = 0; i < d->queue_count; ++i) {
    std::lock_guard<std::mutex> lock(d->queues[i].mutex);
    if (!d->queues[i].jobs.empty() || d->queues[i].busy) return false;
  }
  return true;
}

// VK_QUERY_RESULT_WAIT_BIT: until the query is available. A query that stays
// unavailable while every queue has been idle for a while was never submitted
// since its reset; the spec lets that end in VK_ERROR_DEVICE_LOST, not a hang.
VkResult wait_available(Device* d, QueryPool& p, uint32_t query) {
  using clock = std::chrono::steady_clock;
  std::unique_lock<std::mutex> lock(p.mutex);
  clock::time_point idle_since{};
  bool idle = false;
  auto ready = [&] { return p.entries[query].available.load(std::memory_order_acquire); };
  while (!p.cv.wait_for(lock, std::chrono::milliseconds(10), ready)) {
    lock.unlock();
    bool now_idle = device_idle(d);
    lock.lock();
    if (!now_idle) {
      idle = false;
      continue;
    }
    if (!idle) {
      idle = true;
      idle_since = clock::now();
    } else if (clock::now() - idle_since > std::chrono::seconds(2) && !ready()) {
      MOSAIC_FAIL(VK_ERROR_DEVICE_LOST, "vkGetQueryPoolResults: query %u never becomes available (not submitted since its reset)",
                  query);
    }
  }
  return VK_SUCCESS;
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateQueryPool(VkDevice device, const VkQueryPoolCreateInfo* pCreateInfo,
                                                      const VkAllocationCallbacks* pAllocator, VkQueryPool* pPool) {
  VkQueryType t = pCreateInfo->queryType;
  if (t != VK_QUERY_TYPE_OCCLUSION && t != VK_QUERY_TYPE_TIMESTAMP && t != VK_QUERY_TYPE_PIPELINE_STATISTICS)
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateQueryPool: query type %d is not supported", int(t));
  if (t == VK_QUERY_TYPE_PIPELINE_STATISTICS && (pCreateInfo->pipelineStatistics & ~kStatisticMask))
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateQueryPool: pipeline statistics 0x%x are not supported",
                pCreateInfo->pipelineStatistics & ~kStatisticMask);
  QueryPool* pool;
  if (VkResult r = create_object(device, pAllocator, &pool)) return r;
  pool->type = t;
  pool->statistics = t == VK_QUERY_TYPE_PIPELINE_STATISTICS ? pCreateInfo->pipelineStatistics : 0;
  pool->count = pCreateInfo->queryCount;
  void* mem = host_alloc(pool->allocator, sizeof(QueryEntry) * (pool->count ? pool->count : 1), alignof(QueryEntry),
                         VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!mem) {
    destroy_object(pool, nullptr);
    MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateQueryPool: out of host memory for %u queries", pCreateInfo->queryCount);
  }
  pool->entries = static_cast<QueryEntry*>(mem);
  for (uint32_t q = 0; q < pool->count; ++q) new (&pool->entries[q]) QueryEntry();
  pool->reset(0, pool->count);
  *pPool = to_handle<VkQueryPool>(pool);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyQueryPool(VkDevice, VkQueryPool queryPool, const VkAllocationCallbacks* pAllocator) {
  QueryPool* pool = from_handle<QueryPool>(queryPool);
  if (!pool) return;
  for (uint32_t q = 0; q < pool->count; ++q) pool->entries[q].~QueryEntry();
  host_free(pool->allocator, pool->entries);
  destroy_object(pool, pAllocator);
}

VKAPI_ATTR void VKAPI_CALL mosaic_ResetQueryPool(VkDevice, VkQueryPool queryPool, uint32_t firstQuery,
                                                 uint32_t queryCount) {
  from_handle<QueryPool>(queryPool)->reset(firstQuery, queryCount);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetQueryPoolResults(VkDevice device, VkQueryPool queryPool, uint32_t firstQuery,
                                                          uint32_t queryCount, size_t dataSize, void* pData,
                                                          VkDeviceSize stride, VkQueryResultFlags flags) {
  QueryPool* pool = from_handle<QueryPool>(queryPool);
  if (uint64_t(firstQuery) + queryCount > pool->count)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkGetQueryPoolResults: queries %u..%u outside the pool of %u", firstQuery,
                firstQuery + queryCount, pool->count);
  if (queryCount == 0) return VK_SUCCESS;
  VkDeviceSize one = VkDeviceSize(pool->result_count() + ((flags & VK_QUERY_RESULT_WITH_AVAILABILITY_BIT) ? 1 : 0)) *
                     ((flags & VK_QUERY_RESULT_64_BIT) ? 8 : 4);
  if (VkDeviceSize(queryCount - 1) * stride + one > dataSize)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkGetQueryPoolResults: %zu bytes are too few for %u queries with stride %llu",
                dataSize, queryCount, (unsigned long long)stride);
  if (flags & VK_QUERY_RESULT_WAIT_BIT)
    for (uint32_t q = firstQuery; q < firstQuery + queryCount; ++q)
      if (VkResult r = wait_available(from_handle<Device>(device), *pool, q)) return r;
  bool all = write_query_results(*pool, firstQuery, queryCount, static_cast<uint8_t*>(pData), stride, flags);
  return all ? VK_SUCCESS : VK_NOT_READY;
}
