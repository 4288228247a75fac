// Transfer commands: buffer and image copies, fills, updates, clears, blits and
// resolves. Recording converts every form to the `2` structures; execution turns
// regions into raster::Surfaces and lets raster/transfer do the texel work.
#include <algorithm>
#include <cstring>

#include "icd/command_buffer.h"
#include "icd/resource.h"
#include "raster/transfer.h"

using namespace mosaic;
using raster::Surface;

namespace {

// ---- Surfaces in units of texel blocks, so that copies between size-compatible
// formats (a compressed and an uncompressed one, say) need no format knowledge.

raster::FormatId raw_format_for(uint32_t block_bytes) {
  switch (block_bytes) {
    case 1: return VK_FORMAT_R8_UINT;
    case 2: return VK_FORMAT_R16_UINT;
    case 3: return VK_FORMAT_R8G8B8_UINT;
    case 4: return VK_FORMAT_R32_UINT;
    case 6: return VK_FORMAT_R16G16B16_UINT;
    case 8: return VK_FORMAT_R32G32_UINT;
    case 12: return VK_FORMAT_R32G32B32_UINT;
    case 16: return VK_FORMAT_R32G32B32A32_UINT;
    case 24: return VK_FORMAT_R64G64B64_UINT;
    case 32: return VK_FORMAT_R64G64B64A64_UINT;
    default: return VK_FORMAT_UNDEFINED;
  }
}

struct BlockSurface {
  Surface s;
  uint32_t bw = 1, bh = 1;
};

BlockSurface to_blocks(const Surface& texels) {
  const raster::FormatInfo* f = raster::format_info(texels.format);
  BlockSurface b{texels, f->block_width, f->block_height};
  b.s.format = raw_format_for(f->block_bytes);
  b.s.width = (texels.width + b.bw - 1) / b.bw;
  b.s.height = (texels.height + b.bh - 1) / b.bh;
  return b;
}

raster::Offset3 block_offset(const BlockSurface& b, VkOffset3D o) {
  return {int32_t(o.x / int32_t(b.bw)), int32_t(o.y / int32_t(b.bh)), o.z};
}

raster::Extent3 block_extent(const BlockSurface& b, VkExtent3D e) {
  return {(e.width + b.bw - 1) / b.bw, (e.height + b.bh - 1) / b.bh, e.depth};
}

// Vulkan copies between a 3D image and a 2D array image map z slices to layers,
// so every side of a copy is seen as layers of 2D slices: a 3D image's z slices
// become its layers.
struct CopySide {
  BlockSurface b;
  raster::Offset3 offset;
  uint32_t layer;
};

CopySide image_side(const Image* img, const VkImageSubresourceLayers& sub, VkImageAspectFlags aspect,
                    VkOffset3D offset) {
  CopySide side{to_blocks(img->surface(aspect, sub.mipLevel, 0)), {}, sub.baseArrayLayer};
  side.offset = block_offset(side.b, offset);
  if (img->type == VK_IMAGE_TYPE_3D) {
    // Treat z slices as layers: a slice pitch step per layer.
    side.b.s.layer_pitch = side.b.s.slice_pitch;
    side.b.s.layers = side.b.s.depth;
    side.layer = uint32_t(offset.z);
    side.offset.z = 0;
    side.b.s.depth = 1;
  }
  return side;
}

uint32_t layer_span(const Image* img, const VkImageSubresourceLayers& sub, VkExtent3D extent) {
  return img->type == VK_IMAGE_TYPE_3D ? extent.depth : sub.layerCount;
}

// Each set bit of an aspect mask, one at a time.
template <class F>
void for_each_aspect(VkImageAspectFlags mask, F f) {
  for (VkImageAspectFlags a : {VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_ASPECT_STENCIL_BIT})
    if (mask & a) f(a);
}

// A buffer region laid out like the image subresource it is copied with.
CopySide buffer_side(const Buffer* buf, const VkBufferImageCopy2& r, const Image* img, VkImageAspectFlags aspect) {
  const ImagePlane* p = img->plane(aspect);
  uint32_t row_texels = r.bufferRowLength ? r.bufferRowLength : r.imageExtent.width;
  uint32_t height_texels = r.bufferImageHeight ? r.bufferImageHeight : r.imageExtent.height;
  uint32_t rows = (height_texels + p->block_height - 1) / p->block_height;
  Surface s;
  s.base = buf->data + r.bufferOffset;
  s.format = p->format;
  s.width = row_texels;
  s.height = height_texels;
  s.row_pitch = uint64_t((row_texels + p->block_width - 1) / p->block_width) * p->block_bytes;
  s.slice_pitch = s.row_pitch * rows;
  bool is3d = img->type == VK_IMAGE_TYPE_3D;
  // Layers (or z slices of a 3D image) follow each other, one image slice apart.
  s.depth = 1;
  s.layers = is3d ? r.imageExtent.depth : r.imageSubresource.layerCount;
  s.layer_pitch = s.slice_pitch;
  CopySide side{to_blocks(s), {0, 0, 0}, 0};
  return side;
}

// ---- Commands

struct CmdCopyBuffer : Cmd {
  const Buffer* src;
  const Buffer* dst;
  const VkBufferCopy2* regions;
  uint32_t count;
  void run(ExecContext&) const {
    for (uint32_t i = 0; i < count; ++i)
      std::memmove(dst->data + regions[i].dstOffset, src->data + regions[i].srcOffset, regions[i].size);
  }
};

struct CmdCopyImage : Cmd {
  const Image* src;
  const Image* dst;
  const VkImageCopy2* regions;
  uint32_t count;
  void run(ExecContext&) const {
    for (uint32_t i = 0; i < count; ++i) {
      const VkImageCopy2& r = regions[i];
      // Depth/stencil aspects match on both sides; colour-to-colour uses COLOR.
      for_each_aspect(r.srcSubresource.aspectMask, [&](VkImageAspectFlags aspect) {
        VkImageAspectFlags dst_aspect = (r.dstSubresource.aspectMask & aspect) ? aspect : r.dstSubresource.aspectMask;
        CopySide s = image_side(src, r.srcSubresource, aspect, r.srcOffset);
        CopySide d = image_side(dst, r.dstSubresource, dst_aspect, r.dstOffset);
        raster::Extent3 e = block_extent(s.b, r.extent);
        e.depth = 1;  // both sides have z folded into layers
        uint32_t layers = layer_span(src, r.srcSubresource, r.extent);
        raster::copy_texels(s.b.s, s.offset, s.layer, d.b.s, d.offset, d.layer, e, layers);
      });
    }
  }
};

struct CmdBufferImageCopy : Cmd {
  const Buffer* buffer;
  const Image* image;
  const VkBufferImageCopy2* regions;
  uint32_t count;
  bool to_image;
  void run(ExecContext&) const {
    for (uint32_t i = 0; i < count; ++i) {
      const VkBufferImageCopy2& r = regions[i];
      VkImageAspectFlags aspect = r.imageSubresource.aspectMask;
      CopySide img = image_side(image, r.imageSubresource, aspect, r.imageOffset);
      CopySide buf = buffer_side(buffer, r, image, aspect);
      raster::Extent3 e = block_extent(img.b, r.imageExtent);
      e.depth = 1;  // z is folded into layers on both sides
      uint32_t layers = layer_span(image, r.imageSubresource, r.imageExtent);
      if (to_image)
        raster::copy_texels(buf.b.s, buf.offset, 0, img.b.s, img.offset, img.layer, e, layers);
      else
        raster::copy_texels(img.b.s, img.offset, img.layer, buf.b.s, buf.offset, 0, e, layers);
    }
  }
};

struct CmdFillBuffer : Cmd {
  const Buffer* dst;
  VkDeviceSize offset, size;
  uint32_t data;
  void run(ExecContext&) const {
    uint8_t* p = dst->data + offset;
    for (VkDeviceSize i = 0; i + 4 <= size; i += 4) std::memcpy(p + i, &data, 4);
  }
};

struct CmdUpdateBuffer : Cmd {
  const Buffer* dst;
  VkDeviceSize offset, size;
  const uint8_t* bytes;
  void run(ExecContext&) const { std::memcpy(dst->data + offset, bytes, size); }
};

}  // namespace

