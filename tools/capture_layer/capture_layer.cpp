// VK_LAYER_MOSAIC_capture: a Vulkan layer that works with any driver. At the
// presentation of frame MOSAIC_CAPTURE_FRAME (1 = the first vkQueuePresentKHR)
// it copies the presented swapchain image into a host-visible buffer with the
// application's own device and queue, after the work the present waits for,
// and writes it to MOSAIC_CAPTURE_PNG. At vkDestroyDevice it writes the number
// of presents and the time per frame to MOSAIC_CAPTURE_TIMES (if set).
// MOSAIC_CAPTURE_EXIT_AFTER=N ends the process after its N-th present (with
// the times written), for programs that run until their window is closed.
// Enabled with VK_LAYER_PATH=<build>/tools/capture_layer and
// VK_INSTANCE_LAYERS=VK_LAYER_MOSAIC_capture; tools/mosaic-compare uses it.
#include <vulkan/vk_layer.h>
#include <vulkan/vulkan.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "tools/imagediff/png_io.h"

#define LAYER_EXPORT extern "C" __attribute__((visibility("default")))

namespace {

using Clock = std::chrono::steady_clock;

// Dispatchable handles of one instance or device share the loader's dispatch pointer.
void* key_of(const void* handle) { return *static_cast<void* const*>(handle); }

struct InstanceData {
  VkInstance instance;
  PFN_vkGetInstanceProcAddr next_gipa;
};

#define CAPTURE_DEVICE_FUNCTIONS(X)                                                                      \
  X(DestroyDevice) X(GetDeviceQueue) X(GetDeviceQueue2) X(CreateSwapchainKHR) X(DestroySwapchainKHR)   \
  X(GetSwapchainImagesKHR) X(QueuePresentKHR) X(CreateCommandPool) X(DestroyCommandPool)                \
  X(AllocateCommandBuffers) X(BeginCommandBuffer) X(EndCommandBuffer) X(CmdPipelineBarrier)             \
  X(CmdCopyImageToBuffer) X(QueueSubmit) X(CreateBuffer) X(DestroyBuffer) X(GetBufferMemoryRequirements) \
  X(AllocateMemory) X(FreeMemory) X(BindBufferMemory) X(MapMemory) X(CreateFence) X(WaitForFences)      \
  X(DestroyFence) X(CreateSemaphore) X(DestroySemaphore)

struct DeviceData {
  VkDevice device;
  PFN_vkGetDeviceProcAddr next_gdpa;
  PFN_vkSetDeviceLoaderData set_loader_data;
  VkPhysicalDeviceMemoryProperties memory;
#define CAPTURE_DECLARE(f) PFN_vk##f f = nullptr;
  CAPTURE_DEVICE_FUNCTIONS(CAPTURE_DECLARE)
#undef CAPTURE_DECLARE
  std::map<VkQueue, uint32_t> queue_family;
  std::vector<VkSemaphore> capture_semaphores;  // kept until the device goes: a present may still hold one
  std::vector<Clock::time_point> presents;
};

struct SwapchainData {
  VkFormat format;
  VkExtent2D extent;
  std::vector<VkImage> images;
};

std::mutex g_mutex;
std::map<void*, InstanceData> g_instances;
std::map<void*, DeviceData> g_devices;
std::map<VkSwapchainKHR, SwapchainData> g_swapchains;

DeviceData* device_data(const void* handle) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto it = g_devices.find(key_of(handle));
  return it == g_devices.end() ? nullptr : &it->second;
}

long capture_frame() {
  const char* v = std::getenv("MOSAIC_CAPTURE_FRAME");
  return v ? std::strtol(v, nullptr, 10) : 0;
}

template <class T>
const T* find_link(const void* chain, VkStructureType type, VkLayerFunction function) {
  for (auto* s = static_cast<const VkBaseInStructure*>(chain); s; s = s->pNext)
    if (s->sType == type && reinterpret_cast<const T*>(s)->function == function) return reinterpret_cast<const T*>(s);
  return nullptr;
}

