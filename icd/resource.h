// Buffers, buffer views, images and image views, and how images lie in memory.
#pragma once
#include "icd/memory.h"
#include "raster/format.h"
#include "raster/sampler.h"
#include "raster/surface.h"

namespace mosaic {

struct Buffer : Object {
  Buffer() : Object(VK_OBJECT_TYPE_BUFFER) {}
  VkDeviceSize size = 0;
  VkBufferUsageFlags usage = 0;
  VkBufferCreateFlags flags = 0;
  uint8_t* data = nullptr;  // set by vkBindBufferMemory
  Device* device = nullptr;  // whose address registry holds it (SHADER_DEVICE_ADDRESS usage, bound)
};

struct BufferView : Object {
  BufferView() : Object(VK_OBJECT_TYPE_BUFFER_VIEW) {}
  Buffer* buffer = nullptr;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkDeviceSize offset = 0, range = 0;
  // The view as a 1D image of `elements` texels with one level, built at
  // creation (the buffer's memory is bound by then); texel buffer descriptors
  // point at it, and raster's fetch / storage callbacks read it.
  raster::SampledImage texels;
};

inline constexpr uint32_t kMaxMipLevels = 15;  // log2(16384) + 1

// One plane of an image: colour images have one; depth/stencil images have a
// depth plane and a stencil plane (raster::depth_plane_format). Subresources are
// laid out mip-major: all layers of mip 0, then all layers of mip 1, ...
struct ImagePlane {
  raster::FormatId format = 0;
  VkImageAspectFlags aspect = 0;
  uint32_t block_bytes = 0, block_width = 1, block_height = 1;
  VkDeviceSize offset = 0;  // of the plane within the image
  VkDeviceSize mip_offset[kMaxMipLevels] = {};
  VkDeviceSize row_pitch[kMaxMipLevels] = {};
  VkDeviceSize slice_pitch[kMaxMipLevels] = {};
  VkDeviceSize layer_pitch[kMaxMipLevels] = {};
};

struct Image : Object {
  Image() : Object(VK_OBJECT_TYPE_IMAGE) {}
  VkImageType type = VK_IMAGE_TYPE_2D;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent3D extent = {};
  uint32_t mip_levels = 1, array_layers = 1;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkImageTiling tiling = VK_IMAGE_TILING_OPTIMAL;
  VkImageUsageFlags usage = 0;
  VkImageCreateFlags flags = 0;
  uint32_t plane_count = 0;
  ImagePlane planes[2];
  VkDeviceSize size = 0;  // bytes of memory the image needs
  uint8_t* data = nullptr;  // set by vkBindImageMemory

  VkExtent3D mip_extent(uint32_t mip) const;
  // The plane holding the given single aspect (COLOR, DEPTH or STENCIL).
  const ImagePlane* plane(VkImageAspectFlags aspect) const;
  // A Surface over one mip level of one aspect, starting at base_layer.
  raster::Surface surface(VkImageAspectFlags aspect, uint32_t mip, uint32_t base_layer) const;
};

struct ImageView : Object {
  ImageView() : Object(VK_OBJECT_TYPE_IMAGE_VIEW) {}
  Image* image = nullptr;
  VkImageViewType view_type = VK_IMAGE_VIEW_TYPE_2D;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkComponentMapping components = {};
  VkImageSubresourceRange range = {};
  // What the sampler reads, built once at view creation (the image's memory is
  // bound by then); sampled- and storage-image descriptors point at it
  // (descriptor_set.cpp; storage images use level[0], the view's one level).
  raster::SampledImage sampled;
};

// Fills planes, pitches and size of an image from its create info; false when
// the format is not one Mosaic knows.
bool compute_image_layout(Image* image);

}  // namespace mosaic
