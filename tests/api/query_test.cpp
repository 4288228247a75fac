// Queries through the loader with the validation layer on: occlusion counts
// against the samples of pixel-grid rectangles computed here (1 and 4
// samples, depth-tested, hierarchical-depth rejection, several draws, several
// passes, secondaries), pipeline statistics of a known draw and dispatch,
// timestamps against the host's monotonic clock, every result flag with
// strides, copies into buffers, and resets on the host and in command buffers.
#include <chrono>

#include "api/graphics_util.h"

using namespace mosaic_test;

namespace {

uint64_t host_ns() {
  return uint64_t(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
}

class Query : public GraphicsTest {
 protected:
  Query() {
    features2_.features.occlusionQueryPrecise = VK_TRUE;
    features2_.features.pipelineStatisticsQuery = VK_TRUE;
    features2_.features.inheritedQueries = VK_TRUE;
    features12_.hostQueryReset = VK_TRUE;
  }
  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkQueryPool p : pools_) vkDestroyQueryPool(device_, p, nullptr);
    }
    GraphicsTest::TearDown();
  }
  VkQueryPool make_pool(VkQueryType type, uint32_t count, VkQueryPipelineStatisticFlags stats = 0) {
    VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    ci.queryType = type;
    ci.queryCount = count;
    ci.pipelineStatistics = stats;
    VkQueryPool p = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateQueryPool(device_, &ci, nullptr, &p));
    pools_.push_back(p);
    vkResetQueryPool(device_, p, 0, count);
    return p;
  }
  std::vector<uint64_t> results64(VkQueryPool p, uint32_t first, uint32_t count, uint32_t per_query = 1) {
    std::vector<uint64_t> r(size_t(count) * per_query, ~0ull);
    EXPECT_EQ(VK_SUCCESS, vkGetQueryPoolResults(device_, p, first, count, r.size() * 8, r.data(), per_query * 8,
                                                VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    return r;
  }
  std::vector<VkQueryPool> pools_;
};

TEST_F(Query, OcclusionCountsEverySampleThatPasses) {
  for (VkSampleCountFlagBits samples : {VK_SAMPLE_COUNT_1_BIT, VK_SAMPLE_COUNT_4_BIT}) {
    SCOPED_TRACE(samples);
    const int S = int(samples);
    Target& t = make_target(samples);
    VkQueryPool pool = make_pool(VK_QUERY_TYPE_OCCLUSION, 7);
    const PixelRect A{8, 8, 40, 40}, O{0, 0, 32, 64}, B{16, 4, 56, 60}, C{4, 4, 28, 60};
    const PixelRect D1{40, 0, 64, 16}, D2{0, 40, 20, 64}, E{50, 50, 60, 57}, F{1, 2, 30, 9}, G{20, 30, 63, 47};
    const PixelRect H{24, 20, 44, 50};
    VkCommandBuffer cb = begin_commands();
    prepare(cb, t);
    begin_rendering(cb, t);
    vkCmdBeginQuery(cb, pool, 0, VK_QUERY_CONTROL_PRECISE_BIT);  // no depth test: every sample
    draw_rect(cb, A, 0.5f);
    vkCmdEndQuery(cb, pool, 0);
    set_depth(cb, true, true);
    draw_rect(cb, O, 0.5f);  // the occluder, outside any query
    vkCmdBeginQuery(cb, pool, 1, VK_QUERY_CONTROL_PRECISE_BIT);  // behind O where they overlap
    draw_rect(cb, B, 0.7f);
    vkCmdEndQuery(cb, pool, 1);
    vkCmdBeginQuery(cb, pool, 2, VK_QUERY_CONTROL_PRECISE_BIT);  // wholly behind O (and B)
    draw_rect(cb, C, 0.9f);
    vkCmdEndQuery(cb, pool, 2);
    vkCmdBeginQuery(cb, pool, 3, VK_QUERY_CONTROL_PRECISE_BIT);  // two draws, both in front
    draw_rect(cb, D1, 0.2f);
    draw_rect(cb, D2, 0.3f);
    vkCmdEndQuery(cb, pool, 3);
    vkCmdBeginQuery(cb, pool, 4, 0);  // imprecise
    draw_rect(cb, E, 0.1f);
    vkCmdEndQuery(cb, pool, 4);
    // No colour written, so no fragment shader runs: the depth test alone
    // decides; H passes only where it is in front of O (0.5) and B (0.7).
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, t.depth_only);
    vkCmdBeginQuery(cb, pool, 6, VK_QUERY_CONTROL_PRECISE_BIT);
    draw_rect(cb, H, 0.6f);
    vkCmdEndQuery(cb, pool, 6);
    vkCmdEndRendering(cb);
    // A query over two render pass instances.
    vkCmdBeginQuery(cb, pool, 5, VK_QUERY_CONTROL_PRECISE_BIT);
    for (const PixelRect& r : {F, G}) {
      begin_rendering(cb, t, true);
      draw_rect(cb, r, 0.0f);  // depth test off (begin_rendering's default)
      vkCmdEndRendering(cb);
    }
    vkCmdEndQuery(cb, pool, 5);
    submit_and_wait(cb);
    std::vector<uint64_t> r = results64(pool, 0, 7);
    EXPECT_EQ(uint64_t(A.area() * S), r[0]);
    EXPECT_EQ(uint64_t((B.area() - overlap_area(B, O)) * S), r[1]);
    EXPECT_EQ(0u, r[2]);
    EXPECT_EQ(uint64_t((D1.area() + D2.area()) * S), r[3]);
    EXPECT_GT(r[4], 0u);
    EXPECT_EQ(uint64_t((F.area() + G.area()) * S), r[5]);
    // Where H is not behind O: B (0.7) or cleared depth (1), except the parts
    // of D1/D2 (0.2/0.3) and E (0.1) in front; none of those overlap H.
    EXPECT_EQ(0, overlap_area(H, D1) + overlap_area(H, D2) + overlap_area(H, E));
    EXPECT_EQ(uint64_t((H.area() - overlap_area(H, O)) * S), r[6]);
  }
}

