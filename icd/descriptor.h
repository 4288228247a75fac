// Descriptor set layouts, pools and sets. A set stores its descriptors in the
// shader ABI's own form (abi::DescriptorSet), so binding it costs nothing and
// compiled code reads it directly; dynamic offsets are applied at dispatch.
#pragma once
#include <vector>

#include "compiler/shader_abi.h"
#include "icd/device.h"

namespace mosaic {

struct Sampler;

// maxPerSetDescriptors, and the most elements a variable-count binding may have.
constexpr uint32_t kMaxPerSetDescriptors = 1u << 20;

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
  bool push = false;          // VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR
  // The binding with VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT (the
  // highest binding number, so its elements come last), or UINT32_MAX.
  uint32_t variable_binding = UINT32_MAX;
};

// A copy of `src` whose immutable-sampler pointers point into dst's own array
// (pipeline layouts keep their push-descriptor set layout this way).
void copy_set_layout(DescriptorSetLayout& dst, const DescriptorSetLayout& src);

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

// A set of layout `l` in caller-provided memory of descriptor_set_bytes(l)
// bytes (max_align_t-aligned): from a pool, or a command buffer's arena for
// push descriptors. Elements start empty (null), immutable samplers filled in.
// `variable_count` (descriptorBindingVariableDescriptorCount) is the element
// count of the layout's variable binding, at most its descriptorCount;
// UINT32_MAX for the full count.
size_t descriptor_set_bytes(const DescriptorSetLayout* l, uint32_t variable_count = UINT32_MAX);
DescriptorSet* construct_descriptor_set(void* mem, const DescriptorSetLayout* l, uint32_t variable_count = UINT32_MAX);

struct DescriptorUpdateTemplate : Object {
  DescriptorUpdateTemplate() : Object(VK_OBJECT_TYPE_DESCRIPTOR_UPDATE_TEMPLATE) {}
  std::vector<VkDescriptorUpdateTemplateEntry> entries;
  VkPipelineBindPoint bind_point = VK_PIPELINE_BIND_POINT_GRAPHICS;  // push-descriptor templates
};

// The one implementation of descriptor writes, for vkUpdateDescriptorSets*
// and for push descriptors (w.dstSet is ignored: `set` is written).
void write_descriptor_set(DescriptorSet* set, const VkWriteDescriptorSet& w);
void write_with_template(DescriptorSet* set, const DescriptorUpdateTemplate* t, const void* data);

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
  // VK_KHR_push_descriptor: the set number whose layout has the push flag
  // (kMaxSets: none) and a copy of that layout, since set layouts may be
  // destroyed while the pipeline layout is in use.
  uint32_t push_set = kMaxSets;
  DescriptorSetLayout push_layout;
};

}  // namespace mosaic
