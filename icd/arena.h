// A bump allocator for command recording: commands and their arrays are
// appended to chunks taken from the pool's allocation callbacks, and all freed
// together when the command buffer is reset or freed.
#pragma once
#include <cstddef>
#include <cstdint>

#include "icd/alloc.h"

namespace mosaic {

class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  ~Arena() { release(); }

  void set_allocator(const VkAllocationCallbacks* a) { allocator_ = a; }
  // nullptr when the host is out of memory.
  void* alloc(size_t size, size_t align);
  // Frees every chunk except the first, which is kept for the next recording.
  void reset();
  void release();

 private:
  struct Chunk {
    Chunk* next;
    size_t size;  // usable bytes after the header
  };
  static constexpr size_t kChunkSize = 16 * 1024;
  const VkAllocationCallbacks* allocator_ = nullptr;
  Chunk* head_ = nullptr;  // newest chunk first
  size_t used_ = 0;        // bytes used in head_
};

}  // namespace mosaic
