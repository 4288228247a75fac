// VK_EXT_conditional_rendering through the loader with the validation layer
// on: draws, vkCmdClearAttachments, dispatches (direct and indirect) and the
// draws of a secondary command buffer are skipped or run by the 32-bit value
// an earlier command of the same submission wrote, with and without the
// inverted flag. Pixels and invocation counts are compared with what the
// predicate says.
#include "api/graphics_util.h"

using namespace mosaic_test;

namespace {

class ConditionalRendering : public GraphicsTest {
 protected:
  ConditionalRendering() {
    device_extensions_.push_back(VK_EXT_CONDITIONAL_RENDERING_EXTENSION_NAME);
    cr_features_.conditionalRendering = VK_TRUE;
    cr_features_.inheritedConditionalRendering = VK_TRUE;
    features13_.pNext = &cr_features_;
  }
  void SetUp() override {
    GraphicsTest::SetUp();
    if (HasFatalFailure()) return;
    begin_ = reinterpret_cast<PFN_vkCmdBeginConditionalRenderingEXT>(
        vkGetDeviceProcAddr(device_, "vkCmdBeginConditionalRenderingEXT"));
    end_ = reinterpret_cast<PFN_vkCmdEndConditionalRenderingEXT>(
        vkGetDeviceProcAddr(device_, "vkCmdEndConditionalRenderingEXT"));
    ASSERT_TRUE(begin_ && end_);
    predicate_ = make_buffer(16, VK_BUFFER_USAGE_CONDITIONAL_RENDERING_BIT_EXT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  }
  // Writes the predicate on the queue (the host's value is the opposite).
  void write_predicate(VkCommandBuffer cb, uint32_t value) {
    uint32_t other = value ? 0 : 1;
    std::memcpy(predicate_.data + 8, &other, 4);
    vkCmdFillBuffer(cb, predicate_.buffer, 8, 4, value);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_ACCESS_CONDITIONAL_RENDERING_READ_BIT_EXT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_CONDITIONAL_RENDERING_BIT_EXT, 0, 1, &mb,
                         0, nullptr, 0, nullptr);
  }
  void begin_on_predicate(VkCommandBuffer cb, bool inverted) {
    VkConditionalRenderingBeginInfoEXT bi{VK_STRUCTURE_TYPE_CONDITIONAL_RENDERING_BEGIN_INFO_EXT};
    bi.buffer = predicate_.buffer;
    bi.offset = 8;
    bi.flags = inverted ? VK_CONDITIONAL_RENDERING_INVERTED_BIT_EXT : 0;
    begin_(cb, &bi);
  }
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
  struct Case {
    uint32_t value;
    bool inverted, runs;
  };
  static constexpr Case kCases[4] = {{0, false, false}, {1, false, true}, {0, true, true}, {0x100, true, false}};

  VkPhysicalDeviceConditionalRenderingFeaturesEXT cr_features_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CONDITIONAL_RENDERING_FEATURES_EXT};
  PFN_vkCmdBeginConditionalRenderingEXT begin_ = nullptr;
  PFN_vkCmdEndConditionalRenderingEXT end_ = nullptr;
  TestBuffer predicate_;
};

TEST_F(ConditionalRendering, DrawsAndClearsFollowThePredicate) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const PixelRect A{4, 4, 20, 30}, C{30, 2, 60, 12}, B{10, 40, 50, 60};
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.value * 2 + k.inverted);
    VkCommandBuffer cb = begin_commands();
    write_predicate(cb, k.value);
    prepare(cb, t);
    begin_rendering(cb, t);
    begin_on_predicate(cb, k.inverted);
    draw_rect(cb, A, 0.5f);
    VkClearAttachment ca{VK_IMAGE_ASPECT_COLOR_BIT, 0, {}};
    ca.clearValue.color = {{1.0f, 0.0f, 0.0f, 1.0f}};
    VkClearRect cr{{{C.x0, C.y0}, {uint32_t(C.x1 - C.x0), uint32_t(C.y1 - C.y0)}}, 0, 1};
    vkCmdClearAttachments(cb, 1, &ca, 1, &cr);
    end_(cb);
    draw_rect(cb, B, 0.5f);  // after the conditional block: always drawn
    vkCmdEndRendering(cb);
    submit_and_wait(cb);
    std::vector<PixelRect> want = {B};
    if (k.runs) want.insert(want.end(), {A, C});
    expect_pixels(read_red(t), want);
  }
}

