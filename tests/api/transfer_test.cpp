// Buffer commands, buffer <-> image copies and image copies, checked against
// bytes the test computes itself from what it wrote (destinations are filled
// with a sentinel or a different pattern first, so a copy that does nothing or
// lands in the wrong place fails).
#include "api/transfer_util.h"

using namespace transfer_test;
using mosaic_test::TestBuffer;

class TransferBuffer : public TransferTest {
 protected:
  TestBuffer buffer(VkDeviceSize size, uint32_t seed) {
    TestBuffer b = make_buffer(size, kBufSrcDst);
    std::vector<uint8_t> p = pattern(size, seed);
    std::memcpy(b.data, p.data(), size);
    return b;
  }
  TestBuffer sentinel(VkDeviceSize size) {
    TestBuffer b = make_buffer(size, kBufSrcDst);
    std::memset(b.data, kSentinel, size);
    return b;
  }
};

static ::testing::AssertionResult same_bytes(const uint8_t* want, const uint8_t* got, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (want[i] != got[i])
      return ::testing::AssertionFailure() << "byte " << i << ": want " << int(want[i]) << " got " << int(got[i]);
  return ::testing::AssertionSuccess();
}

TEST_F(TransferBuffer, CopyBufferRegions) {
  TestBuffer src = buffer(256, 1), dst = sentinel(300);
  VkBufferCopy regions[3] = {{0, 10, 16}, {100, 200, 57}, {37, 60, 3}};
  VkCommandBuffer cb = begin_commands();
  vkCmdCopyBuffer(cb, src.buffer, dst.buffer, 3, regions);
  to_host(cb);
  submit_and_wait(cb);
  std::vector<uint8_t> want(300, kSentinel);
  for (const VkBufferCopy& r : regions) std::memcpy(&want[r.dstOffset], src.data + r.srcOffset, r.size);
  EXPECT_TRUE(same_bytes(want.data(), dst.data, 300));
}

// vkCmdCopyBuffer2, then a second copy that reads the first one's result after a
// buffer barrier.
TEST_F(TransferBuffer, CopyBuffer2ChainedThroughBarrier) {
  TestBuffer a = buffer(128, 2), b = sentinel(128), c = sentinel(64);
  VkBufferCopy2 r1[2] = {{VK_STRUCTURE_TYPE_BUFFER_COPY_2, nullptr, 4, 0, 40},
                         {VK_STRUCTURE_TYPE_BUFFER_COPY_2, nullptr, 64, 80, 48}};
  VkBufferCopy2 r2{VK_STRUCTURE_TYPE_BUFFER_COPY_2, nullptr, 30, 5, 56};  // spans both regions and a gap
  VkCommandBuffer cb = begin_commands();
  VkCopyBufferInfo2 i1{VK_STRUCTURE_TYPE_COPY_BUFFER_INFO_2, nullptr, a.buffer, b.buffer, 2, r1};
  vkCmdCopyBuffer2(cb, &i1);
  VkBufferMemoryBarrier2 bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
  bb.srcStageMask = bb.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
  bb.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
  bb.dstAccessMask = VK_ACCESS_2_TRANSFER_READ_BIT;
  bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  bb.buffer = b.buffer;
  bb.size = VK_WHOLE_SIZE;
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.bufferMemoryBarrierCount = 1;
  dep.pBufferMemoryBarriers = &bb;
  vkCmdPipelineBarrier2(cb, &dep);
  VkCopyBufferInfo2 i2{VK_STRUCTURE_TYPE_COPY_BUFFER_INFO_2, nullptr, b.buffer, c.buffer, 1, &r2};
  vkCmdCopyBuffer2(cb, &i2);
  to_host(cb);
  submit_and_wait(cb);
  std::vector<uint8_t> wb(128, kSentinel), wc(64, kSentinel);
  for (const VkBufferCopy2& r : r1) std::memcpy(&wb[r.dstOffset], a.data + r.srcOffset, r.size);
  std::memcpy(&wc[r2.dstOffset], &wb[r2.srcOffset], r2.size);
  EXPECT_TRUE(same_bytes(wb.data(), b.data, 128));
  EXPECT_TRUE(same_bytes(wc.data(), c.data, 64));
}