TEST_F(Query, OcclusionAcrossSubpasses) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  VkAttachmentDescription att{0, VK_FORMAT_R8G8B8A8_UNORM, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                              VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                              VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
                              VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, 1, &ref};
  VkSubpassDescription subs[2] = {sub, sub};
  VkSubpassDependency dep{0, 1, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                          VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                          VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, 0};
  VkRenderPassCreateInfo rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, nullptr, 0, 1, &att, 2, subs, 1, &dep};
  VkRenderPass rp;
  VK_CHECK(vkCreateRenderPass(device_, &rpci, nullptr, &rp));
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, rp, 1, &t.color_view, kSize, kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fci, nullptr, &fb));
  VkPipeline p0 = make_pipeline(VK_SAMPLE_COUNT_1_BIT, 0xf, rp, 0), p1 = make_pipeline(VK_SAMPLE_COUNT_1_BIT, 0xf, rp, 1);
  VkQueryPool pool = make_pool(VK_QUERY_TYPE_OCCLUSION, 1);
  const PixelRect A{0, 0, 30, 20}, B{10, 10, 60, 50};
  VkCommandBuffer cb = begin_commands();
  vkCmdBeginQuery(cb, pool, 0, VK_QUERY_CONTROL_PRECISE_BIT);  // over both subpasses
  VkClearValue clear{};
  VkRenderPassBeginInfo rbi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, rp, fb, {{0, 0}, {kSize, kSize}}, 1, &clear};
  vkCmdBeginRenderPass(cb, &rbi, VK_SUBPASS_CONTENTS_INLINE);
  VkViewport v{0, 0, float(kSize), float(kSize), 0, 1};
  VkRect2D sc{{0, 0}, {kSize, kSize}};
  for (int i = 0; i < 2; ++i) {
    if (i) vkCmdNextSubpass(cb, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, i ? p1 : p0);
    vkCmdSetViewport(cb, 0, 1, &v);
    vkCmdSetScissor(cb, 0, 1, &sc);
    set_depth(cb, false, false);
    bind_vertices(cb);
    draw_rect(cb, i ? B : A, 0.5f);
  }
  vkCmdEndRenderPass(cb);
  vkCmdEndQuery(cb, pool, 0);
  submit_and_wait(cb);
  EXPECT_EQ(uint64_t(A.area() + B.area()), results64(pool, 0, 1)[0]);
  vkDestroyPipeline(device_, p0, nullptr);
  vkDestroyPipeline(device_, p1, nullptr);
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, rp, nullptr);
}

