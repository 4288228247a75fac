#include "icd/sampler.h"

#include "icd/physical_device.h"

using namespace mosaic;

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateSampler(VkDevice device, const VkSamplerCreateInfo* pCreateInfo,
                                                    const VkAllocationCallbacks* pAllocator, VkSampler* pSampler) {
  const DeviceCaps& caps = device_caps(from_handle<Device>(device)->physical);
  if (pCreateInfo->anisotropyEnable && !caps.features.samplerAnisotropy)
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateSampler: anisotropic filtering is not supported");
  Sampler* s;
  if (VkResult r = create_object(device, pAllocator, &s)) return r;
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
  // Custom border colours are not exposed; the six standard ones map directly.
  st.border = static_cast<raster::BorderColor>(pCreateInfo->borderColor);
  *pSampler = to_handle<VkSampler>(s);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySampler(VkDevice, VkSampler sampler, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Sampler>(sampler), pAllocator);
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