TEST_F(TransferBuffer, FillBuffer) {
  TestBuffer b = sentinel(130);  // not a multiple of 4
  const uint32_t v1 = 0x11223344u, v2 = 0xa5b6c7d8u;
  VkCommandBuffer cb = begin_commands();
  vkCmdFillBuffer(cb, b.buffer, 8, 20, v1);
  vkCmdFillBuffer(cb, b.buffer, 100, VK_WHOLE_SIZE, v2);  // 30 bytes left: fills 28
  to_host(cb);
  submit_and_wait(cb);
  std::vector<uint8_t> want(130, kSentinel);
  for (size_t o = 8; o < 28; o += 4) std::memcpy(&want[o], &v1, 4);
  for (size_t o = 100; o < 128; o += 4) std::memcpy(&want[o], &v2, 4);
  EXPECT_TRUE(same_bytes(want.data(), b.data, 130));
}

TEST_F(TransferBuffer, UpdateBuffer) {
  TestBuffer b = sentinel(2048);
  std::vector<uint8_t> d1 = pattern(40, 3), d2 = pattern(1500, 4);
  VkCommandBuffer cb = begin_commands();
  vkCmdUpdateBuffer(cb, b.buffer, 12, d1.size(), d1.data());
  vkCmdUpdateBuffer(cb, b.buffer, 200, d2.size(), d2.data());
  d1.assign(40, 0);  // the data is copied at record time
  to_host(cb);
  submit_and_wait(cb);
  std::vector<uint8_t> want(2048, kSentinel);
  std::vector<uint8_t> p1 = pattern(40, 3);
  std::memcpy(&want[12], p1.data(), 40);
  std::memcpy(&want[200], d2.data(), d2.size());
  EXPECT_TRUE(same_bytes(want.data(), b.data, 2048));
}

// ---- Buffer <-> image

namespace {

// Copies a buffer region's texels into (want) or out of (extract) a model, per the
// spec's buffer addressing: block (x, y) of slice/layer z sits at
// offset + ((z * imageHeight/bh + y/bh) * rowLength/bw + x/bw) * blockBytes.
struct Region {
  VkDeviceSize offset;
  uint32_t row_length, image_height;
  VkOffset3D o;
  VkExtent3D e;
  uint32_t base_layer, layers;  // of the image side
  bool is3d;
};

size_t buffer_index(const Block& b, const Region& r, uint32_t x, uint32_t y, uint32_t zl) {
  uint32_t rl = r.row_length ? r.row_length : r.e.width, ih = r.image_height ? r.image_height : r.e.height;
  uint32_t bpr = (rl + b.w - 1) / b.w, rows = (ih + b.h - 1) / b.h;
  return size_t(r.offset) + ((size_t(zl) * rows + y / b.h) * bpr + x / b.w) * b.bytes;
}

template <class F>
void for_region_blocks(const Level& l, const Region& r, F f) {
  uint32_t slices = r.is3d ? r.e.depth : r.layers;
  for (uint32_t zl = 0; zl < slices; ++zl)
    for (uint32_t y = 0; y < r.e.height; y += l.b.h)
      for (uint32_t x = 0; x < r.e.width; x += l.b.w) {
        uint32_t ix = uint32_t(r.o.x) + x, iy = uint32_t(r.o.y) + y;
        uint32_t z = r.is3d ? uint32_t(r.o.z) + zl : 0, layer = r.is3d ? 0 : r.base_layer + zl;
        f(zl, x, y, ix, iy, z, layer);
      }
}

void apply_to_model(Level& l, const Region& r, const uint8_t* buf) {
  for_region_blocks(l, r, [&](uint32_t zl, uint32_t x, uint32_t y, uint32_t ix, uint32_t iy, uint32_t z, uint32_t layer) {
    std::memcpy(l.at(ix, iy, z, layer), buf + buffer_index(l.b, r, x, y, zl), l.b.bytes);
  });
}

VkBufferImageCopy to_copy(const Region& r, VkImageAspectFlags aspect, uint32_t mip) {
  VkBufferImageCopy c{};
  c.bufferOffset = r.offset;
  c.bufferRowLength = r.row_length;
  c.bufferImageHeight = r.image_height;
  c.imageSubresource = {aspect, mip, r.base_layer, r.layers};
  c.imageOffset = r.o;
  c.imageExtent = r.e;
  return c;
}

}  // namespace

