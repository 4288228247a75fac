// vkCreateImage, image layout in memory, image views and image memory binding.
// Both tilings use the same row-major layout for now (DESIGN leaves the choice
// of the optimal layout to the texture work, which measures it).
#include <algorithm>

#include "icd/physical_device.h"
#include "icd/resource.h"

using namespace mosaic;

namespace mosaic {

static VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

VkExtent3D Image::mip_extent(uint32_t mip) const {
  return {std::max(1u, extent.width >> mip), std::max(1u, extent.height >> mip),
          std::max(1u, extent.depth >> mip)};
}

const ImagePlane* Image::plane(VkImageAspectFlags aspect) const {
  for (uint32_t i = 0; i < plane_count; ++i)
    if (planes[i].aspect & aspect) return &planes[i];
  return nullptr;
}

raster::Surface Image::surface(VkImageAspectFlags aspect, uint32_t mip, uint32_t base_layer) const {
  const ImagePlane* p = plane(aspect);
  VkExtent3D e = mip_extent(mip);
  raster::Surface s;
  s.base = data + p->offset + p->mip_offset[mip] + base_layer * p->layer_pitch[mip];
  s.format = p->format;
  s.width = e.width;
  s.height = e.height;
  s.depth = e.depth;
  s.layers = array_layers - base_layer;
  s.samples = samples;
  s.row_pitch = p->row_pitch[mip];
  s.slice_pitch = p->slice_pitch[mip];
  s.layer_pitch = p->layer_pitch[mip];
  return s;
}

bool compute_image_layout(Image* img) {
  const raster::FormatInfo* info = raster::format_info(img->format);
  if (!info || info->multi_planar) return false;
  struct PlaneSpec {
    raster::FormatId format;
    VkImageAspectFlags aspect;
  } specs[2];
  uint32_t n = 0;
  if (info->has_depth || info->has_stencil) {
    if (info->has_depth) specs[n++] = {raster::depth_plane_format(img->format), VK_IMAGE_ASPECT_DEPTH_BIT};
    if (info->has_stencil) specs[n++] = {raster::stencil_plane_format(img->format), VK_IMAGE_ASPECT_STENCIL_BIT};
  } else {
    specs[n++] = {img->format, VK_IMAGE_ASPECT_COLOR_BIT};
  }
  VkDeviceSize offset = 0;
  img->plane_count = n;
  for (uint32_t i = 0; i < n; ++i) {
    ImagePlane& p = img->planes[i];
    const raster::FormatInfo* pf = raster::format_info(specs[i].format);
    p.format = specs[i].format;
    p.aspect = specs[i].aspect;
    p.block_bytes = pf->block_bytes;
    p.block_width = pf->block_width;
    p.block_height = pf->block_height;
    p.offset = offset = align_up(offset, kMinMemoryAlignment);
    VkDeviceSize in_plane = 0;
    for (uint32_t m = 0; m < img->mip_levels; ++m) {
      VkExtent3D e = img->mip_extent(m);
      VkDeviceSize blocks_x = (e.width + pf->block_width - 1) / pf->block_width;
      VkDeviceSize blocks_y = (e.height + pf->block_height - 1) / pf->block_height;
      p.row_pitch[m] = align_up(blocks_x * pf->block_bytes * img->samples, 16);
      p.slice_pitch[m] = p.row_pitch[m] * blocks_y;
      p.layer_pitch[m] = align_up(p.slice_pitch[m] * e.depth, 16);
      p.mip_offset[m] = in_plane = align_up(in_plane, kMinMemoryAlignment);
      in_plane += p.layer_pitch[m] * img->array_layers;
    }
    offset += in_plane;
  }
  img->size = align_up(offset, kMinMemoryAlignment);
  return true;
}

}  // namespace mosaic