VKAPI_ATTR VkResult VKAPI_CALL CreateInstance(const VkInstanceCreateInfo* pCreateInfo,
                                              const VkAllocationCallbacks* pAllocator, VkInstance* pInstance) {
  auto* link = const_cast<VkLayerInstanceCreateInfo*>(find_link<VkLayerInstanceCreateInfo>(
      pCreateInfo->pNext, VK_STRUCTURE_TYPE_LOADER_INSTANCE_CREATE_INFO, VK_LAYER_LINK_INFO));
  if (!link || !link->u.pLayerInfo) return VK_ERROR_INITIALIZATION_FAILED;
  PFN_vkGetInstanceProcAddr next = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
  link->u.pLayerInfo = link->u.pLayerInfo->pNext;
  auto create = reinterpret_cast<PFN_vkCreateInstance>(next(VK_NULL_HANDLE, "vkCreateInstance"));
  VkResult r = create(pCreateInfo, pAllocator, pInstance);
  if (r != VK_SUCCESS) return r;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_instances[key_of(*pInstance)] = {*pInstance, next};
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyInstance(VkInstance instance, const VkAllocationCallbacks* pAllocator) {
  PFN_vkGetInstanceProcAddr next;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    auto it = g_instances.find(key_of(instance));
    if (it == g_instances.end()) return;
    next = it->second.next_gipa;
    g_instances.erase(it);
  }
  reinterpret_cast<PFN_vkDestroyInstance>(next(instance, "vkDestroyInstance"))(instance, pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL CreateDevice(VkPhysicalDevice physical, const VkDeviceCreateInfo* pCreateInfo,
                                            const VkAllocationCallbacks* pAllocator, VkDevice* pDevice) {
  auto* link = const_cast<VkLayerDeviceCreateInfo*>(find_link<VkLayerDeviceCreateInfo>(
      pCreateInfo->pNext, VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO, VK_LAYER_LINK_INFO));
  auto* loader_cb = find_link<VkLayerDeviceCreateInfo>(pCreateInfo->pNext, VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO,
                                                       VK_LOADER_DATA_CALLBACK);
  if (!link || !link->u.pLayerInfo || !loader_cb) return VK_ERROR_INITIALIZATION_FAILED;
  PFN_vkGetInstanceProcAddr gipa = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
  PFN_vkGetDeviceProcAddr gdpa = link->u.pLayerInfo->pfnNextGetDeviceProcAddr;
  link->u.pLayerInfo = link->u.pLayerInfo->pNext;
  VkInstance instance;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    auto it = g_instances.find(key_of(physical));
    if (it == g_instances.end()) return VK_ERROR_INITIALIZATION_FAILED;
    instance = it->second.instance;
  }
  auto create = reinterpret_cast<PFN_vkCreateDevice>(gipa(instance, "vkCreateDevice"));
  VkResult r = create(physical, pCreateInfo, pAllocator, pDevice);
  if (r != VK_SUCCESS) return r;
  DeviceData d{};
  d.device = *pDevice;
  d.next_gdpa = gdpa;
  d.set_loader_data = loader_cb->u.pfnSetDeviceLoaderData;
  reinterpret_cast<PFN_vkGetPhysicalDeviceMemoryProperties>(gipa(instance, "vkGetPhysicalDeviceMemoryProperties"))(
      physical, &d.memory);
#define CAPTURE_RESOLVE(f) d.f = reinterpret_cast<PFN_vk##f>(gdpa(*pDevice, "vk" #f));
  CAPTURE_DEVICE_FUNCTIONS(CAPTURE_RESOLVE)
#undef CAPTURE_RESOLVE
  std::lock_guard<std::mutex> lock(g_mutex);
  g_devices[key_of(*pDevice)] = std::move(d);
  return VK_SUCCESS;
}

void write_times(const DeviceData& d) {
  const char* path = std::getenv("MOSAIC_CAPTURE_TIMES");
  if (!path || d.presents.empty()) return;
  FILE* f = std::fopen(path, "w");
  if (!f) return;
  // The first interval includes start-up work (pipeline creation, first uploads).
  double ms = 0;
  size_t n = d.presents.size();
  if (n >= 3) ms = std::chrono::duration<double, std::milli>(d.presents[n - 1] - d.presents[1]).count() / double(n - 2);
  std::fprintf(f, "presents %zu\nms_per_frame %.3f\n", n, ms);
  std::fclose(f);
}

VKAPI_ATTR void VKAPI_CALL DestroyDevice(VkDevice device, const VkAllocationCallbacks* pAllocator) {
  DeviceData d;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    auto it = g_devices.find(key_of(device));
    if (it == g_devices.end()) return;
    d = std::move(it->second);
    g_devices.erase(it);
  }
  write_times(d);
  for (VkSemaphore s : d.capture_semaphores) d.DestroySemaphore(device, s, nullptr);
  d.DestroyDevice(device, pAllocator);
}

