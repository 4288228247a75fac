// Host memory for Vulkan objects, through the application's VkAllocationCallbacks
// when it gives them (DESIGN §6). Objects remember the callbacks they were made
// with, so that destruction frees through the same ones.
#pragma once
#include <vulkan/vulkan.h>
#include <cstddef>
#include <new>
#include <utility>

namespace mosaic {

// The callbacks that apply: the call's own, else the parent object's, else the default.
inline const VkAllocationCallbacks* choose_allocator(const VkAllocationCallbacks* call,
                                                     const VkAllocationCallbacks* parent) {
  return call ? call : parent;
}

void* host_alloc(const VkAllocationCallbacks* a, size_t size, size_t align,
                 VkSystemAllocationScope scope);
void* host_realloc(const VkAllocationCallbacks* a, void* old, size_t size, size_t align,
                   VkSystemAllocationScope scope);
void host_free(const VkAllocationCallbacks* a, void* p);

// Constructs a T in memory from the callbacks; nullptr when allocation fails.
template <class T, class... Args>
T* host_new(const VkAllocationCallbacks* a, VkSystemAllocationScope scope, Args&&... args) {
  void* mem = host_alloc(a, sizeof(T), alignof(T), scope);
  if (!mem) return nullptr;
  return new (mem) T(std::forward<Args>(args)...);
}

template <class T>
void host_delete(const VkAllocationCallbacks* a, T* obj) {
  if (!obj) return;
  obj->~T();
  host_free(a, obj);
}

// A std allocator over VkAllocationCallbacks, for containers inside objects. It
// throws std::bad_alloc, which entry points turn into VK_ERROR_OUT_OF_HOST_MEMORY.
template <class T>
struct HostAllocator {
  using value_type = T;
  const VkAllocationCallbacks* callbacks = nullptr;
  VkSystemAllocationScope scope = VK_SYSTEM_ALLOCATION_SCOPE_OBJECT;
  HostAllocator() = default;
  HostAllocator(const VkAllocationCallbacks* c, VkSystemAllocationScope s) : callbacks(c), scope(s) {}
  template <class U>
  HostAllocator(const HostAllocator<U>& o) : callbacks(o.callbacks), scope(o.scope) {}
  T* allocate(size_t n) {
    void* p = host_alloc(callbacks, n * sizeof(T), alignof(T), scope);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) { host_free(callbacks, p); }
  template <class U>
  bool operator==(const HostAllocator<U>& o) const { return callbacks == o.callbacks; }
};

}  // namespace mosaic
