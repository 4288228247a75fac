// vkCreateDevice / vkDestroyDevice, queues and private data.
#include "icd/device.h"

#include "icd/dynamic_state.h"
#include "icd/physical_device.h"
#include "icd/watchdog.h"

using namespace mosaic;

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateDevice(VkPhysicalDevice physicalDevice,
                                                   const VkDeviceCreateInfo* pCreateInfo,
                                                   const VkAllocationCallbacks* pAllocator, VkDevice* pDevice) {
  PhysicalDevice* pd = from_handle<PhysicalDevice>(physicalDevice);
  const DeviceCaps& caps = device_caps(pd);
  for (uint32_t i = 0; i < pCreateInfo->enabledExtensionCount; ++i)
    if (find_device_extension(pCreateInfo->ppEnabledExtensionNames[i]) < 0)
      MOSAIC_FAIL(VK_ERROR_EXTENSION_NOT_PRESENT, "vkCreateDevice: extension %s not supported",
                  pCreateInfo->ppEnabledExtensionNames[i]);
  if (pCreateInfo->pEnabledFeatures)
    if (const char* f = unsupported_feature(*pCreateInfo->pEnabledFeatures, caps.features))
      MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateDevice: feature %s not supported", f);
  if (auto* f2 = find_in_chain<VkPhysicalDeviceFeatures2>(pCreateInfo->pNext,
                                                          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2))
    if (const char* f = unsupported_feature(f2->features, caps.features))
      MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateDevice: feature %s not supported", f);
  if (const char* f = unsupported_feature_in_chain(pCreateInfo->pNext, caps.v11, caps.v12, caps.v13))
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateDevice: feature %s not supported", f);
  if (const char* f = unsupported_extension_feature(pCreateInfo->pNext, physicalDevice))
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateDevice: feature %s not supported", f);
  for (uint32_t i = 0; i < pCreateInfo->queueCreateInfoCount; ++i) {
    const VkDeviceQueueCreateInfo& q = pCreateInfo->pQueueCreateInfos[i];
    if (q.queueFamilyIndex != 0 || q.queueCount > Device::kMaxQueues)
      MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateDevice: bad queue family %u or count %u",
                  q.queueFamilyIndex, q.queueCount);
  }

  const VkAllocationCallbacks* alloc = choose_allocator(pAllocator, pd->instance->allocator);
  Device* dev = host_new<Device>(alloc, VK_SYSTEM_ALLOCATION_SCOPE_DEVICE);
  if (!dev) MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateDevice: out of host memory");
  dev->allocator = alloc;
  dev->physical = pd;
  uint32_t inst_version = pd->instance->api_version;
  dev->api_version = inst_version < kApiVersion ? inst_version : kApiVersion;
  for (uint32_t i = 0; i < pCreateInfo->enabledExtensionCount; ++i)
    dev->enabled_extensions.set(find_device_extension(pCreateInfo->ppEnabledExtensionNames[i]));
  if (auto* r2 = find_in_chain<VkPhysicalDeviceRobustness2FeaturesEXT>(
          pCreateInfo->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT))
    dev->robust_buffer_access2 = r2->robustBufferAccess2 != VK_FALSE;
  for (uint32_t i = 0; i < pCreateInfo->queueCreateInfoCount; ++i) {
    const VkDeviceQueueCreateInfo& q = pCreateInfo->pQueueCreateInfos[i];
    for (uint32_t k = 0; k < q.queueCount; ++k) {
      Queue& queue = dev->queues[dev->queue_count++];
      queue.device = dev;
      queue.family = q.queueFamilyIndex;
      queue.index = k;
      queue.flags = q.flags;
    }
  }
  try {
    dev->workers = std::make_unique<raster::ThreadPool>(pd->thread_count);
    for (uint32_t i = 0; i < dev->queue_count; ++i) dev->queues[i].start();
    start_watchdog(dev);
  } catch (const std::exception&) {
    for (uint32_t i = 0; i < dev->queue_count; ++i) dev->queues[i].shut_down();
    stop_watchdog(dev);
    host_delete(alloc, dev);
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateDevice: cannot start queue threads");
  }
  *pDevice = to_handle<VkDevice>(dev);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyDevice(VkDevice device, const VkAllocationCallbacks* pAllocator) {
  Device* dev = from_handle<Device>(device);
  if (!dev) return;
  for (uint32_t i = 0; i < dev->queue_count; ++i) dev->queues[i].shut_down();
  stop_watchdog(dev);  // after the queues: a worker stuck in a shader is stopped by it
  host_delete(choose_allocator(pAllocator, dev->allocator), dev);
}

