#include "tools/vkutil/driver.h"

#include <dlfcn.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <cstring>

namespace mosaic_tools {

std::string mosaic_manifest() {
  if (const char* v = std::getenv("VK_ICD_FILENAMES"))
    if (std::strstr(v, "mosaic")) return v;
  if (const char* b = std::getenv("MOSAIC_BINARY_DIR")) return std::string(b) + "/mosaic_icd.x86_64.json";
  return MOSAIC_DEFAULT_MANIFEST;  // the build tree this was built in
}

std::string lavapipe_manifest() { return "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"; }

static VKAPI_ATTR VkBool32 VKAPI_CALL on_validation(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                    VkDebugUtilsMessageTypeFlagsEXT,
                                                    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT)
    static_cast<Driver*>(user)->validation_errors.push_back(data->pMessage ? data->pMessage : "?");
  return VK_FALSE;
}

// The reference driver is kept loaded for the life of the process: lavapipe
// keeps allocations reachable only from its own static data, which the loader's
// dlclose at vkDestroyInstance would unmap, so LeakSanitizer would report them
// as leaks of an unknown module. Mosaic itself is not pinned: its leaks count.
static void pin_reference_driver(const std::string& manifest) {
  if (manifest.find("mosaic") != std::string::npos) return;
  std::ifstream f(manifest);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  size_t k = text.find("\"library_path\"");
  if (k == std::string::npos) return;
  size_t a = text.find('"', text.find(':', k) + 1), b = text.find('"', a + 1);
  if (a == std::string::npos || b == std::string::npos) return;
  dlopen(text.substr(a + 1, b - a - 1).c_str(), RTLD_NOW | RTLD_NODELETE);
}

Driver::Driver(const std::string& icd_manifest, bool validation) {
  pin_reference_driver(icd_manifest);
  // Select the driver for this instance only, then put the environment back.
  const char* old = std::getenv("VK_ICD_FILENAMES");
  std::string saved = old ? old : "";
  setenv("VK_ICD_FILENAMES", icd_manifest.c_str(), 1);
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  VkDebugUtilsMessengerCreateInfoEXT dbg{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  dbg.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  dbg.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
  dbg.pfnUserCallback = on_validation;
  dbg.pUserData = this;
  if (validation) {
    ici.pNext = &dbg;
    ici.enabledLayerCount = 1;
    ici.ppEnabledLayerNames = &layer;
    ici.enabledExtensionCount = 1;
    ici.ppEnabledExtensionNames = &ext;
  }
  VkResult r = vkCreateInstance(&ici, nullptr, &instance);
  if (old)
    setenv("VK_ICD_FILENAMES", saved.c_str(), 1);
  else
    unsetenv("VK_ICD_FILENAMES");
  if (r != VK_SUCCESS) {
    error = "vkCreateInstance failed for " + icd_manifest;
    instance = VK_NULL_HANDLE;
    return;
  }
  if (validation) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    if (create) create(instance, &dbg, nullptr, &messenger);
  }
  uint32_t n = 1;
  r = vkEnumeratePhysicalDevices(instance, &n, &physical);
  if ((r != VK_SUCCESS && r != VK_INCOMPLETE) || n == 0) {
    error = "no physical device for " + icd_manifest;
    return;
  }
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(physical, &p);
  name = p.deviceName;
  float prio = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, 0, 1, &prio};
  // Every feature the driver reports is enabled, so scenes and kernels may use
  // any of them (the validation layer checks each use against the enabled set).
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
  VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &f12};
  VkPhysicalDeviceFeatures2 have{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f11};
  // VK_EXT_line_rasterization where the driver has it, so scenes may pick a line mode.
  const char* line_ext = VK_EXT_LINE_RASTERIZATION_EXTENSION_NAME;
  uint32_t ext_count = 0;
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &ext_count, nullptr);
  std::vector<VkExtensionProperties> exts(ext_count);
  vkEnumerateDeviceExtensionProperties(physical, nullptr, &ext_count, exts.data());
  bool lines = false;
  for (const VkExtensionProperties& e : exts) lines |= std::strcmp(e.extensionName, line_ext) == 0;
  VkPhysicalDeviceLineRasterizationFeaturesEXT line_features{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_FEATURES_EXT, f13.pNext};
  if (lines) f13.pNext = &line_features;
  vkGetPhysicalDeviceFeatures2(physical, &have);
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &have};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = lines ? 1 : 0;
  dci.ppEnabledExtensionNames = &line_ext;
  if (vkCreateDevice(physical, &dci, nullptr, &device) != VK_SUCCESS) {
    error = "vkCreateDevice failed";
    device = VK_NULL_HANDLE;
    return;
  }
  vkGetDeviceQueue(device, 0, 0, &queue);
}

Driver::~Driver() {
  if (device) vkDestroyDevice(device, nullptr);
  if (messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance, messenger, nullptr);
  }
  if (instance) vkDestroyInstance(instance, nullptr);
}

uint32_t Driver::memory_type(uint32_t bits, VkMemoryPropertyFlags want) const {
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(physical, &mp);
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) return i;
  return 0;
}

Driver::Buffer Driver::make_buffer(VkDeviceSize size, VkBufferUsageFlags usage) const {
  Buffer b;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = size ? size : 4;
  bci.usage = usage;
  vkCreateBuffer(device, &bci, nullptr, &b.buffer);
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device, b.buffer, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size,
                           memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                               VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)};
  vkAllocateMemory(device, &mai, nullptr, &b.memory);
  vkBindBufferMemory(device, b.buffer, b.memory, 0);
  vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.map);
  return b;
}

void Driver::destroy(Buffer& b) const {
  vkDestroyBuffer(device, b.buffer, nullptr);
  vkFreeMemory(device, b.memory, nullptr);
  b = Buffer{};
}

}  // namespace mosaic_tools
