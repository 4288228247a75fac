// What the Mosaic physical device reports: the one source of its features,
// properties and limits. Everything reported here is implemented and tested.
#pragma once
#include "icd/instance.h"

namespace mosaic {

struct DeviceCaps {
  VkPhysicalDeviceFeatures features{};
  VkPhysicalDeviceVulkan11Features v11{};
  VkPhysicalDeviceVulkan12Features v12{};
  VkPhysicalDeviceVulkan13Features v13{};
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceVulkan11Properties p11{};
  VkPhysicalDeviceVulkan12Properties p12{};
  VkPhysicalDeviceVulkan13Properties p13{};
};

const DeviceCaps& device_caps(const PhysicalDevice* pd);

// Generated (icd/gen/gen_feature_structs.py): copy capabilities into a pNext chain,
// and name the first requested feature that Mosaic lacks (nullptr if none).
void fill_features_chain(void* chain, const VkPhysicalDeviceVulkan11Features& v11,
                         const VkPhysicalDeviceVulkan12Features& v12, const VkPhysicalDeviceVulkan13Features& v13);
void fill_properties_chain(void* chain, const VkPhysicalDeviceVulkan11Properties& p11,
                           const VkPhysicalDeviceVulkan12Properties& p12,
                           const VkPhysicalDeviceVulkan13Properties& p13);
const char* unsupported_feature_in_chain(const void* chain, const VkPhysicalDeviceVulkan11Features& v11,
                                         const VkPhysicalDeviceVulkan12Features& v12,
                                         const VkPhysicalDeviceVulkan13Features& v13);
const char* unsupported_feature(const VkPhysicalDeviceFeatures& requested, const VkPhysicalDeviceFeatures& have);
// Extension feature structures: compared with what vkGetPhysicalDeviceFeatures2
// reports for the same structure type (nothing, for extensions Mosaic lacks).
const char* unsupported_extension_feature(const void* chain, VkPhysicalDevice physical);

// Memory: one heap and one memory type, host visible, coherent and cached.
inline constexpr uint32_t kMemoryTypeCount = 1;
inline constexpr VkDeviceSize kMinMemoryAlignment = 64;

// Texel buffer views address at most this many texels (the limit of that name).
inline constexpr uint32_t kMaxTexelBufferElements = 128u * 1024 * 1024;

}  // namespace mosaic