// ---- Recording entry points

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyBuffer2(VkCommandBuffer commandBuffer, const VkCopyBufferInfo2* pInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* c = record<CmdCopyBuffer>(cb);
  if (!c) return;
  c->src = from_handle<Buffer>(pInfo->srcBuffer);
  c->dst = from_handle<Buffer>(pInfo->dstBuffer);
  c->count = pInfo->regionCount;
  c->regions = cb->copy_array(pInfo->pRegions, pInfo->regionCount);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyBuffer(VkCommandBuffer commandBuffer, VkBuffer src, VkBuffer dst,
                                                uint32_t count, const VkBufferCopy* pRegions) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* c = record<CmdCopyBuffer>(cb);
  if (!c) return;
  c->src = from_handle<Buffer>(src);
  c->dst = from_handle<Buffer>(dst);
  c->count = count;
  auto* regions = static_cast<VkBufferCopy2*>(cb->arena.alloc(sizeof(VkBufferCopy2) * count, 8));
  if (!regions && count) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    c->count = 0;
    return;
  }
  for (uint32_t i = 0; i < count; ++i)
    regions[i] = {VK_STRUCTURE_TYPE_BUFFER_COPY_2, nullptr, pRegions[i].srcOffset, pRegions[i].dstOffset,
                  pRegions[i].size};
  c->regions = regions;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyImage2(VkCommandBuffer commandBuffer, const VkCopyImageInfo2* pInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* c = record<CmdCopyImage>(cb);
  if (!c) return;
  c->src = from_handle<Image>(pInfo->srcImage);
  c->dst = from_handle<Image>(pInfo->dstImage);
  c->count = pInfo->regionCount;
  c->regions = cb->copy_array(pInfo->pRegions, pInfo->regionCount);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyImage(VkCommandBuffer commandBuffer, VkImage src, VkImageLayout,
                                               VkImage dst, VkImageLayout, uint32_t count,
                                               const VkImageCopy* pRegions) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* regions = static_cast<VkImageCopy2*>(cb->arena.alloc(sizeof(VkImageCopy2) * count, 8));
  if (!regions && count) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return;
  }
  for (uint32_t i = 0; i < count; ++i)
    regions[i] = {VK_STRUCTURE_TYPE_IMAGE_COPY_2, nullptr, pRegions[i].srcSubresource, pRegions[i].srcOffset,
                  pRegions[i].dstSubresource, pRegions[i].dstOffset, pRegions[i].extent};
  auto* c = record<CmdCopyImage>(cb);
  if (!c) return;
  c->src = from_handle<Image>(src);
  c->dst = from_handle<Image>(dst);
  c->count = count;
  c->regions = regions;
}