class TransferBufferImage : public TransferTest {
 protected:
  // Uploads region r of a pattern buffer into (aspect, mip) of img, either with
  // vkCmdCopyBufferToImage or its 2 form, and applies it to the model.
  void upload(Img& img, VkImageAspectFlags aspect, uint32_t mip, const Region& r, size_t buf_size, uint32_t seed,
              bool use2, Level& model) {
    TestBuffer buf = make_buffer(buf_size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    std::vector<uint8_t> p = pattern(buf_size, seed);
    std::memcpy(buf.data, p.data(), buf_size);
    VkCommandBuffer cb = begin_commands();
    transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, use2);
    VkBufferImageCopy c = to_copy(r, aspect, mip);
    if (use2) {
      VkBufferImageCopy2 c2{VK_STRUCTURE_TYPE_BUFFER_IMAGE_COPY_2, nullptr, c.bufferOffset, c.bufferRowLength,
                            c.bufferImageHeight, c.imageSubresource, c.imageOffset, c.imageExtent};
      VkCopyBufferToImageInfo2 info{VK_STRUCTURE_TYPE_COPY_BUFFER_TO_IMAGE_INFO_2, nullptr, buf.buffer, img.t.image,
                                    img.layout, 1, &c2};
      vkCmdCopyBufferToImage2(cb, &info);
    } else {
      vkCmdCopyBufferToImage(cb, buf.buffer, img.t.image, img.layout, 1, &c);
    }
    submit_and_wait(cb);
    apply_to_model(model, r, p.data());
  }
  // Downloads region r into a sentinel-filled buffer and checks every byte of it:
  // the region's blocks equal the model, the gaps keep the sentinel.
  void check_download(Img& img, VkImageAspectFlags aspect, uint32_t mip, const Region& r, size_t buf_size,
                      bool use2, Level& model, uint32_t mask = 0xffffffffu) {
    TestBuffer buf = make_buffer(buf_size, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    std::memset(buf.data, kSentinel, buf_size);
    VkCommandBuffer cb = begin_commands();
    transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, use2);
    VkBufferImageCopy c = to_copy(r, aspect, mip);
    if (use2) {
      VkBufferImageCopy2 c2{VK_STRUCTURE_TYPE_BUFFER_IMAGE_COPY_2, nullptr, c.bufferOffset, c.bufferRowLength,
                            c.bufferImageHeight, c.imageSubresource, c.imageOffset, c.imageExtent};
      VkCopyImageToBufferInfo2 info{VK_STRUCTURE_TYPE_COPY_IMAGE_TO_BUFFER_INFO_2, nullptr, img.t.image, img.layout,
                                    buf.buffer, 1, &c2};
      vkCmdCopyImageToBuffer2(cb, &info);
    } else {
      vkCmdCopyImageToBuffer(cb, img.t.image, img.layout, buf.buffer, 1, &c);
    }
    to_host(cb);
    submit_and_wait(cb);
    std::vector<uint8_t> want(buf_size, kSentinel);
    for_region_blocks(model, r, [&](uint32_t zl, uint32_t x, uint32_t y, uint32_t ix, uint32_t iy, uint32_t z,
                                    uint32_t layer) {
      std::memcpy(&want[buffer_index(model.b, r, x, y, zl)], model.at(ix, iy, z, layer), model.b.bytes);
    });
    if (mask != 0xffffffffu)  // D24: the top 8 bits of each word are undefined
      for_region_blocks(model, r, [&](uint32_t zl, uint32_t x, uint32_t y, uint32_t, uint32_t, uint32_t, uint32_t) {
        size_t i = buffer_index(model.b, r, x, y, zl);
        uint32_t w, g;
        std::memcpy(&w, &want[i], 4);
        std::memcpy(&g, buf.data + i, 4);
        w &= mask;
        g &= mask;
        std::memcpy(&want[i], &w, 4);
        std::memcpy(buf.data + i, &g, 4);
      });
    EXPECT_TRUE(same_bytes(want.data(), buf.data, buf_size)) << "download of mip " << mip;
  }
  // Reads the whole level back and compares it with the model.
  void check_level(Img& img, VkImageAspectFlags aspect, uint32_t mip, const Level& model, bool use2 = false) {
    EXPECT_TRUE(same_level(model, read(img, aspect, mip, use2))) << "mip " << mip;
  }
};

