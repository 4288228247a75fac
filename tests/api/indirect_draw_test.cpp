// Indirect draws through the loader with the validation layer on:
// vkCmdDrawIndirectCount / DrawIndexedIndirectCount read the draw count from a
// buffer when they execute (written by an earlier command), clamp it by
// maxDrawCount and step by the stride; vkCmdDrawIndirect with several draws
// and a first instance. The pixels drawn are compared with the rectangles the
// test expects.
#include "api/graphics_util.h"

using namespace mosaic_test;

namespace {

class IndirectDraw : public GraphicsTest {
 protected:
  IndirectDraw() {
    features2_.features.multiDrawIndirect = VK_TRUE;
    features2_.features.drawIndirectFirstInstance = VK_TRUE;
    features12_.drawIndirectCount = VK_TRUE;
  }
  // Pixels inside any of `rects` are red (255), the others cleared (0).
  void expect_pixels(const std::vector<uint8_t>& red, const std::vector<PixelRect>& rects) {
    int wrong = 0;
    for (int y = 0; y < int(kSize); ++y)
      for (int x = 0; x < int(kSize); ++x) {
        bool in = false;
        for (const PixelRect& r : rects) in |= x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
        if (red[size_t(y) * kSize + size_t(x)] != (in ? 255 : 0) && wrong++ < 5)
          ADD_FAILURE() << "pixel " << x << "," << y << " should be " << (in ? "drawn" : "clear");
      }
    EXPECT_EQ(0, wrong);
  }
  const PixelRect rects_[3] = {{0, 0, 20, 10}, {30, 5, 50, 25}, {10, 40, 60, 60}};
};

TEST_F(IndirectDraw, CountComesFromTheBufferClampedByMaxDrawCount) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const uint32_t stride = 32;  // VkDrawIndirectCommand is 16 bytes; the rest is padding
  TestBuffer cmds = make_buffer(8 + 3 * stride, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  std::memset(cmds.data, 0xee, cmds.size);
  for (uint32_t i = 0; i < 3; ++i) {
    VkDrawIndirectCommand c{6, 1, add_rect_vertices(rects_[i], 0.5f), 0};
    std::memcpy(cmds.data + 8 + i * stride, &c, sizeof(c));
  }
  TestBuffer count = make_buffer(16, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  struct Case { uint32_t count, max; size_t drawn; };
  for (Case k : {Case{2, 3, 2}, Case{7, 3, 3}, Case{3, 1, 1}, Case{0, 3, 0}}) {
    SCOPED_TRACE(k.count);
    std::memset(count.data, 0, 16);
    VkCommandBuffer cb = begin_commands();
    vkCmdFillBuffer(cb, count.buffer, 4, 4, k.count);  // read when the draw executes, not when recorded
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_ACCESS_INDIRECT_COMMAND_READ_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
    prepare(cb, t);
    begin_rendering(cb, t);
    vkCmdDrawIndirectCount(cb, cmds.buffer, 8, count.buffer, 4, k.max, stride);
    vkCmdEndRendering(cb);
    submit_and_wait(cb);
    expect_pixels(read_red(t), std::vector<PixelRect>(rects_, rects_ + k.drawn));
  }
}

TEST_F(IndirectDraw, IndexedCountWithStrideAndOffsets) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  TestBuffer indices = make_buffer(12 * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  const uint32_t idx[12] = {0, 1, 2, 3, 4, 5, 5, 4, 3, 2, 1, 0};  // the second six in reverse order
  std::memcpy(indices.data, idx, sizeof(idx));
  const uint32_t stride = 28;  // VkDrawIndexedIndirectCommand is 20 bytes
  TestBuffer cmds = make_buffer(3 * stride, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  std::memset(cmds.data, 0xee, cmds.size);
  for (uint32_t i = 0; i < 3; ++i) {
    uint32_t first = add_rect_vertices(rects_[i], 0.5f);
    VkDrawIndexedIndirectCommand c{6, 1, i == 1 ? 6u : 0u, int32_t(first), 0};
    std::memcpy(cmds.data + i * stride, &c, sizeof(c));
  }
  TestBuffer count = make_buffer(4, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  for (uint32_t n : {1u, 3u}) {
    std::memcpy(count.data, &n, 4);
    VkCommandBuffer cb = begin_commands();
    prepare(cb, t);
    begin_rendering(cb, t);
    vkCmdBindIndexBuffer(cb, indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexedIndirectCount(cb, cmds.buffer, 0, count.buffer, 0, 3, stride);
    vkCmdEndRendering(cb);
    submit_and_wait(cb);
    expect_pixels(read_red(t), std::vector<PixelRect>(rects_, rects_ + n));
  }
}

TEST_F(IndirectDraw, SeveralDrawsWithAFirstInstance) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const PixelRect a{0, 0, 8, 8}, b{0, 40, 8, 48};
  TestBuffer cmds = make_buffer(2 * sizeof(VkDrawIndirectCommand), VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  // query.vert moves instance i by 16 i pixels: instances 1 and 2 of a, instance 0 of b.
  const VkDrawIndirectCommand c[2] = {{6, 2, add_rect_vertices(a, 0.5f), 1}, {6, 1, add_rect_vertices(b, 0.5f), 0}};
  std::memcpy(cmds.data, c, sizeof(c));
  VkCommandBuffer cb = begin_commands();
  prepare(cb, t);
  begin_rendering(cb, t);
  vkCmdDrawIndirect(cb, cmds.buffer, 0, 2, sizeof(VkDrawIndirectCommand));
  vkCmdEndRendering(cb);
  submit_and_wait(cb);
  expect_pixels(read_red(t), {{16, 0, 24, 8}, {32, 0, 40, 8}, b});
}

}  // namespace