VKAPI_ATTR void VKAPI_CALL GetDeviceQueue(VkDevice device, uint32_t family, uint32_t index, VkQueue* pQueue) {
  DeviceData* d = device_data(device);
  d->GetDeviceQueue(device, family, index, pQueue);
  std::lock_guard<std::mutex> lock(g_mutex);
  d->queue_family[*pQueue] = family;
}

VKAPI_ATTR void VKAPI_CALL GetDeviceQueue2(VkDevice device, const VkDeviceQueueInfo2* pInfo, VkQueue* pQueue) {
  DeviceData* d = device_data(device);
  d->GetDeviceQueue2(device, pInfo, pQueue);
  std::lock_guard<std::mutex> lock(g_mutex);
  d->queue_family[*pQueue] = pInfo->queueFamilyIndex;
}

VKAPI_ATTR VkResult VKAPI_CALL CreateSwapchainKHR(VkDevice device, const VkSwapchainCreateInfoKHR* pCreateInfo,
                                                  const VkAllocationCallbacks* pAllocator, VkSwapchainKHR* pSwapchain) {
  DeviceData* d = device_data(device);
  VkSwapchainCreateInfoKHR ci = *pCreateInfo;
  ci.imageUsage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // so that the layer may copy from the images
  VkResult r = d->CreateSwapchainKHR(device, &ci, pAllocator, pSwapchain);
  if (r != VK_SUCCESS) return r;
  SwapchainData s{ci.imageFormat, ci.imageExtent, {}};
  uint32_t n = 0;
  d->GetSwapchainImagesKHR(device, *pSwapchain, &n, nullptr);
  s.images.resize(n);
  d->GetSwapchainImagesKHR(device, *pSwapchain, &n, s.images.data());
  std::lock_guard<std::mutex> lock(g_mutex);
  g_swapchains[*pSwapchain] = std::move(s);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroySwapchainKHR(VkDevice device, VkSwapchainKHR swapchain,
                                               const VkAllocationCallbacks* pAllocator) {
  DeviceData* d = device_data(device);
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_swapchains.erase(swapchain);
  }
  d->DestroySwapchainKHR(device, swapchain, pAllocator);
}

uint32_t host_memory_type(const DeviceData& d, uint32_t bits) {
  const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  for (uint32_t i = 0; i < d.memory.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (d.memory.memoryTypes[i].propertyFlags & want) == want) return i;
  return UINT32_MAX;
}

void image_barrier(DeviceData& d, VkCommandBuffer cb, VkImage image, VkImageLayout from, VkImageLayout to,
                   VkAccessFlags src, VkAccessFlags dst) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src;
  b.dstAccessMask = dst;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  d.CmdPipelineBarrier(cb, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &b);
}

