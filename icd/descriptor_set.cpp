// Descriptor set layouts, pools, sets and their updates (writes, copies and
// update templates).
#include <algorithm>
#include <cstring>

#include "icd/descriptor.h"
#include "icd/resource.h"
#include "icd/sampler.h"

using namespace mosaic;

namespace {

bool type_supported(VkDescriptorType t) {
  switch (t) {
    case VK_DESCRIPTOR_TYPE_SAMPLER:
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER:
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER:
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER:
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC:
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC:
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT:
    case VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK:
      return true;
    default:
      return false;  // acceleration structures, mutable descriptors, ...
  }
}

// Descriptors a layout holds (an inline uniform block is one), summed in 64
// bits so that counts near 2^32 cannot wrap, and those of its variable-count
// binding (0 without one).
struct LayoutCounts {
  uint64_t total = 0, variable = 0;
};
LayoutCounts count_descriptors(const VkDescriptorSetLayoutCreateInfo* ci) {
  const auto* flags = find_in_chain<VkDescriptorSetLayoutBindingFlagsCreateInfo>(
      ci->pNext, VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO);
  if (flags && flags->bindingCount != ci->bindingCount) flags = nullptr;
  LayoutCounts c;
  for (uint32_t i = 0; i < ci->bindingCount; ++i) {
    const VkDescriptorSetLayoutBinding& b = ci->pBindings[i];
    const uint64_t n = b.descriptorType == VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK ? (b.descriptorCount ? 1 : 0)
                                                                                    : b.descriptorCount;
    c.total += n;
    if (flags && (flags->pBindingFlags[i] & VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT)) c.variable = n;
  }
  return c;
}

// Builds the binding table of a layout; false for a type Mosaic lacks.
bool build_layout(DescriptorSetLayout* l, const VkDescriptorSetLayoutCreateInfo* ci) {
  uint32_t max_binding = 0;
  size_t immutable = 0;
  for (uint32_t i = 0; i < ci->bindingCount; ++i) {
    const VkDescriptorSetLayoutBinding& b = ci->pBindings[i];
    if (!type_supported(b.descriptorType)) return false;
    max_binding = std::max(max_binding, b.binding + 1);
    if (b.pImmutableSamplers) immutable += b.descriptorCount;
  }
  l->push = (ci->flags & VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR) != 0;
  // Descriptor indexing's binding flags: update-after-bind, partially bound and
  // update-unused-while-pending need nothing (sets are read when commands
  // execute, unwritten elements are null); a variable count shortens the last
  // binding at allocation.
  const auto* flags = find_in_chain<VkDescriptorSetLayoutBindingFlagsCreateInfo>(
      ci->pNext, VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO);
  if (flags && flags->bindingCount == ci->bindingCount)
    for (uint32_t i = 0; i < ci->bindingCount; ++i)
      if ((flags->pBindingFlags[i] & VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT) &&
          ci->pBindings[i].descriptorType != VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK)
        l->variable_binding = ci->pBindings[i].binding;
  l->bindings.assign(max_binding, DescriptorBindingInfo{});
  l->immutable_samplers.reserve(immutable);  // pointers into it stay valid
  for (uint32_t i = 0; i < ci->bindingCount; ++i) {
    const VkDescriptorSetLayoutBinding& b = ci->pBindings[i];
    DescriptorBindingInfo& info = l->bindings[b.binding];
    info.type = b.descriptorType;
    info.count = b.descriptorCount;
    if (b.descriptorType == VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK) {  // descriptorCount is a size in bytes
      info.count = b.descriptorCount ? 1 : 0;
      info.inline_bytes = b.descriptorCount;
      info.inline_offset = l->inline_bytes;
      l->inline_bytes += (b.descriptorCount + 15) & ~15u;
    }
    if (b.pImmutableSamplers && (b.descriptorType == VK_DESCRIPTOR_TYPE_SAMPLER ||
                                 b.descriptorType == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER)) {
      info.immutable_samplers = l->immutable_samplers.data() + l->immutable_samplers.size();
      for (uint32_t k = 0; k < b.descriptorCount; ++k)
        l->immutable_samplers.push_back(from_handle<Sampler>(b.pImmutableSamplers[k]));
    }
  }
  // The spec puts a variable-count binding last; anywhere else its trimmed
  // elements would not be the set's last ones, so the flag is ignored there.
  if (l->variable_binding + 1 != l->bindings.size()) l->variable_binding = UINT32_MAX;
  // Elements and dynamic offsets are numbered in binding order (the spec's order
  // for pDynamicOffsets).
  for (DescriptorBindingInfo& info : l->bindings) {
    info.first_element = l->element_count;
    l->element_count += info.count;
    if (is_dynamic_buffer(info.type)) {
      info.first_dynamic = l->dynamic_count;
      l->dynamic_count += info.count;
    }
  }
  return true;
}

// Elements the variable binding gives up for a variable count.
uint32_t variable_trim(const DescriptorSetLayout* l, uint32_t variable_count) {
  if (l->variable_binding >= l->bindings.size()) return 0;
  uint32_t full = l->bindings[l->variable_binding].count;
  return variable_count < full ? full - variable_count : 0;
}

size_t set_head_bytes(const DescriptorSetLayout* l, uint32_t variable_count) {
  size_t nb = l->bindings.size(), ne = l->element_count - variable_trim(l, variable_count);
  size_t head = sizeof(DescriptorSet) + nb * sizeof(DescriptorBindingInfo) + nb * sizeof(abi::DescriptorBinding) +
                ne * sizeof(abi::Descriptor);
  return (head + 15) & ~size_t(15);  // inline uniform block data after the elements, 16-byte aligned
}

DescriptorSet* allocate_set(DescriptorPool* pool, const DescriptorSetLayout* l, uint32_t variable_count) {
  void* mem = host_alloc(pool->allocator, descriptor_set_bytes(l, variable_count), alignof(std::max_align_t),
                         VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!mem) return nullptr;
  DescriptorSet* set = construct_descriptor_set(mem, l, variable_count);
  set->pool = pool;
  set->allocator = pool->allocator;
  return set;
}

void free_set(DescriptorSet* set) {
  const VkAllocationCallbacks* a = set->allocator;
  set->~DescriptorSet();
  host_free(a, set);
}

}  // namespace

