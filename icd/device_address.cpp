#include "icd/device_address.h"

#include <algorithm>

namespace mosaic {

void DeviceAddressRegistry::add(const void* owner, const void* memory, uint64_t begin, uint64_t end) {
  std::lock_guard<std::mutex> lock(mutex_);
  buffers_[owner] = Entry{memory, begin, end};
  rebuild();
}

void DeviceAddressRegistry::remove(const void* owner) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (buffers_.erase(owner)) rebuild();
}

void DeviceAddressRegistry::remove_memory(const void* memory) {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t before = buffers_.size();
  std::erase_if(buffers_, [&](const auto& kv) { return kv.second.memory == memory; });
  if (buffers_.size() != before) rebuild();
}

std::shared_ptr<const AddressRanges> DeviceAddressRegistry::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return merged_;
}

// Buffers may alias (share memory): overlapping and touching ranges merge, so
// that one binary search finds the range holding an address.
void DeviceAddressRegistry::rebuild() {
  auto ranges = std::make_shared<AddressRanges>();
  for (const auto& [owner, e] : buffers_) ranges->push_back({e.begin, e.end});
  std::sort(ranges->begin(), ranges->end(), [](const abi::AddressRange& a, const abi::AddressRange& b) { return a.begin < b.begin; });
  AddressRanges out;
  for (const abi::AddressRange& r : *ranges) {
    if (!out.empty() && r.begin <= out.back().end) out.back().end = std::max(out.back().end, r.end);
    else out.push_back(r);
  }
  *ranges = std::move(out);
  merged_ = std::move(ranges);
}

}  // namespace mosaic