TEST_F(ConditionalRendering, DispatchesFollowThePredicate) {
  make_counter_pipeline();
  TestBuffer ind = make_buffer(12, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  const VkDispatchIndirectCommand groups{2, 1, 3};
  std::memcpy(ind.data, &groups, sizeof(groups));
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.value * 2 + k.inverted);
    std::memset(counter_.data, 0, 4);
    VkCommandBuffer cb = begin_commands();
    write_predicate(cb, k.value);
    bind_counter(cb);
    begin_on_predicate(cb, k.inverted);
    vkCmdDispatch(cb, 5, 1, 1);
    vkCmdDispatchIndirect(cb, ind.buffer, 0);
    end_(cb);
    vkCmdDispatch(cb, 1, 1, 1);  // outside: always runs
    submit_and_wait(cb);
    EXPECT_EQ((k.runs ? 5u + 6u : 0u) * 8 + 8, counter_value());
  }
}

TEST_F(ConditionalRendering, SecondaryCommandBuffersInheritIt) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const PixelRect A{8, 8, 40, 24};
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;
  VkCommandBufferInheritanceConditionalRenderingInfoEXT ici{
      VK_STRUCTURE_TYPE_COMMAND_BUFFER_INHERITANCE_CONDITIONAL_RENDERING_INFO_EXT};
  ici.conditionalRenderingEnable = VK_TRUE;
  VkCommandBufferInheritanceRenderingInfo iri{VK_STRUCTURE_TYPE_COMMAND_BUFFER_INHERITANCE_RENDERING_INFO, &ici};
  iri.colorAttachmentCount = 1;
  iri.pColorAttachmentFormats = &color_format;
  iri.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
  iri.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkCommandBufferInheritanceInfo ii{VK_STRUCTURE_TYPE_COMMAND_BUFFER_INHERITANCE_INFO, &iri};
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, pool_,
                                  VK_COMMAND_BUFFER_LEVEL_SECONDARY, 1};
  VkCommandBuffer sec;
  VK_CHECK(vkAllocateCommandBuffers(device_, &cai, &sec));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO, nullptr,
                              VK_COMMAND_BUFFER_USAGE_RENDER_PASS_CONTINUE_BIT, &ii};
  VK_CHECK(vkBeginCommandBuffer(sec, &bi));
  vkCmdBindPipeline(sec, VK_PIPELINE_BIND_POINT_GRAPHICS, t.pipeline);
  VkViewport v{0, 0, float(kSize), float(kSize), 0, 1};
  VkRect2D s{{0, 0}, {kSize, kSize}};
  vkCmdSetViewport(sec, 0, 1, &v);
  vkCmdSetScissor(sec, 0, 1, &s);
  set_depth(sec, false, false);
  bind_vertices(sec);
  draw_rect(sec, A, 0.5f);
  VK_CHECK(vkEndCommandBuffer(sec));
  for (bool runs : {false, true}) {
    VkCommandBuffer cb = begin_commands();
    write_predicate(cb, runs ? 1 : 0);
    prepare(cb, t);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = t.color_view;
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingAttachmentInfo da = ca;
    da.imageView = t.depth_view;
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    da.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.flags = VK_RENDERING_CONTENTS_SECONDARY_COMMAND_BUFFERS_BIT;
    ri.renderArea = {{0, 0}, {kSize, kSize}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    ri.pDepthAttachment = &da;
    vkCmdBeginRendering(cb, &ri);
    begin_on_predicate(cb, false);
    vkCmdExecuteCommands(cb, 1, &sec);
    end_(cb);
    vkCmdEndRendering(cb);
    submit_and_wait(cb);
    expect_pixels(read_red(t), runs ? std::vector<PixelRect>{A} : std::vector<PixelRect>{});
  }
  vkFreeCommandBuffers(device_, pool_, 1, &sec);
}

}  // namespace