TEST_F(Query, OcclusionThroughSecondaryCommandBuffers) {
  Target& t = make_target(VK_SAMPLE_COUNT_4_BIT);
  VkQueryPool pool = make_pool(VK_QUERY_TYPE_OCCLUSION, 1);
  const PixelRect A{3, 5, 29, 31}, B{33, 1, 61, 13};
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;
  VkCommandBufferInheritanceRenderingInfo iri{VK_STRUCTURE_TYPE_COMMAND_BUFFER_INHERITANCE_RENDERING_INFO};
  iri.colorAttachmentCount = 1;
  iri.pColorAttachmentFormats = &color_format;
  iri.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
  iri.rasterizationSamples = VK_SAMPLE_COUNT_4_BIT;
  VkCommandBufferInheritanceInfo ii{VK_STRUCTURE_TYPE_COMMAND_BUFFER_INHERITANCE_INFO, &iri};
  ii.occlusionQueryEnable = VK_TRUE;
  ii.queryFlags = VK_QUERY_CONTROL_PRECISE_BIT;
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
  draw_rect(sec, B, 0.5f);
  VK_CHECK(vkEndCommandBuffer(sec));

  VkCommandBuffer cb = begin_commands();
  prepare(cb, t);
  vkCmdBeginQuery(cb, pool, 0, VK_QUERY_CONTROL_PRECISE_BIT);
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
  vkCmdExecuteCommands(cb, 1, &sec);
  vkCmdEndRendering(cb);
  vkCmdEndQuery(cb, pool, 0);
  submit_and_wait(cb);
  EXPECT_EQ(uint64_t((A.area() + B.area()) * 4), results64(pool, 0, 1)[0]);
  vkFreeCommandBuffers(device_, pool_, 1, &sec);
}

TEST_F(Query, PipelineStatisticsOfADrawAndADispatch) {
  // One sample: each covered pixel centre belongs to exactly one of the two
  // triangles (with 4 samples, pixels on the diagonal get a fragment from each).
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const VkQueryPipelineStatisticFlags all = (1u << 11) - 1;  // the eleven Vulkan 1.3 counters, in bit order
  VkQueryPool pool = make_pool(VK_QUERY_TYPE_PIPELINE_STATISTICS, 2, all);

  make_counter_pipeline();
  const PixelRect R{8, 8, 24, 40};
  VkCommandBuffer cb = begin_commands();
  prepare(cb, t);
  begin_rendering(cb, t);
  vkCmdBeginQuery(cb, pool, 0, 0);  // the draw, inside its pass
  draw_rect(cb, R, 0.5f);
  vkCmdEndQuery(cb, pool, 0);
  vkCmdEndRendering(cb);
  vkCmdBeginQuery(cb, pool, 1, 0);  // the draw again and the dispatch, across a pass
  begin_rendering(cb, t);
  draw_rect(cb, R, 0.5f);
  vkCmdEndRendering(cb);
  bind_counter(cb);
  vkCmdDispatch(cb, 3, 2, 1);
  vkCmdEndQuery(cb, pool, 1);
  submit_and_wait(cb);
  std::vector<uint64_t> r = results64(pool, 0, 2, 11);
  const uint64_t invocations = 3 * 2 * 1 * (4 * 2);
  EXPECT_EQ(invocations, counter_value());  // the dispatch really ran that many
  // Input assembly 6 vertices, 2 triangles; 6 distinct vertices shaded; both
  // triangles reach clipping and leave it whole; one fragment shader
  // invocation per covered pixel; no geometry or tessellation stages.
  const uint64_t draw[11] = {6, 2, 6, 0, 0, 2, 2, uint64_t(R.area()), 0, 0, 0};
  for (int i = 0; i < 11; ++i) {
    EXPECT_EQ(draw[i], r[i]) << "statistic bit " << i;
    EXPECT_EQ(i == 10 ? invocations : draw[i], r[11 + i]) << "statistic bit " << i;
  }
}

