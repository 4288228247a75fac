// Query pools: occlusion, timestamp and pipeline-statistics queries. Each query
// holds its values and its availability; the queue worker writes them as it
// executes the query commands (draw counters when the render pass flushes),
// the host reads them with vkGetQueryPoolResults.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "icd/device.h"
#include "raster/draw.h"

namespace mosaic {

// VkQueryPipelineStatisticFlagBits of Vulkan 1.3: bit i is values[i].
inline constexpr uint32_t kStatisticCount = 11;
inline constexpr VkQueryPipelineStatisticFlags kStatisticMask = (1u << kStatisticCount) - 1;

struct QueryEntry {
  uint64_t values[kStatisticCount];  // occlusion and timestamp use values[0]
  std::atomic<bool> available{false};
};

struct QueryPool : Object {
  QueryPool() : Object(VK_OBJECT_TYPE_QUERY_POOL) {}
  VkQueryType type = VK_QUERY_TYPE_OCCLUSION;
  VkQueryPipelineStatisticFlags statistics = 0;  // pipeline statistics pools: which counters, in bit order
  uint32_t count = 0;
  QueryEntry* entries = nullptr;  // from the pool's allocator
  // Availability changes, for VK_QUERY_RESULT_WAIT_BIT.
  std::mutex mutex;
  std::condition_variable cv;

  uint32_t result_count() const;  // values per query in the results
  void reset(uint32_t first, uint32_t n);
  void make_available(uint32_t query);
  // Adds a render pass's counters (occlusion: samples; statistics: every bit).
  void add_counters(uint32_t query, const raster::QueryCounters& c);
  void add_compute_invocations(uint32_t query, uint64_t n);
};

// The device's timestamp clock: steady_clock in nanoseconds (timestampPeriod 1).
uint64_t timestamp_now();

// Lays out the results of queries [first, first + n) per `flags`, `stride`
// bytes apart, as vkGetQueryPoolResults and vkCmdCopyQueryPoolResults do.
// Unavailable queries without PARTIAL leave their values untouched (with
// PARTIAL they write 0, a value between zero and the final one). Returns
// false when any query was unavailable.
bool write_query_results(const QueryPool& p, uint32_t first, uint32_t n, uint8_t* dst, VkDeviceSize stride,
                         VkQueryResultFlags flags);

}  // namespace mosaic
