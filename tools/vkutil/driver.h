// One Vulkan driver opened in this process by its ICD manifest: the loader
// reads VK_ICD_FILENAMES at each vkCreateInstance, so Mosaic and lavapipe can be
// compared side by side in one run. Shared by the compute and scene runners.
#pragma once
#include <vulkan/vulkan.h>

#include <string>

namespace mosaic_tools {

class Driver {
 public:
  explicit Driver(const std::string& icd_manifest);
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  bool ok() const { return device != VK_NULL_HANDLE; }
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::string name, error;

  // A host-visible, coherent, persistently mapped buffer.
  struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* map = nullptr;
  };
  Buffer make_buffer(VkDeviceSize size, VkBufferUsageFlags usage) const;
  void destroy(Buffer& b) const;
  uint32_t memory_type(uint32_t bits, VkMemoryPropertyFlags want) const;
};

// Manifests: Mosaic's from the build tree (or VK_ICD_FILENAMES when it names
// Mosaic), lavapipe's from the system.
std::string mosaic_manifest();
std::string lavapipe_manifest();

}  // namespace mosaic_tools