TEST_F(Query, TimestampsFollowTheHostClock) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  EXPECT_EQ(1.0f, props.limits.timestampPeriod);  // nanoseconds, as host_ns()
  EXPECT_TRUE(props.limits.timestampComputeAndGraphics);
  uint32_t n = 1;
  VkQueueFamilyProperties qf;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, &qf);
  EXPECT_EQ(64u, qf.timestampValidBits);

  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  VkQueryPool pool = make_pool(VK_QUERY_TYPE_TIMESTAMP, 4);
  uint64_t before = host_ns();
  VkCommandBuffer cb = begin_commands();
  vkCmdResetQueryPool(cb, pool, 0, 4);
  vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool, 0);
  prepare(cb, t);
  begin_rendering(cb, t);
  for (int i = 0; i < 20; ++i) draw_rect(cb, PixelRect{0, 0, 64, 64}, 0.5f);
  vkCmdWriteTimestamp2(cb, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT, pool, 1);  // inside the pass
  vkCmdEndRendering(cb);
  vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool, 2);
  vkCmdWriteTimestamp2(cb, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool, 3);
  submit_and_wait(cb);
  uint64_t after = host_ns();
  std::vector<uint64_t> r = results64(pool, 0, 4);
  EXPECT_LE(before, r[0]);
  EXPECT_LE(r[0], r[1]);
  EXPECT_LE(r[1], r[2]);
  EXPECT_LE(r[2], r[3]);
  EXPECT_LE(r[3], after);
  EXPECT_LT(r[0], r[2]);  // twenty full-screen draws take some time
}

TEST_F(Query, ResultFlagsAndStrides) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  VkQueryPool pool = make_pool(VK_QUERY_TYPE_OCCLUSION, 4);
  const PixelRect A{0, 0, 10, 7};
  VkCommandBuffer cb = begin_commands();
  prepare(cb, t);
  begin_rendering(cb, t);
  vkCmdBeginQuery(cb, pool, 0, VK_QUERY_CONTROL_PRECISE_BIT);
  draw_rect(cb, A, 0.5f);
  vkCmdEndQuery(cb, pool, 0);
  vkCmdBeginQuery(cb, pool, 1, VK_QUERY_CONTROL_PRECISE_BIT);  // no draws: zero
  vkCmdEndQuery(cb, pool, 1);
  vkCmdEndRendering(cb);
  submit_and_wait(cb);  // queries 2 and 3 stay unavailable
  const uint64_t a = uint64_t(A.area());
  const uint64_t kS = 0x5a5a5a5a5a5a5a5aull;
  const uint32_t kS32 = 0x5a5a5a5a;
  {  // 64-bit, no availability: unavailable ones are left alone
    std::vector<uint64_t> d(4, kS);
    EXPECT_EQ(VK_NOT_READY, vkGetQueryPoolResults(device_, pool, 0, 4, 32, d.data(), 8, VK_QUERY_RESULT_64_BIT));
    EXPECT_EQ(a, d[0]);
    EXPECT_EQ(0u, d[1]);
    EXPECT_EQ(kS, d[2]);
    EXPECT_EQ(kS, d[3]);
  }
  {  // 32-bit with availability, stride 12: the third word of each is never written
    std::vector<uint32_t> d(12, kS32);
    EXPECT_EQ(VK_NOT_READY, vkGetQueryPoolResults(device_, pool, 0, 4, 48, d.data(), 12,
                                                  VK_QUERY_RESULT_WITH_AVAILABILITY_BIT));
    const uint32_t want[12] = {uint32_t(a), 1, kS32, 0, 1, kS32, kS32, 0, kS32, kS32, 0, kS32};
    for (int i = 0; i < 12; ++i) EXPECT_EQ(want[i], d[i]) << i;
  }
  {  // partial: unavailable ones write a value between zero and the final one
    std::vector<uint64_t> d(12, kS);
    EXPECT_EQ(VK_NOT_READY,
              vkGetQueryPoolResults(device_, pool, 0, 4, 96, d.data(), 24,
                                    VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_PARTIAL_BIT |
                                        VK_QUERY_RESULT_WITH_AVAILABILITY_BIT));
    const uint64_t want[12] = {a, 1, kS, 0, 1, kS, 0, 0, kS, 0, 0, kS};
    for (int i = 0; i < 12; ++i) EXPECT_EQ(want[i], d[i]) << i;
  }
  {  // wait on the available ones, 32-bit, stride 0 for a single query
    uint32_t d[2] = {kS32, kS32};
    EXPECT_EQ(VK_SUCCESS, vkGetQueryPoolResults(device_, pool, 0, 1, 4, d, 0, VK_QUERY_RESULT_WAIT_BIT));
    EXPECT_EQ(uint32_t(a), d[0]);
    EXPECT_EQ(kS32, d[1]);
    EXPECT_EQ(VK_SUCCESS, vkGetQueryPoolResults(device_, pool, 0, 2, 8, d, 4, VK_QUERY_RESULT_WAIT_BIT));
    EXPECT_EQ(uint32_t(a), d[0]);
    EXPECT_EQ(0u, d[1]);
  }
  {  // a host reset makes the query unavailable again
    vkResetQueryPool(device_, pool, 0, 1);
    uint64_t d[2] = {kS, kS};
    EXPECT_EQ(VK_NOT_READY, vkGetQueryPoolResults(device_, pool, 0, 1, 16, d, 16,
                                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT));
    EXPECT_EQ(kS, d[0]);
    EXPECT_EQ(0u, d[1]);
  }
}