// Regions with bufferRowLength/bufferImageHeight larger than the extent, image
// offsets, mip levels > 0 and several array layers, in both directions.
TEST_F(TransferBufferImage, RowLengthOffsetsMipsLayers) {
  Img img = image2d(VK_FORMAT_R8G8B8A8_UNORM, 16, 12, 3, 3);
  auto models = fill(img, 10);
  std::vector<Level>& m = models[0];
  // mip 1 is 8x6: layers 1..2, offset (2,1), 5x4 texels, rows of 9, images of 6 rows.
  Region a{16, 9, 6, {2, 1, 0}, {5, 4, 1}, 1, 2, false};
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, a, 16 + 9 * 6 * 4 * 2, 11, false, m[1]);
  // mip 2 is 4x3: layer 0, offset (1,1), 3x2, tight.
  Region b{8, 0, 0, {1, 1, 0}, {3, 2, 1}, 0, 1, false};
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 2, b, 8 + 3 * 2 * 4, 12, false, m[2]);
  for (uint32_t mip = 0; mip < 3; ++mip) check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, mip, m[mip]);
  Region c{4, 7, 5, {1, 0, 0}, {6, 5, 1}, 0, 3, false};
  check_download(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, c, 4 + 7 * 5 * 4 * 3 + 12, false, m[1]);
}

TEST_F(TransferBufferImage, CopyBufferToImage2AndBack) {
  Img img = image2d(VK_FORMAT_R16G16B16A16_SFLOAT, 10, 7, 2, 2);
  auto models = fill(img, 20);
  std::vector<Level>& m = models[0];
  Region a{24, 12, 9, {3, 2, 0}, {6, 5, 1}, 0, 2, false};
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, a, 24 + 12 * 9 * 8 * 2, 21, true, m[0]);
  Region b{0, 0, 0, {4, 2, 0}, {1, 1, 1}, 1, 1, false};  // one texel, the last of mip 1 (5x3)
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, b, 8, 22, true, m[1]);
  check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, m[0], true);
  check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, m[1], true);
  Region c{16, 8, 6, {2, 1, 0}, {5, 4, 1}, 1, 1, false};
  check_download(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, c, 16 + 8 * 6 * 8 + 8, true, m[0]);
}

TEST_F(TransferBufferImage, Image3D) {
  Img img = image(VK_IMAGE_TYPE_3D, VK_FORMAT_R16_UINT, {8, 6, 5}, 2);
  auto models = fill(img, 30);
  std::vector<Level>& m = models[0];
  Region a{6, 5, 4, {1, 2, 1}, {3, 2, 3}, 0, 1, true};
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, a, 6 + 5 * 4 * 3 * 2, 31, false, m[0]);
  Region b{0, 0, 0, {1, 1, 1}, {3, 2, 1}, 0, 1, true};  // mip 1 is 4x3x2
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, b, 3 * 2 * 2, 32, true, m[1]);
  check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, m[0]);
  check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, m[1]);
  Region c{2, 7, 5, {0, 1, 2}, {6, 4, 3}, 0, 1, true};
  check_download(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, c, 2 + 7 * 5 * 3 * 2 + 6, true, m[0]);
}