namespace mosaic {

size_t descriptor_set_bytes(const DescriptorSetLayout* l, uint32_t variable_count) {
  return set_head_bytes(l, variable_count) + l->inline_bytes;
}

DescriptorSet* construct_descriptor_set(void* mem, const DescriptorSetLayout* l, uint32_t variable_count) {
  const uint32_t trim = variable_trim(l, variable_count);
  size_t nb = l->bindings.size(), ne = l->element_count - trim;
  size_t head = set_head_bytes(l, variable_count);
  auto* set = new (mem) DescriptorSet();
  uint8_t* p = reinterpret_cast<uint8_t*>(set + 1);
  set->binding_count = uint32_t(nb);
  set->element_count = uint32_t(ne);
  set->dynamic_count = l->dynamic_count;
  set->info = reinterpret_cast<DescriptorBindingInfo*>(p);
  p += nb * sizeof(DescriptorBindingInfo);
  set->bindings = reinterpret_cast<abi::DescriptorBinding*>(p);
  p += nb * sizeof(abi::DescriptorBinding);
  set->elements = reinterpret_cast<abi::Descriptor*>(p);
  for (size_t i = 0; i < ne; ++i) new (&set->elements[i]) abi::Descriptor();
  set->inline_data = reinterpret_cast<uint8_t*>(set) + head;
  set->inline_bytes = l->inline_bytes;
  std::memset(set->inline_data, 0, l->inline_bytes);
  for (size_t b = 0; b < nb; ++b) {
    set->info[b] = l->bindings[b];
    if (b == l->variable_binding) set->info[b].count -= trim;  // its elements are the last ones
    set->bindings[b] = {set->elements + set->info[b].first_element, set->info[b].count};
    if (const Sampler* const* imm = l->bindings[b].immutable_samplers)
      for (uint32_t k = 0; k < set->info[b].count; ++k)
        set->elements[l->bindings[b].first_element + k].image.sampler = &imm[k]->state;
    if (l->bindings[b].inline_bytes)
      set->elements[l->bindings[b].first_element].buffer = {set->inline_data + l->bindings[b].inline_offset,
                                                            l->bindings[b].inline_bytes};
  }
  return set;
}

void copy_set_layout(DescriptorSetLayout& dst, const DescriptorSetLayout& src) {
  dst.bindings = src.bindings;
  dst.immutable_samplers = src.immutable_samplers;
  dst.element_count = src.element_count;
  dst.dynamic_count = src.dynamic_count;
  dst.inline_bytes = src.inline_bytes;
  dst.push = src.push;
  dst.variable_binding = src.variable_binding;
  for (DescriptorBindingInfo& b : dst.bindings)  // into dst's own copy of the samplers
    if (b.immutable_samplers)
      b.immutable_samplers = dst.immutable_samplers.data() + (b.immutable_samplers - src.immutable_samplers.data());
}

}  // namespace mosaic

