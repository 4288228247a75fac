#include "icd/bound_resources.h"

#include <cstring>

#include "raster/sampler.h"

namespace mosaic {

void ResolvedResources::build(const uint8_t* push_constants, const BoundDescriptors& b, const Device& device) {
    size_t nb = 0, ne = 0;
    for (const DescriptorSet* s : b.sets)
      if (s && s->dynamic_count) {
        nb += s->binding_count;
        ne += s->element_count;
      }
    bindings.resize(nb);
    elements.resize(ne);
    size_t bi = 0, ei = 0;
    for (uint32_t i = 0; i < BoundDescriptors::kMaxSets; ++i) {
      const DescriptorSet* s = b.sets[i];
      if (!s) {
        sets[i] = {};
        continue;
      }
      if (!s->dynamic_count) {
        sets[i] = s->abi_set();
        continue;
      }
      abi::DescriptorBinding* bind = &bindings[bi];
      abi::Descriptor* elem = &elements[ei];
      std::memcpy(elem, s->elements, sizeof(abi::Descriptor) * s->element_count);
      for (uint32_t k = 0; k < s->binding_count; ++k) {
        const DescriptorBindingInfo& info = s->info[k];
        bind[k] = {elem + info.first_element, info.count};
        if (!is_dynamic_buffer(info.type)) continue;
        for (uint32_t e = 0; e < info.count; ++e) {
          abi::BufferDescriptor& d = elem[info.first_element + e].buffer;
          if (d.data) d.data += b.dynamic_offsets[i][info.first_dynamic + e];
        }
      }
      sets[i] = {bind, s->binding_count};
      bi += s->binding_count;
      ei += s->element_count;
    }
    res.sets = sets;
    res.set_count = BoundDescriptors::kMaxSets;
    std::memcpy(this->push_constants, push_constants, sizeof(this->push_constants));
    res.push_constants = this->push_constants;
    res.push_constant_size = sizeof(this->push_constants);
    res.images = &raster::image_callbacks();
    res.cancel = &device.lost;
    addresses = device.addresses.snapshot();
    res.address_ranges = addresses->data();
    res.address_range_count = static_cast<uint32_t>(addresses->size());
}

}  // namespace mosaic
