// Descriptor set layouts, pools and sets. A set stores its descriptors in the
// shader ABI's own form (abi::DescriptorSet), so binding it costs nothing and
// compiled code reads it directly; dynamic offsets are applied at dispatch.
#pragma once
#include <vector>

#include "compiler/shader_abi.h"
#include "icd/device.h"

namespace mosaic {

struct Sampler;

struct DescriptorBindingInfo {
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;  // MAX_ENUM: binding number unused
  uint32_t count = 0;
  uint32_t first_element = 0;  // index of element 0 in the set's element array
  uint32_t first_dynamic = 0;  // index of its first dynamic offset (dynamic buffers only)
  const Sampler* const* immutable_samplers = nullptr;  // into the layout's own storage, or null
  // Inline uniform blocks: one element (a uniform buffer descriptor) over
  // `inline_bytes` bytes of the set's own storage, from `inline_offset`.
  uint32_t inline_bytes = 0, inline_offset = 0;
};

struct DescriptorSetLayout : Object {
  DescriptorSetLayout() : Object(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT) {}
  std::vector<DescriptorBindingInfo> bindings;  // indexed by binding number
  std::vector<const Sampler*> immutable_samplers;
  uint32_t element_count = 0;
  uint32_t dynamic_count = 0;
  uint32_t inline_bytes = 0;  // storage of all inline uniform blocks
};

inline bool is_dynamic_buffer(VkDescriptorType t) {
  return t == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC || t == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC;
}

struct DescriptorPool;

// One allocation holds the set, its binding table and its elements.
struct DescriptorSet : Object {
  DescriptorSet() : Object(VK_OBJECT_TYPE_DESCRIPTOR_SET) {}
  DescriptorPool* pool = nullptr;
  uint32_t binding_count = 0;
  uint32_t element_count = 0;
  uint32_t dynamic_count = 0;
  DescriptorBindingInfo* info = nullptr;  // [binding_count], copied from the layout
  abi::DescriptorBinding* bindings = nullptr;  // [binding_count]
  abi::Descriptor* elements = nullptr;         // [element_count]
  uint8_t* inline_data = nullptr;              // inline uniform blocks' bytes
  uint32_t inline_bytes = 0;

  abi::DescriptorSet abi_set() const { return {bindings, binding_count}; }
};

struct DescriptorPool : Object {
  DescriptorPool() : Object(VK_OBJECT_TYPE_DESCRIPTOR_POOL) {}
  uint32_t max_sets = 0;
  std::vector<DescriptorSet*> sets;
};

struct PipelineLayout : Object {
  PipelineLayout() : Object(VK_OBJECT_TYPE_PIPELINE_LAYOUT) {}
  static constexpr uint32_t kMaxSets = 8;
  uint32_t set_count = 0;
  uint32_t dynamic_offset_start[kMaxSets] = {};  // first dynamic offset of each set, in binding order
  uint32_t dynamic_count[kMaxSets] = {};
  uint32_t push_constant_size = 0;
};

}  // namespace mosaic
