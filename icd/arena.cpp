#include "icd/arena.h"

namespace mosaic {

void* Arena::alloc(size_t size, size_t align) {
  if (head_) {
    size_t start = (used_ + align - 1) & ~(align - 1);
    if (start + size <= head_->size) {
      used_ = start + size;
      return reinterpret_cast<uint8_t*>(head_ + 1) + start;
    }
  }
  size_t want = size + align > kChunkSize ? size + align : kChunkSize;
  auto* c = static_cast<Chunk*>(host_alloc(allocator_, sizeof(Chunk) + want, 16, VK_SYSTEM_ALLOCATION_SCOPE_OBJECT));
  if (!c) return nullptr;
  c->next = head_;
  c->size = want;
  head_ = c;
  uintptr_t base = reinterpret_cast<uintptr_t>(c + 1);
  size_t start = ((base + align - 1) & ~(uintptr_t(align) - 1)) - base;
  used_ = start + size;
  return reinterpret_cast<uint8_t*>(c + 1) + start;
}

void Arena::reset() {
  if (!head_) return;
  Chunk* keep = head_;
  while (keep->next) keep = keep->next;  // the oldest chunk
  for (Chunk* c = head_; c != keep;) {
    Chunk* n = c->next;
    host_free(allocator_, c);
    c = n;
  }
  keep->next = nullptr;
  head_ = keep;
  used_ = 0;
}

void Arena::release() {
  for (Chunk* c = head_; c;) {
    Chunk* n = c->next;
    host_free(allocator_, c);
    c = n;
  }
  head_ = nullptr;
  used_ = 0;
}

}  // namespace mosaic