static Queue* find_queue(Device* dev, uint32_t family, uint32_t index, VkDeviceQueueCreateFlags flags) {
  for (uint32_t i = 0; i < dev->queue_count; ++i) {
    Queue& q = dev->queues[i];
    if (q.family == family && q.index == index && q.flags == flags) return &q;
  }
  return nullptr;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceQueue(VkDevice device, uint32_t family, uint32_t index, VkQueue* pQueue) {
  *pQueue = to_handle<VkQueue>(find_queue(from_handle<Device>(device), family, index, 0));
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceQueue2(VkDevice device, const VkDeviceQueueInfo2* pInfo, VkQueue* pQueue) {
  *pQueue = to_handle<VkQueue>(
      find_queue(from_handle<Device>(device), pInfo->queueFamilyIndex, pInfo->queueIndex, pInfo->flags));
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_DeviceWaitIdle(VkDevice device) {
  Device* dev = from_handle<Device>(device);
  for (uint32_t i = 0; i < dev->queue_count; ++i) dev->queues[i].wait_idle();
  return device_lost(dev) ? VK_ERROR_DEVICE_LOST : VK_SUCCESS;
}

// Private data: slots are plain ids; values live in a map on the device.
struct PrivateDataSlot : Object {
  PrivateDataSlot() : Object(VK_OBJECT_TYPE_PRIVATE_DATA_SLOT) {}
};

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreatePrivateDataSlot(VkDevice device, const VkPrivateDataSlotCreateInfo*,
                                                            const VkAllocationCallbacks* pAllocator,
                                                            VkPrivateDataSlot* pSlot) {
  Device* dev = from_handle<Device>(device);
  const VkAllocationCallbacks* alloc = choose_allocator(pAllocator, dev->allocator);
  auto* slot = host_new<PrivateDataSlot>(alloc, VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!slot) return VK_ERROR_OUT_OF_HOST_MEMORY;
  slot->allocator = alloc;
  *pSlot = to_handle<VkPrivateDataSlot>(slot);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyPrivateDataSlot(VkDevice device, VkPrivateDataSlot slot,
                                                         const VkAllocationCallbacks* pAllocator) {
  auto* s = from_handle<PrivateDataSlot>(slot);
  if (!s) return;
  Device* dev = from_handle<Device>(device);
  {
    std::lock_guard<std::mutex> lock(dev->private_mutex);
    uint64_t key = uint64_t(reinterpret_cast<uintptr_t>(s));
    auto it = dev->private_data.lower_bound({key, 0});
    while (it != dev->private_data.end() && it->first.first == key) it = dev->private_data.erase(it);
  }
  host_delete(choose_allocator(pAllocator, s->allocator), s);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_SetPrivateData(VkDevice device, VkObjectType, uint64_t handle,
                                                     VkPrivateDataSlot slot, uint64_t data) {
  Device* dev = from_handle<Device>(device);
  try {
    std::lock_guard<std::mutex> lock(dev->private_mutex);
    dev->private_data[{uint64_t(reinterpret_cast<uintptr_t>(slot)), handle}] = data;
  } catch (const std::bad_alloc&) {
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPrivateData(VkDevice device, VkObjectType, uint64_t handle,
                                                 VkPrivateDataSlot slot, uint64_t* pData) {
  Device* dev = from_handle<Device>(device);
  std::lock_guard<std::mutex> lock(dev->private_mutex);
  auto it = dev->private_data.find({uint64_t(reinterpret_cast<uintptr_t>(slot)), handle});
  *pData = it == dev->private_data.end() ? 0 : it->second;
}
