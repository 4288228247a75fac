// Shared helpers of the transfer-command API tests (transfer_test.cpp,
// transfer_image_test.cpp): images with a tracked layout, barriers, and a host
// model of one mip level whose bytes the tests compute themselves. The texel
// block sizes below come from the Vulkan spec's format tables, not from Mosaic.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "api/vk_fixture.h"

namespace transfer_test {

constexpr uint8_t kSentinel = 0xCD;
constexpr VkImageUsageFlags kSrcDst = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
constexpr VkBufferUsageFlags kBufSrcDst = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

// Deterministic bytes that differ from one index to the next.
inline uint8_t pattern_byte(size_t i, uint32_t seed) {
  uint32_t x = uint32_t(i) * 2654435761u + seed * 40503u + 0x9e3779b9u;
  x ^= x >> 15;
  x *= 0x2c1b3c6du;
  x ^= x >> 12;
  return uint8_t(x);
}
inline std::vector<uint8_t> pattern(size_t n, uint32_t seed) {
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = pattern_byte(i, seed);
  return v;
}

// Bytes and size in texels of one texel block of an aspect, as laid out in buffers.
struct Block {
  uint32_t bytes, w, h;
};
inline Block block_of(VkFormat f, VkImageAspectFlags aspect) {
  if (aspect == VK_IMAGE_ASPECT_STENCIL_BIT) return {1, 1, 1};
  switch (f) {
    case VK_FORMAT_R8_UINT:
      return {1, 1, 1};
    case VK_FORMAT_R16_UINT: case VK_FORMAT_R16_SINT: case VK_FORMAT_D16_UNORM:
      return {2, 1, 1};
    case VK_FORMAT_R8G8B8A8_UNORM: case VK_FORMAT_R8G8B8A8_SRGB: case VK_FORMAT_R8G8B8A8_UINT: case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_R32_UINT: case VK_FORMAT_A2B10G10R10_UNORM_PACK32: case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_D24_UNORM_S8_UINT:  // the depth aspect: 32-bit words, D24 in the low bits
      return {4, 1, 1};
    case VK_FORMAT_R32G32_UINT: case VK_FORMAT_R16G16B16A16_SFLOAT:
      return {8, 1, 1};
    case VK_FORMAT_R32G32B32A32_SFLOAT: case VK_FORMAT_R32G32B32A32_UINT:
      return {16, 1, 1};
    case VK_FORMAT_BC1_RGB_UNORM_BLOCK: case VK_FORMAT_BC1_RGBA_UNORM_BLOCK:
      return {8, 4, 4};
    case VK_FORMAT_BC7_UNORM_BLOCK:
      return {16, 4, 4};
    default:
      ADD_FAILURE() << "block_of: format " << int(f) << " not in the test's table";
      return {1, 1, 1};
  }
}

inline VkImageAspectFlags all_aspects(VkFormat f) {
  switch (f) {
    case VK_FORMAT_D16_UNORM: case VK_FORMAT_D32_SFLOAT: return VK_IMAGE_ASPECT_DEPTH_BIT;
    case VK_FORMAT_S8_UINT: return VK_IMAGE_ASPECT_STENCIL_BIT;
    case VK_FORMAT_D24_UNORM_S8_UINT: return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    default: return VK_IMAGE_ASPECT_COLOR_BIT;
  }
}

// Host copy of one aspect of one mip level: all its layers (or z slices), tightly
// packed texel blocks, layer after layer, the layout of a buffer copy with
// bufferRowLength = bufferImageHeight = 0.
struct Level {
  Block b{1, 1, 1};
  uint32_t w = 0, h = 0, d = 1, layers = 1;  // w, h in texels
  uint32_t bx = 0, by = 0;                   // in blocks
  std::vector<uint8_t> bytes;
  size_t size() const { return size_t(bx) * by * d * layers * b.bytes; }
  // The block holding texel (x, y) of slice z of layer `layer`.
  uint8_t* at(uint32_t x, uint32_t y, uint32_t z = 0, uint32_t layer = 0) {
    return bytes.data() + ((size_t(layer * d + z) * by + y / b.h) * bx + x / b.w) * b.bytes;
  }
};

class TransferTest : public mosaic_test::VkTest {
 protected:
  struct Img {
    mosaic_test::TestImage t;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImageAspectFlags aspects = 0;
  };