// A linear image read straight from its memory (vkGetImageSubresourceLayout): the
// copy is checked without any copy back.
TEST_F(TransferBufferImage, LinearImageBytesInMemory) {
  Img img = image(VK_IMAGE_TYPE_2D, VK_FORMAT_R8G8B8A8_UNORM, {8, 4, 1}, 1, 1, kSrcDst, VK_IMAGE_TILING_LINEAR,
                  VK_IMAGE_LAYOUT_PREINITIALIZED);
  VkImageSubresource sub{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0};
  VkSubresourceLayout lay{};
  vkGetImageSubresourceLayout(device_, img.t.image, &sub, &lay);
  ASSERT_GE(lay.rowPitch, 32u);
  void* p = nullptr;
  VK_CHECK(vkMapMemory(device_, img.t.memory, 0, VK_WHOLE_SIZE, 0, &p));
  auto* mem = static_cast<uint8_t*>(p) + lay.offset;
  Level m = level(img, VK_IMAGE_ASPECT_COLOR_BIT, 0);
  m.bytes = pattern(m.size(), 40);
  for (uint32_t y = 0; y < 4; ++y) std::memcpy(mem + y * lay.rowPitch, m.at(0, y), 32);
  Region a{4, 6, 0, {1, 1, 0}, {5, 2, 1}, 0, 1, false};
  upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, a, 4 + 6 * 2 * 4, 41, false, m);
  for (uint32_t y = 0; y < 4; ++y)
    EXPECT_TRUE(same_bytes(m.at(0, y), mem + y * lay.rowPitch, 32)) << "row " << y;
  // And out again: bytes the host wrote, read by a copy.
  Region c{0, 0, 0, {0, 0, 0}, {8, 4, 1}, 0, 1, false};
  check_download(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, c, 8 * 4 * 4, false, m);
  vkUnmapMemory(device_, img.t.memory);
}

// Block copies of a compressed format: offsets, row lengths and image heights in
// texels (multiples of the block), and a mip level whose width ends inside a block.
TEST_F(TransferBufferImage, CompressedBlocks) {
  for (VkFormat f : {VK_FORMAT_BC1_RGBA_UNORM_BLOCK, VK_FORMAT_BC7_UNORM_BLOCK}) {
    SCOPED_TRACE(f);
    const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
    ASSERT_EQ(optimal_features(f) & need, need) << "transfer features of a compressed format";
    Img img = image2d(f, 12, 8, 2, 2);  // mip 1: 6x4, two blocks across, the second half used
    auto models = fill(img, 50);
    std::vector<Level>& m = models[0];
    const uint32_t bb = m[0].b.bytes;
    Region a{bb, 16, 8, {4, 4, 0}, {8, 4, 1}, 1, 1, false};
    upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, a, bb + 4 * 2 * bb, 51, false, m[0]);
    Region b{0, 0, 0, {4, 0, 0}, {2, 4, 1}, 0, 2, false};  // extent reaches the mip's edge
    upload(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, b, 2 * bb, 52, true, m[1]);
    check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, m[0]);
    check_level(img, VK_IMAGE_ASPECT_COLOR_BIT, 1, m[1], true);
    Region c{bb * 2, 12, 8, {4, 0, 0}, {8, 8, 1}, 0, 2, false};
    check_download(img, VK_IMAGE_ASPECT_COLOR_BIT, 0, c, bb * 2 + 3 * 2 * 2 * bb, false, m[0]);
  }
}

