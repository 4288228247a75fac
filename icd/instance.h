// VkInstance and VkPhysicalDevice.
#pragma once
#include <bitset>
#include <cstdint>

#include "entrypoints.h"
#include "icd/object.h"

namespace mosaic {

struct Instance;

struct PhysicalDevice : DispatchableObject {
  PhysicalDevice() : DispatchableObject(VK_OBJECT_TYPE_PHYSICAL_DEVICE) {}
  Instance* instance = nullptr;
  uint64_t heap_size = 0;  // bytes of host memory Mosaic offers as its one heap
  uint32_t thread_count = 1;
  uint32_t simd_width = 8;  // MOSAIC_SIMD: lanes of the vertex, geometry, fragment and compute SIMD groups
};

struct Instance : DispatchableObject {
  Instance() : DispatchableObject(VK_OBJECT_TYPE_INSTANCE) {}
  uint32_t api_version = VK_API_VERSION_1_0;
  std::bitset<kInstanceExtensionCount + 1> enabled_extensions;
  PhysicalDevice physical_device;
};

// Mosaic's version of the API it implements.
inline constexpr uint32_t kApiVersion = VK_MAKE_API_VERSION(0, 1, 3, VK_HEADER_VERSION);


}  // namespace mosaic
