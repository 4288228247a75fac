// Per-worker bump allocation for primitives, bins and scratch (no locks, no
// per-primitive malloc). Blocks are kept across flushes.
#include <algorithm>
#include <cstdlib>
#include <new>

#include "raster/draw_internal.h"

namespace mosaic::raster::detail {

Arena::~Arena() {
  for (Block* b = head_; b;) {
    Block* n = b->next;
    std::free(b);
    b = n;
  }
}

void* Arena::alloc(size_t bytes, size_t align) {
  for (;;) {
    if (head_) {
      size_t base = reinterpret_cast<size_t>(head_ + 1);
      size_t p = (base + head_->top + align - 1) & ~(align - 1);
      if (p + bytes <= base + head_->size) {
        used_ += p + bytes - (base + head_->top);
        head_->top = p + bytes - base;
        return reinterpret_cast<void*>(p);
      }
    }
    // Blocks grow from 64 KiB to 1 MiB: small passes stay small.
    size_t want = head_ ? std::min<size_t>(head_->size * 2, size_t(1) << 20) : size_t(64) << 10;
    size_t size = bytes + align > want ? bytes + align : want;
    Block* b = static_cast<Block*>(std::malloc(sizeof(Block) + size));
    if (!b) throw std::bad_alloc();
    b->next = head_;
    b->size = size;
    b->top = 0;
    head_ = b;
  }
}

void Arena::reset() {
  // Free all but one block: a huge flush should not keep its memory forever.
  if (!head_) return;
  Block* keep = head_;
  for (Block* b = head_->next; b;) {
    Block* n = b->next;
    std::free(b);
    b = n;
  }
  keep->next = nullptr;
  keep->top = 0;
  head_ = keep;
  used_ = 0;
}

}  // namespace mosaic::raster::detail
