#include "raster/compute.h"

#include <atomic>
#include <cstring>
#include <vector>

namespace mosaic::raster {

int dispatch_compute(ThreadPool& pool, const ComputeDispatch& d) {
  uint64_t gx = d.group_count[0], gy = d.group_count[1], gz = d.group_count[2];
  uint64_t total = gx * gy * gz;
  if (total == 0) return 0;
  // Workgroup shared memory, one block per worker, reused across workgroups.
  std::vector<uint8_t> shared(size_t(d.shared_memory_size ? d.shared_memory_size : 1) * pool.size());
  std::atomic<int> status{0};
  pool.parallel_for(total, [&](uint64_t i, unsigned worker) {
    if (status.load(std::memory_order_relaxed) != 0) return;
    abi::ComputeWorkgroup wg;
    // The ABI adds base_workgroup to workgroup_id for the built-ins.
    wg.workgroup_id[0] = uint32_t(i % gx);
    wg.workgroup_id[1] = uint32_t((i / gx) % gy);
    wg.workgroup_id[2] = uint32_t(i / (gx * gy));
    for (int k = 0; k < 3; ++k) {
      wg.num_workgroups[k] = d.group_count[k];
      wg.base_workgroup[k] = d.base_group[k];
    }
    wg.shared_memory = d.shared_memory_size ? shared.data() + size_t(d.shared_memory_size) * worker : nullptr;
    wg.shared_memory_size = d.shared_memory_size;
    if (d.zero_shared_memory && wg.shared_memory) std::memset(wg.shared_memory, 0, d.shared_memory_size);
    int r = d.entry.run_workgroup(d.entry.stage, d.resources, &wg);
    if (r != 0) {
      int expected = 0;
      status.compare_exchange_strong(expected, r);
    }
  });
  return status.load();
}

}  // namespace mosaic::raster