// Depth and stencil aspects in buffers: D32 as floats, D24 as 32-bit words whose
// top 8 bits are undefined, stencil as bytes.
TEST_F(TransferBufferImage, DepthStencilAspects) {
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  for (VkFormat f : {VK_FORMAT_D32_SFLOAT, VK_FORMAT_D24_UNORM_S8_UINT, VK_FORMAT_S8_UINT}) {
    SCOPED_TRACE(f);
    ASSERT_EQ(optimal_features(f) & need, need);
    Img img = image2d(f, 7, 5, 2, 2);
    auto models = fill(img, 60);
    size_t ai = 0;
    for (VkImageAspectFlags a : {VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_ASPECT_STENCIL_BIT}) {
      if (!(img.aspects & a)) continue;
      std::vector<Level>& m = models[ai++];
      const uint32_t mask = f == VK_FORMAT_D24_UNORM_S8_UINT && a == VK_IMAGE_ASPECT_DEPTH_BIT ? 0xffffffu : ~0u;
      const uint32_t bb = m[0].b.bytes;
      Region r{4, 9, 4, {2, 1, 0}, {4, 3, 1}, 1, 1, false};
      if (f == VK_FORMAT_D32_SFLOAT) {
        // Depth values copied in must lie in [0, 1]: upload floats, not random bytes.
        TestBuffer buf = make_buffer(4 + 9 * 4 * 4, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
        for (uint32_t i = 0; i < 9 * 4 + 1; ++i) {
          float v = float(i) / 64.0f;
          std::memcpy(buf.data + 4 * i, &v, 4);
        }
        VkCommandBuffer cb = begin_commands();
        transition(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkBufferImageCopy c = to_copy(r, a, 0);
        vkCmdCopyBufferToImage(cb, buf.buffer, img.t.image, img.layout, 1, &c);
        submit_and_wait(cb);
        apply_to_model(m[0], r, buf.data);
      } else {
        upload(img, a, 0, r, 4 + 9 * 4 * bb, 61 + uint32_t(ai), ai == 1, m[0]);
      }
      Region all{0, 0, 0, {0, 0, 0}, {m[1].w, m[1].h, 1}, 0, 2, false};
      check_download(img, a, 1, all, m[1].size(), false, m[1], mask);
      Region c{8, 8, 5, {1, 0, 0}, {6, 5, 1}, 0, 2, false};
      check_download(img, a, 0, c, 8 + 8 * 5 * 2 * bb, ai == 2, m[0], mask);
    }
  }
}

// ---- Image to image

class TransferCopyImage : public TransferTest {
 protected:
  // Applies a copy to the destination model, extents in source texels.
  static void apply(Level& dst, Level& src, VkOffset3D so, VkOffset3D dof, VkExtent3D e, uint32_t src_layer,
                    uint32_t dst_layer, uint32_t layers, bool src3d, bool dst3d) {
    uint32_t n = src3d ? e.depth : layers;
    for (uint32_t l = 0; l < n; ++l)
      for (uint32_t y = 0; y < e.height; y += src.b.h)
        for (uint32_t x = 0; x < e.width; x += src.b.w) {
          uint32_t bx = x / src.b.w, by = y / src.b.h;
          const uint8_t* s = src3d ? src.at(so.x + x, so.y + y, so.z + l, 0) : src.at(so.x + x, so.y + y, 0, src_layer + l);
          uint32_t dx = dof.x + bx * dst.b.w, dy = dof.y + by * dst.b.h;
          uint8_t* d = dst3d ? dst.at(dx, dy, dof.z + l, 0) : dst.at(dx, dy, 0, dst_layer + l);
          std::memcpy(d, s, src.b.bytes);
        }
  }
};

TEST_F(TransferCopyImage, SameFormatOffsetsMipsLayers) {
  Img src = image2d(VK_FORMAT_R8G8B8A8_UNORM, 16, 16, 2, 2), dst = image2d(VK_FORMAT_R8G8B8A8_UNORM, 16, 16, 2, 3);
  auto ms = fill(src, 70), md = fill(dst, 80);
  VkImageCopy r[2] = {
      {{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 1}, {3, 2, 0}, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 2, 1}, {5, 7, 0}, {6, 5, 1}},
      {{VK_IMAGE_ASPECT_COLOR_BIT, 1, 0, 2}, {0, 1, 0}, {VK_IMAGE_ASPECT_COLOR_BIT, 1, 1, 2}, {2, 0, 0}, {4, 3, 1}}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  transition(cb, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  vkCmdCopyImage(cb, src.t.image, src.layout, dst.t.image, dst.layout, 2, r);
  submit_and_wait(cb);
  apply(md[0][0], ms[0][0], r[0].srcOffset, r[0].dstOffset, r[0].extent, 1, 2, 1, false, false);
  apply(md[0][1], ms[0][1], r[1].srcOffset, r[1].dstOffset, r[1].extent, 0, 1, 2, false, false);
  for (uint32_t mip = 0; mip < 2; ++mip)
    EXPECT_TRUE(same_level(md[0][mip], read(dst, VK_IMAGE_ASPECT_COLOR_BIT, mip))) << "mip " << mip;
}

// Size-compatible formats with vkCmdCopyImage2: R32_UINT -> R8G8B8A8_UNORM, and
// BC1 (8-byte blocks) -> R32G32_UINT -> BC1, extents in texels of the source.
TEST_F(TransferCopyImage, SizeCompatibleFormats) {
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  ASSERT_EQ(optimal_features(VK_FORMAT_BC1_RGBA_UNORM_BLOCK) & need, need);
  Img u32 = image2d(VK_FORMAT_R32_UINT, 8, 8), rgba = image2d(VK_FORMAT_R8G8B8A8_UNORM, 8, 8);
  Img bc_a = image2d(VK_FORMAT_BC1_RGBA_UNORM_BLOCK, 16, 8), bc_b = image2d(VK_FORMAT_BC1_RGBA_UNORM_BLOCK, 16, 8);
  Img rg = image2d(VK_FORMAT_R32G32_UINT, 6, 3);
  auto m32 = fill(u32, 90), mrgba = fill(rgba, 91), ma = fill(bc_a, 92), mb = fill(bc_b, 93), mrg = fill(rg, 94);
  const VkImageSubresourceLayers color{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  auto copy2 = [&](VkCommandBuffer cb, Img& s, Img& d, VkOffset3D so, VkOffset3D dof, VkExtent3D e) {
    VkImageCopy2 r{VK_STRUCTURE_TYPE_IMAGE_COPY_2, nullptr, color, so, color, dof, e};
    VkCopyImageInfo2 info{VK_STRUCTURE_TYPE_COPY_IMAGE_INFO_2, nullptr, s.t.image, s.layout, d.t.image, d.layout,
                          1, &r};
    vkCmdCopyImage2(cb, &info);
  };
  VkCommandBuffer cb = begin_commands();
  for (Img* i : {&u32, &bc_a}) transition(cb, *i, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  for (Img* i : {&rgba, &bc_b, &rg}) transition(cb, *i, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);
  copy2(cb, u32, rgba, {1, 2, 0}, {4, 0, 0}, {4, 5, 1});
  copy2(cb, bc_a, rg, {4, 4, 0}, {1, 2, 0}, {8, 4, 1});  // 2x1 blocks -> 2x1 texels
  transition(cb, rg, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  copy2(cb, rg, bc_b, {0, 1, 0}, {8, 0, 0}, {2, 2, 1});  // 2x2 texels -> 2x2 blocks (8x8 texels)
  submit_and_wait(cb);
  apply(mrgba[0][0], m32[0][0], {1, 2, 0}, {4, 0, 0}, {4, 5, 1}, 0, 0, 1, false, false);
  apply(mrg[0][0], ma[0][0], {4, 4, 0}, {1, 2, 0}, {8, 4, 1}, 0, 0, 1, false, false);
  apply(mb[0][0], mrg[0][0], {0, 1, 0}, {8, 0, 0}, {2, 2, 1}, 0, 0, 1, false, false);
  EXPECT_TRUE(same_level(mrgba[0][0], read(rgba, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
  EXPECT_TRUE(same_level(mrg[0][0], read(rg, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
  EXPECT_TRUE(same_level(mb[0][0], read(bc_b, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
}

// 3D <-> 2D array: z slices of one side are layers of the other.
TEST_F(TransferCopyImage, Image3DAnd2DArray) {
  Img vol = image(VK_IMAGE_TYPE_3D, VK_FORMAT_R32_UINT, {4, 4, 4}), arr = image2d(VK_FORMAT_R32_UINT, 4, 4, 1, 4);
  Img vol2 = image(VK_IMAGE_TYPE_3D, VK_FORMAT_R32_UINT, {4, 4, 4});
  auto mv = fill(vol, 100), ma = fill(arr, 101), mv2 = fill(vol2, 102);
  VkImageCopy to_arr{{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 1, 1}, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 2, 2},
                     {1, 0, 0}, {3, 3, 2}};
  VkImageCopy to_vol{{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 3}, {1, 0, 0}, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                     {0, 2, 1}, {3, 2, 3}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, vol, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  transition(cb, arr, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);
  transition(cb, vol2, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, true);
  vkCmdCopyImage(cb, vol.t.image, vol.layout, arr.t.image, arr.layout, 1, &to_arr);
  transition(cb, arr, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, true);
  vkCmdCopyImage(cb, arr.t.image, arr.layout, vol2.t.image, vol2.layout, 1, &to_vol);
  submit_and_wait(cb);
  apply(ma[0][0], mv[0][0], to_arr.srcOffset, to_arr.dstOffset, to_arr.extent, 0, 2, 2, true, false);
  apply(mv2[0][0], ma[0][0], to_vol.srcOffset, to_vol.dstOffset, to_vol.extent, 0, 0, 3, false, true);
  EXPECT_TRUE(same_level(ma[0][0], read(arr, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
  EXPECT_TRUE(same_level(mv2[0][0], read(vol2, VK_IMAGE_ASPECT_COLOR_BIT, 0)));
}

// Depth/stencil images copy one aspect at a time: a stencil-only region leaves
// depth alone and the other way round.
TEST_F(TransferCopyImage, DepthStencilAspects) {
  const VkFormat f = VK_FORMAT_D24_UNORM_S8_UINT;
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  ASSERT_EQ(optimal_features(f) & need, need);
  Img src = image2d(f, 8, 8, 1, 2), dst = image2d(f, 8, 8, 1, 2);
  auto ms = fill(src, 110), md = fill(dst, 111);
  VkImageCopy r[2] = {
      {{VK_IMAGE_ASPECT_STENCIL_BIT, 0, 0, 1}, {1, 2, 0}, {VK_IMAGE_ASPECT_STENCIL_BIT, 0, 1, 1}, {4, 0, 0}, {4, 5, 1}},
      {{VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 1}, {0, 0, 0}, {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1}, {2, 3, 0}, {6, 5, 1}}};
  VkCommandBuffer cb = begin_commands();
  transition(cb, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  transition(cb, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  vkCmdCopyImage(cb, src.t.image, src.layout, dst.t.image, dst.layout, 2, r);
  submit_and_wait(cb);
  apply(md[1][0], ms[1][0], r[0].srcOffset, r[0].dstOffset, r[0].extent, 0, 1, 1, false, false);
  apply(md[0][0], ms[0][0], r[1].srcOffset, r[1].dstOffset, r[1].extent, 1, 0, 1, false, false);
  Level depth = read(dst, VK_IMAGE_ASPECT_DEPTH_BIT, 0);
  for (size_t i = 3; i < depth.size(); i += 4) depth.bytes[i] = md[0][0].bytes[i] = 0;  // undefined top 8 bits
  EXPECT_TRUE(same_level(md[0][0], depth));
  EXPECT_TRUE(same_level(md[1][0], read(dst, VK_IMAGE_ASPECT_STENCIL_BIT, 0)));
}