namespace {

const void* sampled_image(VkImageView v) {
  const ImageView* view = from_handle<ImageView>(v);
  return view ? &view->sampled : nullptr;
}
const void* sampler_state(VkSampler s) {
  const Sampler* smp = from_handle<Sampler>(s);
  return smp ? &smp->state : nullptr;
}

// Writes one descriptor element from the application's structures.
void write_element(DescriptorSet* set, uint32_t binding, uint32_t element, VkDescriptorType type,
                   const VkDescriptorImageInfo* image, const VkDescriptorBufferInfo* buffer,
                   const VkBufferView* texel) {
  const DescriptorBindingInfo& info = set->info[binding];
  abi::Descriptor& d = set->elements[info.first_element + element];
  switch (type) {
    // Sampled images and samplers point at raster's structs inside the view and
    // the sampler (built at creation), which is what raster's callbacks read.
    case VK_DESCRIPTOR_TYPE_SAMPLER:
      if (!info.immutable_samplers) d.image.sampler = sampler_state(image->sampler);
      break;
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER:
      d.image.image = sampled_image(image->imageView);
      if (!info.immutable_samplers) d.image.sampler = sampler_state(image->sampler);
      break;
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
      d.image.image = sampled_image(image->imageView);
      break;
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT:  // subpassLoad is a storage read (compiler/lower_image.cpp)
      d.image.image = sampled_image(image->imageView);  // storage access reads level[0]
      break;
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER:
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: {
      const BufferView* bv = texel ? from_handle<BufferView>(*texel) : nullptr;
      d.image.image = bv ? &bv->texels : nullptr;
      break;
    }
    default: {  // uniform and storage buffers, dynamic or not
      const Buffer* b = from_handle<Buffer>(buffer->buffer);
      if (!b) {
        d.buffer = {};
        break;
      }
      VkDeviceSize range = buffer->range == VK_WHOLE_SIZE ? b->size - buffer->offset : buffer->range;
      d.buffer = {b->data + buffer->offset, range};
      break;
    }
  }
}

// Inline uniform block updates address bytes: `offset` (dstArrayElement) and
// `size` (descriptorCount) within the binding, clipped to it.
void write_inline(DescriptorSet* set, uint32_t binding, uint32_t offset, uint32_t size, const void* data) {
  if (binding >= set->binding_count || !data) return;
  const DescriptorBindingInfo& info = set->info[binding];
  if (offset >= info.inline_bytes) return;
  std::memcpy(set->inline_data + info.inline_offset + offset, data, std::min(size, info.inline_bytes - offset));
}

// Walks `count` consecutive descriptors starting at (binding, element), rolling
// over into the following bindings as the spec's consecutive-binding rule says.
template <class F>
void for_each_element(const DescriptorSet* set, uint32_t binding, uint32_t element, uint32_t count, F f) {
  for (uint32_t i = 0; i < count;) {
    while (binding < set->binding_count && element >= set->info[binding].count) {
      element -= set->info[binding].count;
      ++binding;
    }
    if (binding >= set->binding_count) return;
    f(binding, element, i);
    ++element;
    ++i;
  }
}

}  // namespace