// Copies the image (PRESENT_SRC) after the present's waits, writes the PNG, and
// returns the semaphore the present must wait for instead of the application's.
VkSemaphore capture(DeviceData& d, VkQueue queue, const VkPresentInfoKHR* info, const SwapchainData& s,
                    uint32_t index) {
  VkDevice dev = d.device;
  const uint32_t w = s.extent.width, h = s.extent.height;
  uint32_t family = 0;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    family = d.queue_family[queue];
  }
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = VkDeviceSize(w) * h * 4;
  bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  VkBuffer buffer;
  if (d.CreateBuffer(dev, &bci, nullptr, &buffer) != VK_SUCCESS) return VK_NULL_HANDLE;
  VkMemoryRequirements req;
  d.GetBufferMemoryRequirements(dev, buffer, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = host_memory_type(d, req.memoryTypeBits);
  VkDeviceMemory memory;
  d.AllocateMemory(dev, &mai, nullptr, &memory);
  d.BindBufferMemory(dev, buffer, memory, 0);

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.queueFamilyIndex = family;
  VkCommandPool pool;
  d.CreateCommandPool(dev, &pci, nullptr, &pool);
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cai.commandPool = pool;
  cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cai.commandBufferCount = 1;
  VkCommandBuffer cb;
  d.AllocateCommandBuffers(dev, &cai, &cb);
  d.set_loader_data(dev, cb);  // a command buffer the layer made needs the loader's dispatch
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  d.BeginCommandBuffer(cb, &bi);
  VkImage image = s.images[index];
  image_barrier(d, cb, image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                VK_ACCESS_MEMORY_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {w, h, 1};
  d.CmdCopyImageToBuffer(cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buffer, 1, &region);
  image_barrier(d, cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                VK_ACCESS_TRANSFER_READ_BIT, 0);
  d.EndCommandBuffer(cb);

  VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore done;
  d.CreateSemaphore(dev, &sci, nullptr, &done);
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence;
  d.CreateFence(dev, &fci, nullptr, &fence);
  std::vector<VkPipelineStageFlags> stages(info->waitSemaphoreCount, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT);
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = info->waitSemaphoreCount;
  si.pWaitSemaphores = info->pWaitSemaphores;
  si.pWaitDstStageMask = stages.data();
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb;
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &done;
  d.QueueSubmit(queue, 1, &si, fence);
  d.WaitForFences(dev, 1, &fence, VK_TRUE, UINT64_MAX);

  void* p = nullptr;
  d.MapMemory(dev, memory, 0, VK_WHOLE_SIZE, 0, &p);
  const bool bgra = s.format == VK_FORMAT_B8G8R8A8_UNORM || s.format == VK_FORMAT_B8G8R8A8_SRGB;
  mosaic::imagediff::Image img =
      mosaic::imagediff::image_from_view({static_cast<const uint8_t*>(p), w, h, size_t(w) * 4}, bgra);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // the window shows the image opaque
  std::string error;
  const char* path = std::getenv("MOSAIC_CAPTURE_PNG");
  if (!mosaic::imagediff::save_png(path ? path : "capture.png", img, error))
    std::fprintf(stderr, "VK_LAYER_MOSAIC_capture: %s\n", error.c_str());
  d.DestroyFence(dev, fence, nullptr);
  d.DestroyCommandPool(dev, pool, nullptr);
  d.DestroyBuffer(dev, buffer, nullptr);
  d.FreeMemory(dev, memory, nullptr);
  return done;
}

VKAPI_ATTR VkResult VKAPI_CALL QueuePresentKHR(VkQueue queue, const VkPresentInfoKHR* pInfo) {
  DeviceData* d = device_data(queue);
  size_t frame;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    d->presents.push_back(Clock::now());
    frame = d->presents.size();
  }
  VkPresentInfoKHR info = *pInfo;
  if (long(frame) == capture_frame() && pInfo->swapchainCount > 0) {
    SwapchainData s;
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      s = g_swapchains[pInfo->pSwapchains[0]];
    }
    VkSemaphore done = capture(*d, queue, pInfo, s, pInfo->pImageIndices[0]);
    if (done) {
      std::lock_guard<std::mutex> lock(g_mutex);
      d->capture_semaphores.push_back(done);
    }
    static thread_local VkSemaphore wait;
    wait = done;
    if (done) {
      info.waitSemaphoreCount = 1;
      info.pWaitSemaphores = &wait;
    }
  }
  VkResult r = d->QueuePresentKHR(queue, &info);
  static const long exit_after = [] {
    const char* v = std::getenv("MOSAIC_CAPTURE_EXIT_AFTER");
    return v ? std::atol(v) : 0L;
  }();
  if (exit_after > 0 && long(frame) >= exit_after) {
    DeviceData copy;
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      copy.presents = d->presents;
    }
    write_times(copy);
    std::fflush(nullptr);
    std::_Exit(0);
  }
  return r;
}

