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
  *pSampler = to_handle<VkSampler>(s);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySampler(VkDevice, VkSampler sampler, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Sampler>(sampler), pAllocator);
}