namespace mosaic {

void write_descriptor_set(DescriptorSet* set, const VkWriteDescriptorSet& w) {
  if (w.descriptorType == VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK) {
    auto* data = find_in_chain<VkWriteDescriptorSetInlineUniformBlock>(
        w.pNext, VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_INLINE_UNIFORM_BLOCK);
    if (data) write_inline(set, w.dstBinding, w.dstArrayElement, std::min(w.descriptorCount, data->dataSize), data->pData);
    return;
  }
  for_each_element(set, w.dstBinding, w.dstArrayElement, w.descriptorCount,
                   [&](uint32_t binding, uint32_t element, uint32_t k) {
                     write_element(set, binding, element, w.descriptorType,
                                   w.pImageInfo ? &w.pImageInfo[k] : nullptr,
                                   w.pBufferInfo ? &w.pBufferInfo[k] : nullptr,
                                   w.pTexelBufferView ? &w.pTexelBufferView[k] : nullptr);
                   });
}

void write_with_template(DescriptorSet* set, const DescriptorUpdateTemplate* t, const void* pData) {
  const auto* bytes = static_cast<const uint8_t*>(pData);
  for (const VkDescriptorUpdateTemplateEntry& e : t->entries) {
    if (e.descriptorType == VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK) {
      write_inline(set, e.dstBinding, e.dstArrayElement, e.descriptorCount, bytes + e.offset);
      continue;
    }
    for_each_element(set, e.dstBinding, e.dstArrayElement, e.descriptorCount,
                     [&](uint32_t binding, uint32_t element, uint32_t k) {
                       const void* item = bytes + e.offset + size_t(k) * e.stride;
                       write_element(set, binding, element, e.descriptorType,
                                     static_cast<const VkDescriptorImageInfo*>(item),
                                     static_cast<const VkDescriptorBufferInfo*>(item),
                                     static_cast<const VkBufferView*>(item));
                     });
  }
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateDescriptorSetLayout(VkDevice device,
                                                                const VkDescriptorSetLayoutCreateInfo* pCreateInfo,
                                                                const VkAllocationCallbacks* pAllocator,
                                                                VkDescriptorSetLayout* pLayout) {
  DescriptorSetLayout* l;
  if (VkResult r = create_object(device, pAllocator, &l)) return r;
  // Past maxPerSetDescriptors a layout is unsupported
  // (vkGetDescriptorSetLayoutSupport says so); its element numbers would no
  // longer fit the set's 32-bit indices.
  if (count_descriptors(pCreateInfo).total > kMaxPerSetDescriptors) {
    destroy_object(l, pAllocator);
    MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateDescriptorSetLayout: more than maxPerSetDescriptors (%u) descriptors",
                kMaxPerSetDescriptors);
  }
  try {
    if (!build_layout(l, pCreateInfo)) {
      destroy_object(l, pAllocator);
      MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateDescriptorSetLayout: descriptor type not supported");
    }
  } catch (const std::bad_alloc&) {
    destroy_object(l, pAllocator);
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  *pLayout = to_handle<VkDescriptorSetLayout>(l);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyDescriptorSetLayout(VkDevice, VkDescriptorSetLayout layout,
                                                             const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<DescriptorSetLayout>(layout), pAllocator);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetDescriptorSetLayoutSupport(VkDevice, const VkDescriptorSetLayoutCreateInfo* ci,
                                                                VkDescriptorSetLayoutSupport* pSupport) {
  bool ok = true;
  for (uint32_t i = 0; i < ci->bindingCount; ++i) ok = ok && type_supported(ci->pBindings[i].descriptorType);
  // The variable-count binding is judged at its requested (layout) count.
  const LayoutCounts c = count_descriptors(ci);
  ok = ok && c.total <= kMaxPerSetDescriptors;
  pSupport->supported = ok;
  // A variable-count binding may have what the set's other bindings leave.
  if (auto* v = find_in_chain_mut<VkDescriptorSetVariableDescriptorCountLayoutSupport>(
          pSupport->pNext, VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_LAYOUT_SUPPORT))
    v->maxVariableDescriptorCount = ok ? uint32_t(kMaxPerSetDescriptors - (c.total - c.variable)) : 0;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateDescriptorPool(VkDevice device, const VkDescriptorPoolCreateInfo* pCreateInfo,
                                                           const VkAllocationCallbacks* pAllocator,
                                                           VkDescriptorPool* pPool) {
  DescriptorPool* pool;
  if (VkResult r = create_object(device, pAllocator, &pool)) return r;
  pool->max_sets = pCreateInfo->maxSets;
  *pPool = to_handle<VkDescriptorPool>(pool);
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_ResetDescriptorPool(VkDevice, VkDescriptorPool descriptorPool,
                                                          VkDescriptorPoolResetFlags) {
  DescriptorPool* pool = from_handle<DescriptorPool>(descriptorPool);
  for (DescriptorSet* s : pool->sets) free_set(s);
  pool->sets.clear();
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyDescriptorPool(VkDevice device, VkDescriptorPool descriptorPool,
                                                        const VkAllocationCallbacks* pAllocator) {
  DescriptorPool* pool = from_handle<DescriptorPool>(descriptorPool);
  if (!pool) return;
  mosaic_ResetDescriptorPool(device, descriptorPool, 0);
  destroy_object(pool, pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_FreeDescriptorSets(VkDevice, VkDescriptorPool descriptorPool, uint32_t count,
                                                         const VkDescriptorSet* pSets) {
  DescriptorPool* pool = from_handle<DescriptorPool>(descriptorPool);
  for (uint32_t i = 0; i < count; ++i) {
    DescriptorSet* s = from_handle<DescriptorSet>(pSets[i]);
    if (!s) continue;
    auto it = std::find(pool->sets.begin(), pool->sets.end(), s);
    if (it != pool->sets.end()) pool->sets.erase(it);
    free_set(s);
  }
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_AllocateDescriptorSets(VkDevice device, const VkDescriptorSetAllocateInfo* pInfo,
                                                             VkDescriptorSet* pSets) {
  DescriptorPool* pool = from_handle<DescriptorPool>(pInfo->descriptorPool);
  VkResult result = VK_SUCCESS;
  uint32_t made = 0;
  if (pool->sets.size() + pInfo->descriptorSetCount > pool->max_sets) {
    result = VK_ERROR_OUT_OF_POOL_MEMORY;
  } else {
    try {
      pool->sets.reserve(pool->sets.size() + pInfo->descriptorSetCount);
    } catch (const std::bad_alloc&) {
      result = VK_ERROR_OUT_OF_HOST_MEMORY;
    }
  }
  const auto* variable = find_in_chain<VkDescriptorSetVariableDescriptorCountAllocateInfo>(
      pInfo->pNext, VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO);
  if (variable && variable->descriptorSetCount != pInfo->descriptorSetCount) variable = nullptr;
  for (; result == VK_SUCCESS && made < pInfo->descriptorSetCount; ++made) {
    DescriptorSet* s = allocate_set(pool, from_handle<DescriptorSetLayout>(pInfo->pSetLayouts[made]),
                                    variable ? variable->pDescriptorCounts[made] : UINT32_MAX);
    if (!s) {
      result = VK_ERROR_OUT_OF_HOST_MEMORY;
      break;
    }
    pool->sets.push_back(s);  // capacity reserved above
    pSets[made] = to_handle<VkDescriptorSet>(s);
  }
  if (result != VK_SUCCESS) {
    mosaic_FreeDescriptorSets(device, pInfo->descriptorPool, made, pSets);
    for (uint32_t i = 0; i < pInfo->descriptorSetCount; ++i) pSets[i] = VK_NULL_HANDLE;
    MOSAIC_FAIL(result, "vkAllocateDescriptorSets: %s",
                result == VK_ERROR_OUT_OF_POOL_MEMORY ? "pool has no sets left" : "out of host memory");
  }
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_UpdateDescriptorSets(VkDevice, uint32_t writeCount,
                                                       const VkWriteDescriptorSet* pWrites, uint32_t copyCount,
                                                       const VkCopyDescriptorSet* pCopies) {
  for (uint32_t i = 0; i < writeCount; ++i) write_descriptor_set(from_handle<DescriptorSet>(pWrites[i].dstSet), pWrites[i]);
  for (uint32_t i = 0; i < copyCount; ++i) {
    const VkCopyDescriptorSet& c = pCopies[i];
    const DescriptorSet* src = from_handle<DescriptorSet>(c.srcSet);
    DescriptorSet* dst = from_handle<DescriptorSet>(c.dstSet);
    if (c.srcBinding < src->binding_count && src->info[c.srcBinding].type == VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK) {
      const DescriptorBindingInfo& si = src->info[c.srcBinding];
      if (c.srcArrayElement >= si.inline_bytes) continue;
      uint32_t n = std::min(c.descriptorCount, si.inline_bytes - c.srcArrayElement);
      std::vector<uint8_t> bytes(src->inline_data + si.inline_offset + c.srcArrayElement,
                                 src->inline_data + si.inline_offset + c.srcArrayElement + n);
      write_inline(dst, c.dstBinding, c.dstArrayElement, n, bytes.data());
      continue;
    }
    // Gather first: source and destination ranges may overlap within one set.
    std::vector<abi::Descriptor> tmp;
    tmp.reserve(c.descriptorCount);
    for_each_element(src, c.srcBinding, c.srcArrayElement, c.descriptorCount, [&](uint32_t b, uint32_t e, uint32_t) {
      tmp.push_back(src->elements[src->info[b].first_element + e]);
    });
    for_each_element(dst, c.dstBinding, c.dstArrayElement, uint32_t(tmp.size()),
                     [&](uint32_t b, uint32_t e, uint32_t k) { dst->elements[dst->info[b].first_element + e] = tmp[k]; });
  }
}

// ---- Update templates: a template replays writes whose data come from a raw
// application buffer at the given offsets and strides.

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateDescriptorUpdateTemplate(
    VkDevice device, const VkDescriptorUpdateTemplateCreateInfo* pCreateInfo, const VkAllocationCallbacks* pAllocator,
    VkDescriptorUpdateTemplate* pTemplate) {
  // Push-descriptor templates (VK_KHR_push_descriptor) name the set and layout
  // again when used (vkCmdPushDescriptorSetWithTemplateKHR), so the entries suffice.
  DescriptorUpdateTemplate* t;
  if (VkResult r = create_object(device, pAllocator, &t)) return r;
  try {
    t->bind_point = pCreateInfo->pipelineBindPoint;
    t->entries.assign(pCreateInfo->pDescriptorUpdateEntries,
                      pCreateInfo->pDescriptorUpdateEntries + pCreateInfo->descriptorUpdateEntryCount);
  } catch (const std::bad_alloc&) {
    destroy_object(t, pAllocator);
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  *pTemplate = to_handle<VkDescriptorUpdateTemplate>(t);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyDescriptorUpdateTemplate(VkDevice, VkDescriptorUpdateTemplate tmpl,
                                                                  const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<DescriptorUpdateTemplate>(tmpl), pAllocator);
}

VKAPI_ATTR void VKAPI_CALL mosaic_UpdateDescriptorSetWithTemplate(VkDevice, VkDescriptorSet descriptorSet,
                                                                  VkDescriptorUpdateTemplate tmpl, const void* pData) {
  write_with_template(from_handle<DescriptorSet>(descriptorSet), from_handle<DescriptorUpdateTemplate>(tmpl), pData);
}