PFN_vkVoidFunction device_function(const char* name) {
  static const std::map<std::string, PFN_vkVoidFunction> functions = {
      {"vkDestroyDevice", reinterpret_cast<PFN_vkVoidFunction>(&DestroyDevice)},
      {"vkGetDeviceQueue", reinterpret_cast<PFN_vkVoidFunction>(&GetDeviceQueue)},
      {"vkGetDeviceQueue2", reinterpret_cast<PFN_vkVoidFunction>(&GetDeviceQueue2)},
      {"vkCreateSwapchainKHR", reinterpret_cast<PFN_vkVoidFunction>(&CreateSwapchainKHR)},
      {"vkDestroySwapchainKHR", reinterpret_cast<PFN_vkVoidFunction>(&DestroySwapchainKHR)},
      {"vkQueuePresentKHR", reinterpret_cast<PFN_vkVoidFunction>(&QueuePresentKHR)},
  };
  auto it = functions.find(name);
  return it == functions.end() ? nullptr : it->second;
}

// The layer's own proc-address functions are internal: taking the address of
// the exported names would give libvulkan's (the same names, found first).

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL GetDeviceProcAddr(VkDevice device, const char* pName);

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL GetInstanceProcAddr(VkInstance instance, const char* pName) {
  if (!std::strcmp(pName, "vkGetInstanceProcAddr")) return reinterpret_cast<PFN_vkVoidFunction>(&GetInstanceProcAddr);
  if (!std::strcmp(pName, "vkGetDeviceProcAddr")) return reinterpret_cast<PFN_vkVoidFunction>(&GetDeviceProcAddr);
  if (!std::strcmp(pName, "vkCreateInstance")) return reinterpret_cast<PFN_vkVoidFunction>(&CreateInstance);
  if (!std::strcmp(pName, "vkDestroyInstance")) return reinterpret_cast<PFN_vkVoidFunction>(&DestroyInstance);
  if (!std::strcmp(pName, "vkCreateDevice")) return reinterpret_cast<PFN_vkVoidFunction>(&CreateDevice);
  if (PFN_vkVoidFunction f = device_function(pName)) return f;
  if (!instance) return nullptr;
  PFN_vkGetInstanceProcAddr next;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    auto it = g_instances.find(key_of(instance));
    if (it == g_instances.end()) return nullptr;
    next = it->second.next_gipa;
  }
  return next(instance, pName);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL GetDeviceProcAddr(VkDevice device, const char* pName) {
  if (!std::strcmp(pName, "vkGetDeviceProcAddr")) return reinterpret_cast<PFN_vkVoidFunction>(&GetDeviceProcAddr);
  DeviceData* d = device_data(device);
  if (!d) return nullptr;
  if (PFN_vkVoidFunction f = device_function(pName)) {
    // Only what the next layer or driver offers on this device.
    return d->next_gdpa(device, pName) ? f : nullptr;
  }
  return d->next_gdpa(device, pName);
}

}  // namespace

LAYER_EXPORT VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetInstanceProcAddr(VkInstance instance, const char* pName) {
  return GetInstanceProcAddr(instance, pName);
}

LAYER_EXPORT VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetDeviceProcAddr(VkDevice device, const char* pName) {
  return GetDeviceProcAddr(device, pName);
}

LAYER_EXPORT VKAPI_ATTR VkResult VKAPI_CALL vkNegotiateLoaderLayerInterfaceVersion(VkNegotiateLayerInterface* pVersion) {
  if (pVersion->loaderLayerInterfaceVersion < 2) return VK_ERROR_INITIALIZATION_FAILED;
  pVersion->loaderLayerInterfaceVersion = 2;
  pVersion->pfnGetInstanceProcAddr = &GetInstanceProcAddr;
  pVersion->pfnGetDeviceProcAddr = &GetDeviceProcAddr;
  pVersion->pfnGetPhysicalDeviceProcAddr = nullptr;
  return VK_SUCCESS;
}
