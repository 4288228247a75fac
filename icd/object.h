// Base of every Mosaic Vulkan object, and the handle <-> object casts.
// Dispatchable objects (instance, physical device, device, queue, command buffer)
// start with the loader's dispatch slot, as the loader interface requires.
#pragma once
#include <vulkan/vk_icd.h>
#include <vulkan/vulkan.h>

#include <cstdio>
#include <new>

#include "icd/alloc.h"

namespace mosaic {

struct Object {
  VkObjectType object_type;
  const VkAllocationCallbacks* allocator = nullptr;  // the callbacks it was created with
  explicit Object(VkObjectType t) : object_type(t) {}
};

struct DispatchableObject {
  VK_LOADER_DATA loader_data;  // must be first: the loader writes its dispatch table here
  VkObjectType object_type;
  const VkAllocationCallbacks* allocator = nullptr;
  explicit DispatchableObject(VkObjectType t) : object_type(t) { set_loader_magic_value(this); }
};

template <class T, class H>
inline T* from_handle(H h) {
  return reinterpret_cast<T*>(h);
}
template <class H, class T>
inline H to_handle(T* obj) {
  return reinterpret_cast<H>(obj);
}

// MOSAIC_DEBUG=1 prints why a call failed.
bool debug_enabled();
void debug_message(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
#define MOSAIC_FAIL(result, ...)      \
  do {                                \
    if (::mosaic::debug_enabled())    \
      ::mosaic::debug_message(__VA_ARGS__); \
    return (result);                  \
  } while (0)

// Walks a pNext chain for a structure of the given type.
template <class T>
const T* find_in_chain(const void* chain, VkStructureType type) {
  for (auto* s = static_cast<const VkBaseInStructure*>(chain); s; s = s->pNext)
    if (s->sType == type) return reinterpret_cast<const T*>(s);
  return nullptr;
}
template <class T>
T* find_in_chain_mut(void* chain, VkStructureType type) {
  for (auto* s = static_cast<VkBaseOutStructure*>(chain); s; s = s->pNext)
    if (s->sType == type) return reinterpret_cast<T*>(s);
  return nullptr;
}

// Fills a Vulkan "count + array" query: returns VK_INCOMPLETE when the array is short.
template <class T>
VkResult fill_array(uint32_t* count, T* out, const T* items, uint32_t n) {
  if (!out) {
    *count = n;
    return VK_SUCCESS;
  }
  uint32_t written = *count < n ? *count : n;
  for (uint32_t i = 0; i < written; ++i) out[i] = items[i];
  *count = written;
  return written < n ? VK_INCOMPLETE : VK_SUCCESS;
}

}  // namespace mosaic
