#include "icd/alloc.h"

#include <cstdlib>
#include <cstring>

namespace mosaic {

// Default allocations carry a small header with their size so that realloc works
// for aligned blocks, as the callbacks' pfnReallocation must.
namespace {
struct Header {
  size_t size;
  size_t offset;  // from the start of the malloc block to the user pointer
};

void* default_alloc(size_t size, size_t align) {
  if (align < alignof(Header)) align = alignof(Header);
  size_t total = size + align + sizeof(Header);
  char* raw = static_cast<char*>(std::malloc(total));
  if (!raw) return nullptr;
  uintptr_t user = (reinterpret_cast<uintptr_t>(raw) + sizeof(Header) + align - 1) & ~(uintptr_t(align) - 1);
  Header* h = reinterpret_cast<Header*>(user) - 1;
  h->size = size;
  h->offset = user - reinterpret_cast<uintptr_t>(raw);
  return reinterpret_cast<void*>(user);
}

void default_free(void* p) {
  if (!p) return;
  Header* h = static_cast<Header*>(p) - 1;
  std::free(static_cast<char*>(p) - h->offset);
}
}  // namespace

void* host_alloc(const VkAllocationCallbacks* a, size_t size, size_t align, VkSystemAllocationScope scope) {
  if (size == 0) size = 1;
  if (a) return a->pfnAllocation(a->pUserData, size, align, scope);
  return default_alloc(size, align);
}

void* host_realloc(const VkAllocationCallbacks* a, void* old, size_t size, size_t align,
                   VkSystemAllocationScope scope) {
  if (a) return a->pfnReallocation(a->pUserData, old, size, align, scope);
  void* p = default_alloc(size, align);
  if (p && old) {
    size_t old_size = (static_cast<Header*>(old) - 1)->size;
    std::memcpy(p, old, old_size < size ? old_size : size);
    default_free(old);
  }
  return p;
}

void host_free(const VkAllocationCallbacks* a, void* p) {
  if (!p) return;
  if (a) {
    a->pfnFree(a->pUserData, p);
    return;
  }
  default_free(p);
}

}  // namespace mosaic
