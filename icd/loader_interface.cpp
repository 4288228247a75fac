// The loader <-> ICD interface (loader interface version 5 and later) and the
// proc-address queries. Every name is looked up in the generated table; commands
// Mosaic does not implement have a null function there and come back as NULL.
#include <cstring>

#include "entrypoints.h"
#include "icd/device.h"
#include "icd/instance.h"

using namespace mosaic;

static PFN_vkVoidFunction instance_proc_addr(VkInstance instance, const char* name) {
  if (!name) return nullptr;
  const EntryPoint* e = find_entry_point(name);
  if (!e || !e->function) return nullptr;
  // Global commands are available with a null instance; the rest need one.
  if (e->level == EntryLevel::Global) return e->function;
  if (!instance) return nullptr;
  // Core commands of any version are returned (the loader relies on that for
  // physical-device queries), and so are those of the extensions Mosaic exposes;
  // device extensions are checked per device in vkGetDeviceProcAddr.
  return (e->core_version || e->extension >= 0) ? e->function : nullptr;
}

extern "C" {

__attribute__((visibility("default"))) VKAPI_ATTR VkResult VKAPI_CALL vk_icdNegotiateLoaderICDInterfaceVersion(uint32_t* pVersion) {
  // Version 5 and later: the loader owns physical-device handles' dispatch and
  // the ICD must support apps asking for 1.0 instances with newer device APIs.
  if (*pVersion < 5) return VK_ERROR_INCOMPATIBLE_DRIVER;
  if (*pVersion > 7) *pVersion = 7;
  return VK_SUCCESS;
}

__attribute__((visibility("default"))) VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vk_icdGetInstanceProcAddr(VkInstance instance, const char* pName) {
  return instance_proc_addr(instance, pName);
}

__attribute__((visibility("default"))) VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vk_icdGetPhysicalDeviceProcAddr(VkInstance instance, const char* pName) {
  if (!pName) return nullptr;
  const EntryPoint* e = find_entry_point(pName);
  if (!e || e->level != EntryLevel::PhysicalDevice) return nullptr;
  return instance_proc_addr(instance, pName);
}

}  // extern "C"

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL mosaic_GetInstanceProcAddr(VkInstance instance, const char* pName) {
  return instance_proc_addr(instance, pName);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL mosaic_GetDeviceProcAddr(VkDevice device, const char* pName) {
  if (!device || !pName) return nullptr;
  const EntryPoint* e = find_entry_point(pName);
  if (!e || !e->function || e->level != EntryLevel::Device) return nullptr;
  Device* dev = from_handle<Device>(device);
  if (e->core_version) return e->core_version <= dev->api_version ? e->function : nullptr;
  return (e->extension >= 0 && dev->enabled_extensions.test(e->extension)) ? e->function : nullptr;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumerateInstanceVersion(uint32_t* pApiVersion) {
  *pApiVersion = kApiVersion;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumerateInstanceExtensionProperties(const char* pLayerName,
                                                                            uint32_t* pPropertyCount,
                                                                            VkExtensionProperties* pProperties) {
  if (pLayerName) return VK_ERROR_LAYER_NOT_PRESENT;
  return fill_array(pPropertyCount, pProperties, kInstanceExtensions, kInstanceExtensionCount);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumerateInstanceLayerProperties(uint32_t* pPropertyCount,
                                                                        VkLayerProperties*) {
  *pPropertyCount = 0;
  return VK_SUCCESS;
}
