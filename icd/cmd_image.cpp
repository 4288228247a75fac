// Image clears, blits and resolves outside render passes.
#include <cstring>

#include "icd/command_buffer.h"
#include "icd/resource.h"
#include "raster/transfer.h"

using namespace mosaic;

namespace {

uint32_t level_count(const Image* img, const VkImageSubresourceRange& r) {
  return r.levelCount == VK_REMAINING_MIP_LEVELS ? img->mip_levels - r.baseMipLevel : r.levelCount;
}
uint32_t layer_count(const Image* img, const VkImageSubresourceRange& r) {
  return r.layerCount == VK_REMAINING_ARRAY_LAYERS ? img->array_layers - r.baseArrayLayer : r.layerCount;
}

// Fills every listed subresource of one aspect with one encoded texel block.
void fill_ranges(const Image* img, VkImageAspectFlags aspect, const VkImageSubresourceRange* ranges, uint32_t count,
                 const void* block) {
  for (uint32_t i = 0; i < count; ++i) {
    const VkImageSubresourceRange& r = ranges[i];
    if (!(r.aspectMask & aspect)) continue;
    for (uint32_t m = r.baseMipLevel; m < r.baseMipLevel + level_count(img, r); ++m) {
      raster::Surface s = img->surface(aspect, m, 0);
      raster::fill_texels(s, {0, 0, 0}, {s.width, s.height, s.depth}, r.baseArrayLayer, layer_count(img, r), block);
    }
  }
}

struct CmdClearColorImage : Cmd {
  const Image* image;
  VkClearColorValue color;
  const VkImageSubresourceRange* ranges;
  uint32_t count;
  void run(ExecContext&) const {
    const raster::FormatInfo* f = raster::format_info(image->format);
    raster::TexelValue v;
    static_assert(sizeof(v) == sizeof(color), "a clear colour is read as float, int32 or uint32 like a TexelValue");
    std::memcpy(&v, &color, sizeof(v));
    uint8_t block[32] = {};
    raster::encode_texel(*f, v, block);
    fill_ranges(image, VK_IMAGE_ASPECT_COLOR_BIT, ranges, count, block);
  }
};

struct CmdClearDepthStencilImage : Cmd {
  const Image* image;
  VkClearDepthStencilValue value;
  const VkImageSubresourceRange* ranges;
  uint32_t count;
  void run(ExecContext&) const {
    if (const ImagePlane* p = image->plane(VK_IMAGE_ASPECT_DEPTH_BIT)) {
      uint8_t block[4] = {};
      raster::encode_depth(p->format, value.depth, block);
      fill_ranges(image, VK_IMAGE_ASPECT_DEPTH_BIT, ranges, count, block);
    }
    if (image->plane(VK_IMAGE_ASPECT_STENCIL_BIT)) {
      uint8_t s = uint8_t(value.stencil);
      fill_ranges(image, VK_IMAGE_ASPECT_STENCIL_BIT, ranges, count, &s);
    }
  }
};

raster::Offset3 to_offset(VkOffset3D o) { return {o.x, o.y, o.z}; }

struct CmdBlitImage : Cmd {
  const Image* src;
  const Image* dst;
  const VkImageBlit2* regions;
  uint32_t count;
  VkFilter filter;
  void run(ExecContext&) const {
    raster::Filter f = filter == VK_FILTER_LINEAR ? raster::Filter::Linear : raster::Filter::Nearest;
    for (uint32_t i = 0; i < count; ++i) {
      const VkImageBlit2& r = regions[i];
      for (VkImageAspectFlags aspect : {VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_ASPECT_STENCIL_BIT}) {
        if (!(r.srcSubresource.aspectMask & aspect)) continue;
        raster::Surface s = src->surface(aspect, r.srcSubresource.mipLevel, 0);
        raster::Surface d = dst->surface(aspect, r.dstSubresource.mipLevel, 0);
        raster::Offset3 sb[2] = {to_offset(r.srcOffsets[0]), to_offset(r.srcOffsets[1])};
        raster::Offset3 db[2] = {to_offset(r.dstOffsets[0]), to_offset(r.dstOffsets[1])};
        for (uint32_t l = 0; l < r.srcSubresource.layerCount; ++l)
          raster::blit(s, sb, r.srcSubresource.baseArrayLayer + l, d, db, r.dstSubresource.baseArrayLayer + l,
                       aspect == VK_IMAGE_ASPECT_COLOR_BIT ? f : raster::Filter::Nearest);
      }
    }
  }
};

struct CmdResolveImage : Cmd {
  const Image* src;
  const Image* dst;
  const VkImageResolve2* regions;
  uint32_t count;
  void run(ExecContext&) const {
    for (uint32_t i = 0; i < count; ++i) {
      const VkImageResolve2& r = regions[i];
      raster::Surface s = src->surface(VK_IMAGE_ASPECT_COLOR_BIT, r.srcSubresource.mipLevel, 0);
      raster::Surface d = dst->surface(VK_IMAGE_ASPECT_COLOR_BIT, r.dstSubresource.mipLevel, 0);
      raster::resolve(s, to_offset(r.srcOffset), r.srcSubresource.baseArrayLayer, d, to_offset(r.dstOffset),
                      r.dstSubresource.baseArrayLayer, {r.extent.width, r.extent.height, r.extent.depth},
                      r.srcSubresource.layerCount);
    }
  }
};

template <class C, class R>
void record_regions(CommandBuffer* cb, VkImage src, VkImage dst, const R* regions, uint32_t count, C** out) {
  *out = nullptr;
  if (!regions && count) return;
  auto* c = record<C>(cb);
  if (!c) return;
  c->src = from_handle<Image>(src);
  c->dst = from_handle<Image>(dst);
  c->regions = regions;
  c->count = count;
  *out = c;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdClearColorImage(VkCommandBuffer commandBuffer, VkImage image, VkImageLayout,
                                                     const VkClearColorValue* pColor, uint32_t count,
                                                     const VkImageSubresourceRange* pRanges) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const VkImageSubresourceRange* ranges = cb->copy_array(pRanges, count);
  if (!ranges) return;
  auto* c = record<CmdClearColorImage>(cb);
  if (!c) return;
  c->image = from_handle<Image>(image);
  c->color = *pColor;
  c->ranges = ranges;
  c->count = count;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdClearDepthStencilImage(VkCommandBuffer commandBuffer, VkImage image,
                                                            VkImageLayout, const VkClearDepthStencilValue* pValue,
                                                            uint32_t count, const VkImageSubresourceRange* pRanges) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const VkImageSubresourceRange* ranges = cb->copy_array(pRanges, count);
  if (!ranges) return;
  auto* c = record<CmdClearDepthStencilImage>(cb);
  if (!c) return;
  c->image = from_handle<Image>(image);
  c->value = *pValue;
  c->ranges = ranges;
  c->count = count;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBlitImage2(VkCommandBuffer commandBuffer, const VkBlitImageInfo2* pInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  CmdBlitImage* c;
  record_regions(cb, pInfo->srcImage, pInfo->dstImage, cb->copy_array(pInfo->pRegions, pInfo->regionCount),
                 pInfo->regionCount, &c);
  if (c) c->filter = pInfo->filter;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdBlitImage(VkCommandBuffer commandBuffer, VkImage src, VkImageLayout, VkImage dst,
                                               VkImageLayout, uint32_t count, const VkImageBlit* pRegions,
                                               VkFilter filter) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* regions = static_cast<VkImageBlit2*>(cb->arena.alloc(sizeof(VkImageBlit2) * count, 8));
  if (!regions) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return;
  }
  for (uint32_t i = 0; i < count; ++i) {
    const VkImageBlit& r = pRegions[i];
    regions[i] = {VK_STRUCTURE_TYPE_IMAGE_BLIT_2, nullptr, r.srcSubresource, {r.srcOffsets[0], r.srcOffsets[1]},
                  r.dstSubresource, {r.dstOffsets[0], r.dstOffsets[1]}};
  }
  CmdBlitImage* c;
  record_regions(cb, src, dst, regions, count, &c);
  if (c) c->filter = filter;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdResolveImage2(VkCommandBuffer commandBuffer, const VkResolveImageInfo2* pInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  CmdResolveImage* c;
  record_regions(cb, pInfo->srcImage, pInfo->dstImage, cb->copy_array(pInfo->pRegions, pInfo->regionCount),
                 pInfo->regionCount, &c);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdResolveImage(VkCommandBuffer commandBuffer, VkImage src, VkImageLayout,
                                                  VkImage dst, VkImageLayout, uint32_t count,
                                                  const VkImageResolve* pRegions) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* regions = static_cast<VkImageResolve2*>(cb->arena.alloc(sizeof(VkImageResolve2) * count, 8));
  if (!regions) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return;
  }
  for (uint32_t i = 0; i < count; ++i) {
    const VkImageResolve& r = pRegions[i];
    regions[i] = {VK_STRUCTURE_TYPE_IMAGE_RESOLVE_2, nullptr, r.srcSubresource, r.srcOffset,
                  r.dstSubresource, r.dstOffset, r.extent};
  }
  CmdResolveImage* c;
  record_regions(cb, src, dst, regions, count, &c);
}