  Img image(VkImageType type, VkFormat format, VkExtent3D extent, uint32_t mips = 1, uint32_t layers = 1,
            VkImageUsageFlags usage = kSrcDst, VkImageTiling tiling = VK_IMAGE_TILING_OPTIMAL,
            VkImageLayout initial = VK_IMAGE_LAYOUT_UNDEFINED) {
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = type;
    ici.format = format;
    ici.extent = extent;
    ici.mipLevels = mips;
    ici.arrayLayers = layers;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = tiling;
    ici.usage = usage;
    ici.initialLayout = initial;
    Img img;
    img.t = make_image(ici);
    img.layout = initial;
    img.aspects = all_aspects(format);
    return img;
  }
  Img image2d(VkFormat format, uint32_t w, uint32_t h, uint32_t mips = 1, uint32_t layers = 1) {
    return image(VK_IMAGE_TYPE_2D, format, {w, h, 1}, mips, layers);
  }

  VkFormatFeatureFlags optimal_features(VkFormat f) {
    VkFormatProperties p{};
    vkGetPhysicalDeviceFormatProperties(physical_, f, &p);
    return p.optimalTilingFeatures;
  }

  // Moves every subresource of img to `layout`, with vkCmdPipelineBarrier or,
  // when sync2, vkCmdPipelineBarrier2; transfer writes before are made visible
  // to transfer reads and writes after.
  void transition(VkCommandBuffer cb, Img& img, VkImageLayout layout, bool sync2 = false) {
    VkImageSubresourceRange range{img.aspects, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
    VkAccessFlags src_access = img.layout == VK_IMAGE_LAYOUT_UNDEFINED ? 0 : VK_ACCESS_TRANSFER_WRITE_BIT;
    if (img.layout == VK_IMAGE_LAYOUT_PREINITIALIZED) src_access = VK_ACCESS_HOST_WRITE_BIT;
    if (sync2) {
      VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
      b.srcStageMask = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT;
      b.srcAccessMask = src_access;
      b.dstStageMask = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
      b.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT;
      b.oldLayout = img.layout;
      b.newLayout = layout;
      b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      b.image = img.t.image;
      b.subresourceRange = range;
      VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
      dep.imageMemoryBarrierCount = 1;
      dep.pImageMemoryBarriers = &b;
      vkCmdPipelineBarrier2(cb, &dep);
    } else {
      VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
      b.srcAccessMask = src_access;
      b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
      b.oldLayout = img.layout;
      b.newLayout = layout;
      b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      b.image = img.t.image;
      b.subresourceRange = range;
      vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                           VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
    }
    img.layout = layout;
  }

  // Makes transfer writes to buffers visible to the host (after the last copy).
  static void to_host(VkCommandBuffer cb) {
    VkMemoryBarrier m{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &m, 0, nullptr, 0,
                         nullptr);
  }

  // An empty model of one aspect of mip level `mip` of img.
  Level level(const Img& img, VkImageAspectFlags aspect, uint32_t mip) {
    const VkImageCreateInfo& ci = img.t.info;
    Level l;
    l.b = block_of(ci.format, aspect);
    l.w = std::max(1u, ci.extent.width >> mip);
    l.h = std::max(1u, ci.extent.height >> mip);
    l.d = std::max(1u, ci.extent.depth >> mip);
    l.layers = ci.arrayLayers;
    l.bx = (l.w + l.b.w - 1) / l.b.w;
    l.by = (l.h + l.b.h - 1) / l.b.h;
    l.bytes.assign(l.size(), 0);
    return l;
  }
  Level pattern_level(const Img& img, VkImageAspectFlags aspect, uint32_t mip, uint32_t seed) {
    Level l = level(img, aspect, mip);
    l.bytes = pattern(l.size(), seed);
    return l;
  }

  static VkBufferImageCopy whole(const Level& l, VkImageAspectFlags aspect, uint32_t mip) {
    VkBufferImageCopy r{};
    r.imageSubresource = {aspect, mip, 0, l.layers};
    r.imageExtent = {l.w, l.h, l.d};
    return r;
  }

  // Writes the model into its mip level (every layer) with vkCmdCopyBufferToImage.
  void write(Img& img, VkImageAspectFlags aspect, uint32_t mip, const Level& l) {
    mosaic_test::TestBuffer buf = make_buffer(l.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    std::memcpy(buf.data, l.bytes.data(), l.size());
    VkCommandBuffer cb = begin_commands();
    transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    VkBufferImageCopy r = whole(l, aspect, mip);
    vkCmdCopyBufferToImage(cb, buf.buffer, img.t.image, img.layout, 1, &r);
    submit_and_wait(cb);
  }
  // Fills every mip level of every aspect with a pattern and returns the models,
  // indexed [aspect index][mip] (aspect index 0: colour or depth, 1: stencil).
  std::vector<std::vector<Level>> fill(Img& img, uint32_t seed) {
    std::vector<std::vector<Level>> out;
    for (VkImageAspectFlags a : {VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_ASPECT_STENCIL_BIT}) {
      if (!(img.aspects & a)) continue;
      out.emplace_back();
      for (uint32_t m = 0; m < img.t.info.mipLevels; ++m) {
        Level l = pattern_level(img, a, m, seed + 17 * m + 101 * uint32_t(out.size()));
        if (img.t.info.format == VK_FORMAT_D32_SFLOAT && a == VK_IMAGE_ASPECT_DEPTH_BIT)
          for (size_t i = 0; i < l.size(); i += 4) {  // depth copied in must lie in [0, 1]
            float f = float(l.bytes[i]) / 256.0f;
            std::memcpy(&l.bytes[i], &f, 4);
          }
        write(img, a, m, l);
        out.back().push_back(std::move(l));
      }
    }
    return out;
  }

  // Reads one aspect of a whole mip level (every layer) back with
  // vkCmdCopyImageToBuffer or, when use2, vkCmdCopyImageToBuffer2.
  Level read(Img& img, VkImageAspectFlags aspect, uint32_t mip, bool use2 = false) {
    Level l = level(img, aspect, mip);
    mosaic_test::TestBuffer buf = make_buffer(l.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    std::memset(buf.data, kSentinel, l.size());
    VkCommandBuffer cb = begin_commands();
    transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, use2);
    VkBufferImageCopy r = whole(l, aspect, mip);
    if (use2) {
      VkBufferImageCopy2 r2{VK_STRUCTURE_TYPE_BUFFER_IMAGE_COPY_2, nullptr, 0, 0, 0, r.imageSubresource,
                            r.imageOffset, r.imageExtent};
      VkCopyImageToBufferInfo2 info{VK_STRUCTURE_TYPE_COPY_IMAGE_TO_BUFFER_INFO_2, nullptr, img.t.image, img.layout,
                                    buf.buffer, 1, &r2};
      vkCmdCopyImageToBuffer2(cb, &info);
    } else {
      vkCmdCopyImageToBuffer(cb, img.t.image, img.layout, buf.buffer, 1, &r);
    }
    to_host(cb);
    submit_and_wait(cb);
    std::memcpy(l.bytes.data(), buf.data, l.size());
    return l;
  }
};

// Compares two models block by block and names the first difference.
inline ::testing::AssertionResult same_level(const Level& want, const Level& got) {
  if (want.size() != got.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (size_t i = 0; i < want.size(); ++i)
    if (want.bytes[i] != got.bytes[i]) {
      size_t blk = i / want.b.bytes;
      size_t x = blk % want.bx, y = blk / want.bx % want.by, zl = blk / (size_t(want.bx) * want.by);
      return ::testing::AssertionFailure() << "byte " << i << " (block " << x << "," << y << " slice/layer " << zl
                                           << ", byte " << i % want.b.bytes << "): want " << int(want.bytes[i])
                                           << " got " << int(got.bytes[i]);
    }
  return ::testing::AssertionSuccess();
}

}  // namespace transfer_test
