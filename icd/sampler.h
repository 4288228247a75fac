// VkSampler: the sampling state, kept as the application gave it. The sampler
// itself (filtering, addressing) is raster's, driven by this state.
#pragma once
#include "icd/device.h"
#include "raster/sampler.h"

namespace mosaic {

struct Sampler : Object {
  Sampler() : Object(VK_OBJECT_TYPE_SAMPLER) {}
  VkSamplerCreateInfo info{};  // pNext cleared
  raster::SamplerState state;  // what raster's sampler reads; descriptors point here
  bool custom_border = false;   // counted in Device::custom_border_samplers
};

// VkPhysicalDeviceCustomBorderColorPropertiesEXT::maxCustomBorderColorSamplers.
constexpr uint32_t kMaxCustomBorderColorSamplers = 4096;

}  // namespace mosaic