TEST_F(Query, CopyResultsIntoABuffer) {
  Target& t = make_target(VK_SAMPLE_COUNT_4_BIT);
  VkQueryPool pool = make_pool(VK_QUERY_TYPE_OCCLUSION, 3);
  TestBuffer out = make_buffer(512, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  std::memset(out.data, 0x5a, 512);
  const PixelRect A{2, 2, 12, 9}, B{20, 20, 64, 64};
  VkCommandBuffer cb = begin_commands();
  vkCmdResetQueryPool(cb, pool, 0, 3);
  prepare(cb, t);
  begin_rendering(cb, t);
  vkCmdBeginQuery(cb, pool, 0, VK_QUERY_CONTROL_PRECISE_BIT);
  draw_rect(cb, A, 0.5f);
  vkCmdEndQuery(cb, pool, 0);
  vkCmdBeginQuery(cb, pool, 1, VK_QUERY_CONTROL_PRECISE_BIT);
  draw_rect(cb, B, 0.5f);
  draw_rect(cb, A, 0.5f);
  vkCmdEndQuery(cb, pool, 1);
  vkCmdEndRendering(cb);
  // 64-bit with availability at offset 8, stride 24; query 2 is still unavailable.
  vkCmdCopyQueryPoolResults(cb, pool, 0, 3, out.buffer, 8, 24,
                            VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT);
  // 32-bit, packed, waiting, at offset 200.
  vkCmdCopyQueryPoolResults(cb, pool, 0, 2, out.buffer, 200, 4, VK_QUERY_RESULT_WAIT_BIT);
  // After a reset in the command buffer: unavailable, value left alone.
  vkCmdResetQueryPool(cb, pool, 0, 1);
  vkCmdCopyQueryPoolResults(cb, pool, 0, 1, out.buffer, 300, 8, VK_QUERY_RESULT_WITH_AVAILABILITY_BIT);
  submit_and_wait(cb);
  auto u64 = [&](size_t off) { uint64_t v; std::memcpy(&v, out.data + off, 8); return v; };
  auto u32 = [&](size_t off) { uint32_t v; std::memcpy(&v, out.data + off, 4); return v; };
  const uint64_t a = A.area() * 4, b = (B.area() + A.area()) * 4, kS = 0x5a5a5a5a5a5a5a5aull;
  EXPECT_EQ(kS, u64(0));
  EXPECT_EQ(a, u64(8));
  EXPECT_EQ(1u, u64(16));
  EXPECT_EQ(kS, u64(24));
  EXPECT_EQ(b, u64(32));
  EXPECT_EQ(1u, u64(40));
  EXPECT_EQ(kS, u64(48));
  EXPECT_EQ(kS, u64(56));  // query 2: no value without PARTIAL
  EXPECT_EQ(0u, u64(64));  // ... and unavailable
  EXPECT_EQ(kS, u64(72));
  EXPECT_EQ(uint32_t(a), u32(200));
  EXPECT_EQ(uint32_t(b), u32(204));
  EXPECT_EQ(0x5a5a5a5au, u32(208));
  EXPECT_EQ(0x5a5a5a5au, u32(300));
  EXPECT_EQ(0u, u32(304));
}

}  // namespace
