// vkAllocateMemory and mapping. Memory is host memory: coherent, so flush and
// invalidate have nothing to do. Large allocations come straight from mmap,
// which gives zeroed pages lazily, so a big allocation costs nothing until used.
#include "icd/memory.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "icd/physical_device.h"

using namespace mosaic;

static constexpr VkDeviceSize kMmapThreshold = 1u << 20;

// Device memory allocated by this process, over all instances and devices.
static std::atomic<uint64_t> process_usage{0};

namespace mosaic {

void fill_memory_budget(const PhysicalDevice* pd, VkPhysicalDeviceMemoryBudgetPropertiesEXT* budget) {
  for (uint32_t i = 0; i < VK_MAX_MEMORY_HEAPS; ++i) budget->heapBudget[i] = budget->heapUsage[i] = 0;
  uint64_t used = process_usage.load();
  // MemAvailable counts reclaimable caches too; without /proc, free pages only.
  uint64_t available = 0;
  bool found = false;
  if (FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[128];
    unsigned long long kb;
    while (std::fgets(line, sizeof(line), f))
      if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) {
        available = uint64_t(kb) * 1024;
        found = true;
        break;
      }
    std::fclose(f);
  }
  if (!found) {
    long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    available = pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) : 0;
  }
  budget->heapUsage[0] = used;
  budget->heapBudget[0] = std::min<uint64_t>(pd->heap_size, used + available);
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_AllocateMemory(VkDevice device, const VkMemoryAllocateInfo* pInfo,
                                                     const VkAllocationCallbacks* pAllocator,
                                                     VkDeviceMemory* pMemory) {
  Device* dev = from_handle<Device>(device);
  if (pInfo->memoryTypeIndex >= kMemoryTypeCount)
    MOSAIC_FAIL(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory: no memory type %u", pInfo->memoryTypeIndex);
  VkDeviceSize heap = dev->physical->heap_size;
  if (pInfo->allocationSize > heap)
    MOSAIC_FAIL(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory: %llu bytes exceed the heap",
                (unsigned long long)pInfo->allocationSize);
  VkDeviceSize reserved = (pInfo->allocationSize + kMinMemoryAlignment - 1) & ~(kMinMemoryAlignment - 1);
  if (reserved == 0) reserved = kMinMemoryAlignment;
  if (dev->allocated_bytes.fetch_add(reserved) + reserved > heap) {
    dev->allocated_bytes.fetch_sub(reserved);
    MOSAIC_FAIL(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory: heap exhausted");
  }
  DeviceMemory* mem;
  if (VkResult r = create_object(device, pAllocator, &mem)) {
    dev->allocated_bytes.fetch_sub(reserved);
    return r;
  }
  mem->size = pInfo->allocationSize;
  mem->reserved = reserved;
  if (reserved >= kMmapThreshold) {
    void* p = mmap(nullptr, reserved, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p != MAP_FAILED) {
      mem->data = static_cast<uint8_t*>(p);
      mem->mapped_pages = true;
    }
  } else {
    mem->data = static_cast<uint8_t*>(std::aligned_alloc(kMinMemoryAlignment, reserved));
  }
  if (!mem->data) {
    dev->allocated_bytes.fetch_sub(reserved);
    destroy_object(mem, pAllocator);
    MOSAIC_FAIL(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory: the host has no %llu bytes",
                (unsigned long long)reserved);
  }
  process_usage.fetch_add(reserved);
  *pMemory = to_handle<VkDeviceMemory>(mem);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_FreeMemory(VkDevice device, VkDeviceMemory memory,
                                             const VkAllocationCallbacks* pAllocator) {
  DeviceMemory* mem = from_handle<DeviceMemory>(memory);
  if (!mem) return;
  Device* dev = from_handle<Device>(device);
  dev->addresses.remove_memory(mem);
  if (mem->mapped_pages)
    munmap(mem->data, mem->reserved);
  else
    std::free(mem->data);
  dev->allocated_bytes.fetch_sub(mem->reserved);
  process_usage.fetch_sub(mem->reserved);
  destroy_object(mem, pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_MapMemory(VkDevice, VkDeviceMemory memory, VkDeviceSize offset, VkDeviceSize,
                                                VkMemoryMapFlags, void** ppData) {
  *ppData = from_handle<DeviceMemory>(memory)->data + offset;
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_UnmapMemory(VkDevice, VkDeviceMemory) {}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_FlushMappedMemoryRanges(VkDevice, uint32_t, const VkMappedMemoryRange*) {
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_InvalidateMappedMemoryRanges(VkDevice, uint32_t, const VkMappedMemoryRange*) {
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceMemoryCommitment(VkDevice, VkDeviceMemory memory,
                                                            VkDeviceSize* pCommitted) {
  *pCommitted = from_handle<DeviceMemory>(memory)->size;
}

// bufferDeviceAddressCaptureReplay is not reported (see mosaic_GetBufferOpaqueCaptureAddress).
VKAPI_ATTR uint64_t VKAPI_CALL mosaic_GetDeviceMemoryOpaqueCaptureAddress(VkDevice,
                                                                          const VkDeviceMemoryOpaqueCaptureAddressInfo*) {
  return 0;
}
