#include "icd/sampler.h"

#include <cstring>

#include "icd/physical_device.h"

using namespace mosaic;

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateSampler(VkDevice device, const VkSamplerCreateInfo* pCreateInfo,
                                                    const VkAllocationCallbacks* pAllocator, VkSampler* pSampler) {
  const DeviceCaps& caps = device_caps(from_handle<Device>(device)->physical);
  if (pCreateInfo->anisotropyEnable && !caps.features.samplerAnisotropy)
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateSampler: anisotropic filtering is not supported");
  Device* dev = from_handle<Device>(device);
  const bool custom = pCreateInfo->borderColor == VK_BORDER_COLOR_FLOAT_CUSTOM_EXT ||
                      pCreateInfo->borderColor == VK_BORDER_COLOR_INT_CUSTOM_EXT;
  const auto* cbc = find_in_chain<VkSamplerCustomBorderColorCreateInfoEXT>(
      pCreateInfo->pNext, VK_STRUCTURE_TYPE_SAMPLER_CUSTOM_BORDER_COLOR_CREATE_INFO_EXT);
  if (custom && !cbc)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSampler: custom border colour without its create info");
  // maxCustomBorderColorSamplers is a capacity the application must respect;
  // past it the sampler is refused instead of being counted.
  if (custom && dev->custom_border_samplers.fetch_add(1) >= kMaxCustomBorderColorSamplers) {
    dev->custom_border_samplers.fetch_sub(1);
    MOSAIC_FAIL(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkCreateSampler: more than %u samplers with custom border colours",
                kMaxCustomBorderColorSamplers);
  }
  Sampler* s;
  if (VkResult r = create_object(device, pAllocator, &s)) {
    if (custom) dev->custom_border_samplers.fetch_sub(1);
    return r;
  }
  s->custom_border = custom;
  s->info = *pCreateInfo;
  s->info.pNext = nullptr;
  // The raster enums are numerically the Vulkan ones.
  raster::SamplerState& st = s->state;
  st.mag_filter = static_cast<raster::FilterMode>(pCreateInfo->magFilter);
  st.min_filter = static_cast<raster::FilterMode>(pCreateInfo->minFilter);
  st.mipmap_mode = static_cast<raster::MipmapMode>(pCreateInfo->mipmapMode);
  st.address[0] = static_cast<raster::AddressMode>(pCreateInfo->addressModeU);
  st.address[1] = static_cast<raster::AddressMode>(pCreateInfo->addressModeV);
  st.address[2] = static_cast<raster::AddressMode>(pCreateInfo->addressModeW);
  st.lod_bias = pCreateInfo->mipLodBias;
  st.min_lod = pCreateInfo->minLod;
  st.max_lod = pCreateInfo->maxLod;
  st.unnormalized = pCreateInfo->unnormalizedCoordinates != VK_FALSE;
  st.compare_enable = pCreateInfo->compareEnable != VK_FALSE;
  st.compare_op = static_cast<raster::DepthCompareOp>(pCreateInfo->compareOp);
  // maxAnisotropy must lie in [1, maxSamplerAnisotropy]; clamped so that a
  // bad value still bounds the probe count.
  if (pCreateInfo->anisotropyEnable) {
    const float a = pCreateInfo->maxAnisotropy;
    st.max_anisotropy = a > raster::kMaxAnisotropy ? raster::kMaxAnisotropy : a > 1.0f ? a : 1.0f;
  }
  // The six standard colours map directly; custom ones keep their four words
  // (VkClearColorValue: float32 / int32 share them). customBorderColorWithoutFormat:
  // the colour's format is not needed, the words are used as given.
  if (custom) {
    st.border = pCreateInfo->borderColor == VK_BORDER_COLOR_FLOAT_CUSTOM_EXT ? raster::BorderColor::kFloatCustom
                                                                               : raster::BorderColor::kIntCustom;
    std::memcpy(st.custom_border, cbc->customBorderColor.uint32, sizeof(st.custom_border));
  } else {
    st.border = static_cast<raster::BorderColor>(pCreateInfo->borderColor);
  }
  st.inline_sampler = raster::inline_sampler(st);
  *pSampler = to_handle<VkSampler>(s);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySampler(VkDevice device, VkSampler sampler,
                                                 const VkAllocationCallbacks* pAllocator) {
  Sampler* s = from_handle<Sampler>(sampler);
  if (s && s->custom_border) from_handle<Device>(device)->custom_border_samplers.fetch_sub(1);
  destroy_object(s, pAllocator);
}

// Vulkan 1.1 core commands of a feature Mosaic does not report
// (samplerYcbcrConversion is VK_FALSE): creating a conversion fails clearly,
// and destroying VK_NULL_HANDLE (the only handle there can be) does nothing.
VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateSamplerYcbcrConversion(VkDevice, const VkSamplerYcbcrConversionCreateInfo*,
                                                                   const VkAllocationCallbacks*,
                                                                   VkSamplerYcbcrConversion* pConversion) {
  *pConversion = VK_NULL_HANDLE;
  MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateSamplerYcbcrConversion: samplerYcbcrConversion is not supported");
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySamplerYcbcrConversion(VkDevice, VkSamplerYcbcrConversion,
                                                                const VkAllocationCallbacks*) {}
