// VkDeviceMemory: host memory that Mosaic hands out as its one heap.
#pragma once
#include "icd/device.h"

namespace mosaic {

struct DeviceMemory : Object {
  DeviceMemory() : Object(VK_OBJECT_TYPE_DEVICE_MEMORY) {}
  uint8_t* data = nullptr;
  VkDeviceSize size = 0;
  VkDeviceSize reserved = 0;  // bytes counted against the heap (size rounded up)
  bool mapped_pages = false;  // from mmap (large) rather than the C heap
};

// VK_EXT_memory_budget for the one heap: usage is what this process has
// allocated from it (every instance and device), budget that plus the host
// memory still available, at most the heap size.
void fill_memory_budget(const PhysicalDevice* pd, VkPhysicalDeviceMemoryBudgetPropertiesEXT* budget);

// Mosaic neither prefers nor requires dedicated allocations.
inline void fill_dedicated_requirements(void* chain) {
  if (auto* d = find_in_chain_mut<VkMemoryDedicatedRequirements>(chain, VK_STRUCTURE_TYPE_MEMORY_DEDICATED_REQUIREMENTS)) {
    d->prefersDedicatedAllocation = VK_FALSE;
    d->requiresDedicatedAllocation = VK_FALSE;
  }
}

}  // namespace mosaic