static VkResult init_image(Image* img, const VkImageCreateInfo* ci) {
  img->type = ci->imageType;
  img->format = ci->format;
  img->extent = ci->extent;
  img->mip_levels = ci->mipLevels;
  img->array_layers = ci->arrayLayers;
  img->samples = ci->samples;
  img->tiling = ci->tiling;
  img->usage = ci->usage;
  img->flags = ci->flags;
  if (ci->mipLevels > kMaxMipLevels)
    MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateImage: %u mip levels exceed the limit", ci->mipLevels);
  if (ci->flags & (VK_IMAGE_CREATE_SPARSE_BINDING_BIT | VK_IMAGE_CREATE_PROTECTED_BIT | VK_IMAGE_CREATE_DISJOINT_BIT))
    MOSAIC_FAIL(VK_ERROR_FEATURE_NOT_PRESENT, "vkCreateImage: sparse, protected and disjoint images are not supported");
  if (!compute_image_layout(img))
    MOSAIC_FAIL(VK_ERROR_FORMAT_NOT_SUPPORTED, "vkCreateImage: format %d is not supported", int(ci->format));
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateImage(VkDevice device, const VkImageCreateInfo* pCreateInfo,
                                                  const VkAllocationCallbacks* pAllocator, VkImage* pImage) {
  Image* img;
  if (VkResult r = create_object(device, pAllocator, &img)) return r;
  if (VkResult r = init_image(img, pCreateInfo)) {
    destroy_object(img, pAllocator);
    return r;
  }
  *pImage = to_handle<VkImage>(img);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyImage(VkDevice, VkImage image, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Image>(image), pAllocator);
}

static VkMemoryRequirements image_requirements(const Image* img) {
  return {img->size, kMinMemoryAlignment, (1u << kMemoryTypeCount) - 1};
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetImageMemoryRequirements(VkDevice, VkImage image, VkMemoryRequirements* pReqs) {
  *pReqs = image_requirements(from_handle<Image>(image));
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetImageMemoryRequirements2(VkDevice, const VkImageMemoryRequirementsInfo2* pInfo,
                                                              VkMemoryRequirements2* pReqs) {
  pReqs->memoryRequirements = image_requirements(from_handle<Image>(pInfo->image));
  fill_dedicated_requirements(pReqs->pNext);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceImageMemoryRequirements(VkDevice, const VkDeviceImageMemoryRequirements* pInfo,
                                                                   VkMemoryRequirements2* pReqs) {
  Image img;
  if (init_image(&img, pInfo->pCreateInfo) != VK_SUCCESS) {
    pReqs->memoryRequirements = {};
    return;
  }
  pReqs->memoryRequirements = image_requirements(&img);
  fill_dedicated_requirements(pReqs->pNext);
}

// No sparse images: every sparse query answers with zero entries.
VKAPI_ATTR void VKAPI_CALL mosaic_GetImageSparseMemoryRequirements(VkDevice, VkImage, uint32_t* pCount,
                                                                   VkSparseImageMemoryRequirements*) {
  *pCount = 0;
}
VKAPI_ATTR void VKAPI_CALL mosaic_GetImageSparseMemoryRequirements2(VkDevice, const VkImageSparseMemoryRequirementsInfo2*,
                                                                    uint32_t* pCount, VkSparseImageMemoryRequirements2*) {
  *pCount = 0;
}
VKAPI_ATTR void VKAPI_CALL mosaic_GetDeviceImageSparseMemoryRequirements(VkDevice, const VkDeviceImageMemoryRequirements*,
                                                                         uint32_t* pCount,
                                                                         VkSparseImageMemoryRequirements2*) {
  *pCount = 0;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_BindImageMemory(VkDevice, VkImage image, VkDeviceMemory memory,
                                                      VkDeviceSize offset) {
  from_handle<Image>(image)->data = from_handle<DeviceMemory>(memory)->data + offset;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_BindImageMemory2(VkDevice device, uint32_t count,
                                                       const VkBindImageMemoryInfo* pInfos) {
  for (uint32_t i = 0; i < count; ++i)
    mosaic_BindImageMemory(device, pInfos[i].image, pInfos[i].memory, pInfos[i].memoryOffset);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetImageSubresourceLayout(VkDevice, VkImage image,
                                                            const VkImageSubresource* pSub,
                                                            VkSubresourceLayout* pLayout) {
  const Image* img = from_handle<Image>(image);
  const ImagePlane* p = img->plane(pSub->aspectMask);
  uint32_t m = pSub->mipLevel;
  pLayout->offset = p->offset + p->mip_offset[m] + pSub->arrayLayer * p->layer_pitch[m];
  pLayout->size = p->layer_pitch[m];
  pLayout->rowPitch = p->row_pitch[m];
  pLayout->arrayPitch = p->layer_pitch[m];
  pLayout->depthPitch = p->slice_pitch[m];
}

namespace {
// raster's view of the image for sampling: one Surface per mip level of the
// view, each starting at the view's base layer, in the view's format (or the
// depth / stencil plane's format for those aspects).
void build_sampled_image(ImageView* v) {
  const Image* img = v->image;
  raster::SampledImage& si = v->sampled;
  const VkImageAspectFlags aspect = (v->range.aspectMask & VK_IMAGE_ASPECT_DEPTH_BIT)     ? VK_IMAGE_ASPECT_DEPTH_BIT
                                    : (v->range.aspectMask & VK_IMAGE_ASPECT_STENCIL_BIT) ? VK_IMAGE_ASPECT_STENCIL_BIT
                                                                                          : VK_IMAGE_ASPECT_COLOR_BIT;
  const ImagePlane* plane = img->plane(aspect);
  if (!plane || !img->data) return;  // si.format stays null: sampling reads zeros
  // 2D views of 3D images are attachments only (no VK_EXT_image_2d_view_of_3d).
  if (img->type == VK_IMAGE_TYPE_3D && v->view_type != VK_IMAGE_VIEW_TYPE_3D) return;
  raster::FormatId f = aspect == VK_IMAGE_ASPECT_COLOR_BIT ? raster::FormatId(v->format) : plane->format;
  si.format = raster::format_info(f);
  si.depth = aspect == VK_IMAGE_ASPECT_DEPTH_BIT;
  si.view_type = static_cast<raster::ViewType>(v->view_type);
  si.levels = std::min(v->range.levelCount, raster::kMaxSampledLevels);
  si.layers = v->range.layerCount;
  const VkComponentSwizzle sw[4] = {v->components.r, v->components.g, v->components.b, v->components.a};
  for (int k = 0; k < 4; ++k) si.swizzle[k] = static_cast<raster::Swizzle>(sw[k]);
  for (uint32_t l = 0; l < si.levels; ++l) {
    si.level[l] = img->surface(aspect, v->range.baseMipLevel + l, v->range.baseArrayLayer);
    si.level[l].format = f;
  }
  si.inline_image = raster::inline_image(si);
}
}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateImageView(VkDevice device, const VkImageViewCreateInfo* pCreateInfo,
                                                      const VkAllocationCallbacks* pAllocator, VkImageView* pView) {
  Image* img = from_handle<Image>(pCreateInfo->image);
  VkImageSubresourceRange r = pCreateInfo->subresourceRange;
  if (r.levelCount == VK_REMAINING_MIP_LEVELS) r.levelCount = img->mip_levels - r.baseMipLevel;
  // A 2D or 2D-array view of a 3D image (2D_ARRAY_COMPATIBLE): its layers are
  // the depth slices of the view's one level (an attachment only).
  const bool slices = img->type == VK_IMAGE_TYPE_3D && pCreateInfo->viewType != VK_IMAGE_VIEW_TYPE_3D;
  const uint32_t layers = slices ? img->mip_extent(r.baseMipLevel).depth : img->array_layers;
  if (r.layerCount == VK_REMAINING_ARRAY_LAYERS) r.layerCount = layers - r.baseArrayLayer;
  if (r.baseMipLevel + r.levelCount > img->mip_levels || r.baseArrayLayer + r.layerCount > layers)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateImageView: subresource range outside the image");
  ImageView* v;
  if (VkResult res = create_object(device, pAllocator, &v)) return res;
  v->image = img;
  v->view_type = pCreateInfo->viewType;
  v->format = pCreateInfo->format;
  v->components = pCreateInfo->components;
  v->range = r;
  build_sampled_image(v);
  *pView = to_handle<VkImageView>(v);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyImageView(VkDevice, VkImageView view, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<ImageView>(view), pAllocator);
}