static VkBufferImageCopy2* convert_buffer_image_regions(CommandBuffer* cb, uint32_t count,
                                                        const VkBufferImageCopy* pRegions) {
  auto* regions = static_cast<VkBufferImageCopy2*>(cb->arena.alloc(sizeof(VkBufferImageCopy2) * count, 8));
  if (!regions) {
    if (count) cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return nullptr;
  }
  for (uint32_t i = 0; i < count; ++i) {
    const VkBufferImageCopy& r = pRegions[i];
    regions[i] = {VK_STRUCTURE_TYPE_BUFFER_IMAGE_COPY_2, nullptr, r.bufferOffset, r.bufferRowLength,
                  r.bufferImageHeight, r.imageSubresource, r.imageOffset, r.imageExtent};
  }
  return regions;
}

static void record_buffer_image(CommandBuffer* cb, VkBuffer buffer, VkImage image, bool to_image,
                                const VkBufferImageCopy2* regions, uint32_t count) {
  if (!regions && count) return;
  auto* c = record<CmdBufferImageCopy>(cb);
  if (!c) return;
  c->buffer = from_handle<Buffer>(buffer);
  c->image = from_handle<Image>(image);
  c->to_image = to_image;
  c->regions = regions;
  c->count = count;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyBufferToImage2(VkCommandBuffer commandBuffer,
                                                        const VkCopyBufferToImageInfo2* pInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  record_buffer_image(cb, pInfo->srcBuffer, pInfo->dstImage, true,
                      cb->copy_array(pInfo->pRegions, pInfo->regionCount), pInfo->regionCount);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyBufferToImage(VkCommandBuffer commandBuffer, VkBuffer src, VkImage dst,
                                                       VkImageLayout, uint32_t count,
                                                       const VkBufferImageCopy* pRegions) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  record_buffer_image(cb, src, dst, true, convert_buffer_image_regions(cb, count, pRegions), count);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyImageToBuffer2(VkCommandBuffer commandBuffer,
                                                        const VkCopyImageToBufferInfo2* pInfo) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  record_buffer_image(cb, pInfo->dstBuffer, pInfo->srcImage, false,
                      cb->copy_array(pInfo->pRegions, pInfo->regionCount), pInfo->regionCount);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdCopyImageToBuffer(VkCommandBuffer commandBuffer, VkImage src, VkImageLayout,
                                                       VkBuffer dst, uint32_t count,
                                                       const VkBufferImageCopy* pRegions) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  record_buffer_image(cb, dst, src, false, convert_buffer_image_regions(cb, count, pRegions), count);
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdFillBuffer(VkCommandBuffer commandBuffer, VkBuffer dstBuffer,
                                                VkDeviceSize offset, VkDeviceSize size, uint32_t data) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  auto* c = record<CmdFillBuffer>(cb);
  if (!c) return;
  c->dst = from_handle<Buffer>(dstBuffer);
  c->offset = offset;
  // VK_WHOLE_SIZE fills to the end, rounded down to a multiple of 4.
  c->size = size == VK_WHOLE_SIZE ? (c->dst->size - offset) & ~VkDeviceSize(3) : size;
  c->data = data;
}

VKAPI_ATTR void VKAPI_CALL mosaic_CmdUpdateBuffer(VkCommandBuffer commandBuffer, VkBuffer dstBuffer,
                                                  VkDeviceSize offset, VkDeviceSize size, const void* pData) {
  CommandBuffer* cb = cmd_buffer(commandBuffer);
  const uint8_t* bytes = cb->copy_array(static_cast<const uint8_t*>(pData), uint32_t(size));
  if (!bytes) return;
  auto* c = record<CmdUpdateBuffer>(cb);
  if (!c) return;
  c->dst = from_handle<Buffer>(dstBuffer);
  c->offset = offset;
  c->size = size;
  c->bytes = bytes;
}
