// vkCreateInstance and physical-device enumeration. Mosaic has one physical
// device: the host CPU with all its cores.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "icd/instance.h"

using namespace mosaic;

namespace {

uint64_t host_memory_bytes() {
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return uint64_t(2) << 30;
  return uint64_t(pages) * uint64_t(page);
}

uint32_t thread_count_setting() {
  if (const char* v = std::getenv("MOSAIC_THREADS")) {
    long n = std::strtol(v, nullptr, 10);
    if (n >= 1 && n <= 256) return uint32_t(n);
  }
  unsigned n = std::thread::hardware_concurrency();
  return n ? n : 1;
}

// MOSAIC_SIMD=8|16. Images and results are identical at both widths (DESIGN
// §2); 8 stays the default, as 16 measured no faster on AVX2 hosts.
uint32_t simd_width_setting() {
  if (const char* v = std::getenv("MOSAIC_SIMD")) {
    long n = std::strtol(v, nullptr, 10);
    if (n == 8 || n == 16) return uint32_t(n);
  }
  return 8;
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateInstance(const VkInstanceCreateInfo* pCreateInfo,
                                                     const VkAllocationCallbacks* pAllocator,
                                                     VkInstance* pInstance) {
  for (uint32_t i = 0; i < pCreateInfo->enabledExtensionCount; ++i)
    if (find_instance_extension(pCreateInfo->ppEnabledExtensionNames[i]) < 0)
      MOSAIC_FAIL(VK_ERROR_EXTENSION_NOT_PRESENT, "vkCreateInstance: extension %s not supported",
                  pCreateInfo->ppEnabledExtensionNames[i]);
  Instance* inst = host_new<Instance>(pAllocator, VK_SYSTEM_ALLOCATION_SCOPE_INSTANCE);
  if (!inst) MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateInstance: out of host memory");
  inst->allocator = pAllocator;
  const VkApplicationInfo* app = pCreateInfo->pApplicationInfo;
  inst->api_version = (app && app->apiVersion) ? app->apiVersion : VK_API_VERSION_1_0;
  for (uint32_t i = 0; i < pCreateInfo->enabledExtensionCount; ++i)
    inst->enabled_extensions.set(find_instance_extension(pCreateInfo->ppEnabledExtensionNames[i]));
  inst->physical_device.instance = inst;
  // Offer three quarters of the host's memory, so that a heap-sized allocation
  // leaves room for the application itself.
  inst->physical_device.heap_size = host_memory_bytes() / 4 * 3;
  inst->physical_device.thread_count = thread_count_setting();
  inst->physical_device.simd_width = simd_width_setting();
  *pInstance = to_handle<VkInstance>(inst);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyInstance(VkInstance instance, const VkAllocationCallbacks* pAllocator) {
  Instance* inst = from_handle<Instance>(instance);
  if (!inst) return;
  host_delete(choose_allocator(pAllocator, inst->allocator), inst);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumeratePhysicalDevices(VkInstance instance, uint32_t* pCount,
                                                               VkPhysicalDevice* pDevices) {
  Instance* inst = from_handle<Instance>(instance);
  VkPhysicalDevice pd = to_handle<VkPhysicalDevice>(&inst->physical_device);
  return fill_array(pCount, pDevices, &pd, 1);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumeratePhysicalDeviceGroups(VkInstance instance, uint32_t* pCount,
                                                                    VkPhysicalDeviceGroupProperties* pProps) {
  Instance* inst = from_handle<Instance>(instance);
  if (!pProps) {
    *pCount = 1;
    return VK_SUCCESS;
  }
  if (*pCount == 0) return VK_INCOMPLETE;
  pProps[0].physicalDeviceCount = 1;
  pProps[0].physicalDevices[0] = to_handle<VkPhysicalDevice>(&inst->physical_device);
  pProps[0].subsetAllocation = VK_FALSE;
  *pCount = 1;
  return VK_SUCCESS;
}
