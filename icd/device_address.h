// bufferDeviceAddress: a buffer's device address is the host pointer of its
// memory (the memory is host memory). Shaders may form any 64-bit address, so
// the device keeps the ranges of the buffers created with
// VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT that are bound to memory, and every
// PhysicalStorageBuffer access is checked against them (compiler/ir_eval.h
// physical_word): outside them loads give 0 and stores are dropped.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "compiler/shader_abi.h"

namespace mosaic {

using AddressRanges = std::vector<abi::AddressRange>;  // sorted, disjoint

class DeviceAddressRegistry {
 public:
  // `owner` (the buffer) names the entry; `memory` is its VkDeviceMemory.
  void add(const void* owner, const void* memory, uint64_t begin, uint64_t end);
  void remove(const void* owner);
  void remove_memory(const void* memory);  // vkFreeMemory: its buffers become unreachable
  // What a command executed now sees; stays valid while the caller holds it.
  std::shared_ptr<const AddressRanges> snapshot() const;

 private:
  struct Entry {
    const void* memory;
    uint64_t begin, end;
  };
  void rebuild();  // with mutex_ held

  mutable std::mutex mutex_;
  std::map<const void*, Entry> buffers_;
  std::shared_ptr<const AddressRanges> merged_ = std::make_shared<AddressRanges>();
};

}  // namespace mosaic
