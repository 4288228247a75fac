// Compute dispatch (DESIGN §2.6): the workgroups of a dispatch spread over the
// thread pool; each workgroup runs on one worker through the shader ABI.
#pragma once
#include <cstdint>

#include "compiler/shader_abi.h"
#include "raster/thread_pool.h"

namespace mosaic::raster {

struct ComputeDispatch {
  abi::StageEntry entry;
  const abi::Resources* resources = nullptr;
  uint32_t base_group[3] = {0, 0, 0};
  uint32_t group_count[3] = {1, 1, 1};
  uint32_t shared_memory_size = 0;
  bool zero_shared_memory = false;  // zeroed before each workgroup (null-initialized Workgroup variables)
};

// Returns 0, or the first non-zero status a workgroup returned.
int dispatch_compute(ThreadPool& pool, const ComputeDispatch& d);

}  // namespace mosaic::raster
