// Format and image-format queries, derived from raster's one format table and
// what raster implements for each format (raster::format_caps), nothing else.
#include <algorithm>

#include "icd/physical_device.h"
#include "raster/format.h"
#include "raster/storage_image.h"

using namespace mosaic;

namespace {

VkFormatFeatureFlags2 features_of(VkFormat format, bool linear) {
  const raster::FormatInfo* info = raster::format_info(format);
  if (!info || info->multi_planar) return 0;
  raster::FormatCaps c = raster::format_caps(format, linear);
  VkFormatFeatureFlags2 f = 0;
  if (c.transfer) f |= VK_FORMAT_FEATURE_2_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_2_TRANSFER_DST_BIT;
  if (c.blit_src) f |= VK_FORMAT_FEATURE_2_BLIT_SRC_BIT;
  if (c.blit_dst) f |= VK_FORMAT_FEATURE_2_BLIT_DST_BIT;
  if (c.sampled) f |= VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_BIT;
  // Linear filtering (in blits too) is reported only together with sampling.
  if (c.sampled && c.sampled_linear) f |= VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  // Depth formats that are sampled also compare (raster/sampler.cpp applies compareOp).
  if (c.sampled && info->has_depth) f |= VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_DEPTH_COMPARISON_BIT;
  // Storage access always converts in the view's format, so shaders without a
  // declared format read and write every storage format (raster/storage_image.h).
  if (c.storage)
    f |= VK_FORMAT_FEATURE_2_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_2_STORAGE_READ_WITHOUT_FORMAT_BIT |
         VK_FORMAT_FEATURE_2_STORAGE_WRITE_WITHOUT_FORMAT_BIT;
  if (c.storage_atomic) f |= VK_FORMAT_FEATURE_2_STORAGE_IMAGE_ATOMIC_BIT;
  if (c.color_attachment) f |= VK_FORMAT_FEATURE_2_COLOR_ATTACHMENT_BIT;
  if (c.color_blend) f |= VK_FORMAT_FEATURE_2_COLOR_ATTACHMENT_BLEND_BIT;
  if (c.depth_stencil_attachment) f |= VK_FORMAT_FEATURE_2_DEPTH_STENCIL_ATTACHMENT_BIT;
  return f;
}

VkFormatFeatureFlags2 buffer_features_of(VkFormat format) {
  const raster::FormatInfo* info = raster::format_info(format);
  if (!info || info->multi_planar) return 0;
  raster::FormatCaps c = raster::format_caps(format, true);
  VkFormatFeatureFlags2 f = 0;
  if (c.vertex_buffer) f |= VK_FORMAT_FEATURE_2_VERTEX_BUFFER_BIT;
  if (c.uniform_texel_buffer) f |= VK_FORMAT_FEATURE_2_UNIFORM_TEXEL_BUFFER_BIT;
  if (c.storage_texel_buffer)
    f |= VK_FORMAT_FEATURE_2_STORAGE_TEXEL_BUFFER_BIT | VK_FORMAT_FEATURE_2_STORAGE_READ_WITHOUT_FORMAT_BIT |
         VK_FORMAT_FEATURE_2_STORAGE_WRITE_WITHOUT_FORMAT_BIT;
  if (c.storage_texel_buffer && raster::storage_atomic_format(format))
    f |= VK_FORMAT_FEATURE_2_STORAGE_TEXEL_BUFFER_ATOMIC_BIT;
  return f;
}

// The 32-bit legacy flags share their bit positions with the low bits of the 2 form.
VkFormatFeatureFlags narrow(VkFormatFeatureFlags2 f) { return VkFormatFeatureFlags(f & 0x7fffffffu); }

void format_properties(VkFormat format, VkFormatProperties* p) {
  p->linearTilingFeatures = narrow(features_of(format, true));
  p->optimalTilingFeatures = narrow(features_of(format, false));
  p->bufferFeatures = narrow(buffer_features_of(format));
}

// The usages an image format must have features for (VK spec, "Image Creation Limits").
bool usage_supported(VkImageUsageFlags usage, VkFormatFeatureFlags2 f) {
  auto need = [&](VkImageUsageFlags u, VkFormatFeatureFlags2 feat) { return !(usage & u) || (f & feat); };
  return need(VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_FORMAT_FEATURE_2_TRANSFER_SRC_BIT) &&
         need(VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_FORMAT_FEATURE_2_TRANSFER_DST_BIT) &&
         need(VK_IMAGE_USAGE_SAMPLED_BIT, VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_BIT) &&
         need(VK_IMAGE_USAGE_STORAGE_BIT, VK_FORMAT_FEATURE_2_STORAGE_IMAGE_BIT) &&
         need(VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, VK_FORMAT_FEATURE_2_COLOR_ATTACHMENT_BIT) &&
         need(VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_FORMAT_FEATURE_2_DEPTH_STENCIL_ATTACHMENT_BIT) &&
         need(VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT,
              VK_FORMAT_FEATURE_2_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_2_DEPTH_STENCIL_ATTACHMENT_BIT) &&
         need(VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT,
              VK_FORMAT_FEATURE_2_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_2_DEPTH_STENCIL_ATTACHMENT_BIT) &&
         !(usage & ~VkImageUsageFlags(0xff));  // no extension usages
}

VkResult image_format_properties(const PhysicalDevice* pd, VkFormat format, VkImageType type, VkImageTiling tiling,
                                 VkImageUsageFlags usage, VkImageCreateFlags flags, VkImageFormatProperties* out) {
  *out = {};
  if (tiling != VK_IMAGE_TILING_LINEAR && tiling != VK_IMAGE_TILING_OPTIMAL)
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: tiling %d not supported", int(tiling));
  VkFormatFeatureFlags2 f = features_of(format, tiling == VK_IMAGE_TILING_LINEAR);
  if (!f) MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: format %d has no features", int(format));
  // With maintenance1 semantics, a transfer usage also needs the transfer features.
  if (!usage_supported(usage, f))
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: usage 0x%x not supported for format %d",
                usage, int(format));
  const VkImageCreateFlags known = VK_IMAGE_CREATE_MUTABLE_FORMAT_BIT | VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT |
                                   VK_IMAGE_CREATE_ALIAS_BIT | VK_IMAGE_CREATE_2D_ARRAY_COMPATIBLE_BIT |
                                   VK_IMAGE_CREATE_BLOCK_TEXEL_VIEW_COMPATIBLE_BIT |
                                   VK_IMAGE_CREATE_EXTENDED_USAGE_BIT;
  if (flags & ~known)
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: create flags 0x%x not supported", flags);
  if ((flags & VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT) && type != VK_IMAGE_TYPE_2D)
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: cube-compatible needs a 2D image");
  const raster::FormatInfo* info = raster::format_info(format);
  bool compressed = info->compression != raster::Compression::None;
  bool depth_stencil = info->has_depth || info->has_stencil;
  if ((compressed || depth_stencil) && type == VK_IMAGE_TYPE_1D)
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: no 1D compressed or depth images");
  if (depth_stencil && type == VK_IMAGE_TYPE_3D)
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: no 3D depth/stencil images");
  const VkPhysicalDeviceLimits& l = device_caps(pd).properties.limits;
  switch (type) {
    case VK_IMAGE_TYPE_1D:
      out->maxExtent = {l.maxImageDimension1D, 1, 1};
      break;
    case VK_IMAGE_TYPE_2D: {
      uint32_t d = (flags & VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT) ? l.maxImageDimensionCube : l.maxImageDimension2D;
      out->maxExtent = {d, d, 1};
      break;
    }
    case VK_IMAGE_TYPE_3D:
      out->maxExtent = {l.maxImageDimension3D, l.maxImageDimension3D, l.maxImageDimension3D};
      break;
    default:
      MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: bad image type");
  }
  uint32_t largest = std::max({out->maxExtent.width, out->maxExtent.height, out->maxExtent.depth});
  uint32_t levels = 1;
  while ((largest >> levels) > 0) ++levels;
  out->maxMipLevels = levels;
  out->maxArrayLayers = type == VK_IMAGE_TYPE_3D ? 1 : l.maxImageArrayLayers;
  // Multisampled images exist only where rendering to them or storage access
  // (storageImageSampleCounts) does.
  out->sampleCounts = VK_SAMPLE_COUNT_1_BIT;
  if (type == VK_IMAGE_TYPE_2D && tiling == VK_IMAGE_TILING_OPTIMAL && !(flags & VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT) &&
      (f & (VK_FORMAT_FEATURE_2_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_2_DEPTH_STENCIL_ATTACHMENT_BIT |
            VK_FORMAT_FEATURE_2_STORAGE_IMAGE_BIT)))
    out->sampleCounts |= VK_SAMPLE_COUNT_4_BIT;
  out->maxResourceSize = pd->heap_size;
  return VK_SUCCESS;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceFormatProperties(VkPhysicalDevice, VkFormat format,
                                                                    VkFormatProperties* pProps) {
  format_properties(format, pProps);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceFormatProperties2(VkPhysicalDevice, VkFormat format,
                                                                     VkFormatProperties2* pProps) {
  format_properties(format, &pProps->formatProperties);
  if (auto* p3 = find_in_chain_mut<VkFormatProperties3>(pProps->pNext, VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_3)) {
    p3->linearTilingFeatures = features_of(format, true);
    p3->optimalTilingFeatures = features_of(format, false);
    p3->bufferFeatures = buffer_features_of(format);
  }
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceImageFormatProperties(
    VkPhysicalDevice physicalDevice, VkFormat format, VkImageType type, VkImageTiling tiling, VkImageUsageFlags usage,
    VkImageCreateFlags flags, VkImageFormatProperties* pProps) {
  return image_format_properties(from_handle<PhysicalDevice>(physicalDevice), format, type, tiling, usage, flags,
                                 pProps);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceImageFormatProperties2(
    VkPhysicalDevice physicalDevice, const VkPhysicalDeviceImageFormatInfo2* pInfo, VkImageFormatProperties2* pProps) {
  if (auto* ext = find_in_chain<VkPhysicalDeviceExternalImageFormatInfo>(
          pInfo->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_IMAGE_FORMAT_INFO))
    if (ext->handleType) MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "image format query: no external memory");
  VkImageUsageFlags usage = pInfo->usage;
  if (auto* stencil = find_in_chain<VkImageStencilUsageCreateInfo>(pInfo->pNext,
                                                                   VK_STRUCTURE_TYPE_IMAGE_STENCIL_USAGE_CREATE_INFO))
    usage |= stencil->stencilUsage;
  VkResult r = image_format_properties(from_handle<PhysicalDevice>(physicalDevice), pInfo->format, pInfo->type,
                                       pInfo->tiling, usage, pInfo->flags, &pProps->imageFormatProperties);
  if (auto* ext = find_in_chain_mut<VkExternalImageFormatProperties>(
          pProps->pNext, VK_STRUCTURE_TYPE_EXTERNAL_IMAGE_FORMAT_PROPERTIES))
    ext->externalMemoryProperties = {};
  return r;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceSparseImageFormatProperties(
    VkPhysicalDevice, VkFormat, VkImageType, VkSampleCountFlagBits, VkImageUsageFlags, VkImageTiling, uint32_t* pCount,
    VkSparseImageFormatProperties*) {
  *pCount = 0;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceSparseImageFormatProperties2(
    VkPhysicalDevice, const VkPhysicalDeviceSparseImageFormatInfo2*, uint32_t* pCount,
    VkSparseImageFormatProperties2*) {
  *pCount = 0;
}
