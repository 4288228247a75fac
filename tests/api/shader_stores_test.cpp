// Stores and atomics from the vertex and fragment stages
// (vertexPipelineStoresAndAtomics, fragmentStoresAndAtomics) on the 64x64
// target of graphics_util.h. The fragment stage counts its invocations per
// pixel with atomics (shaders/store_count*.frag); the test computes the
// coverage itself: rectangles on the pixel grid and a triangle whose edges
// are evaluated exactly at the pixel centres (helper lanes of its partly
// covered quads must not count), demoted lanes, early fragment tests (a
// fragment failing depth never runs) against late tests (every covered
// fragment runs), imageStore at gl_FragCoord. The vertex stage counts its
// invocations per vertex index of an indexed draw (the spec lets the
// post-transform cache shade a vertex once or once per use, so each count is
// within [1, uses]) and stores its positions.
#include <cstring>

#include "api/graphics_util.h"

using mosaic_test::GraphicsTest;
using mosaic_test::load_spirv;
using mosaic_test::PixelRect;
using mosaic_test::TestBuffer;
using mosaic_test::TestImage;

namespace {

constexpr uint32_t kPixels = 64 * 64;
constexpr uint32_t kVertexCounts = 16384, kVertexPositions = 16448, kWords = 16448 + 4 * 64;

struct Push {
  uint32_t bucket = 0, demote_mod = 0, store_image = 0;
};

class ShaderStores : public GraphicsTest {
 protected:
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkShaderModule query_vs_ = VK_NULL_HANDLE, early_fs_ = VK_NULL_HANDLE;
  TestBuffer counts_;
  TestImage image_;
  VkImageView image_view_ = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines_;

  ShaderStores() {
    features2_.features.fragmentStoresAndAtomics = VK_TRUE;
    features2_.features.vertexPipelineStoresAndAtomics = VK_TRUE;
    features13_.shaderDemoteToHelperInvocation = VK_TRUE;
  }

  VkShaderModule module(const char* name) {
    std::vector<uint32_t> code = load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &m));
    return m;
  }

  void SetUp() override {
    GraphicsTest::SetUp();
    if (HasFatalFailure()) return;
    VkPhysicalDeviceFeatures f;
    vkGetPhysicalDeviceFeatures(physical_, &f);
    ASSERT_TRUE(f.fragmentStoresAndAtomics);
    ASSERT_TRUE(f.vertexPipelineStoresAndAtomics);
    // The fixture's fragment stage and layout give way to the counting ones.
    vkDestroyShaderModule(device_, fs_, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    fs_ = module("store_count.frag");
    early_fs_ = module("store_count_early.frag");
    query_vs_ = vs_;
    VkDescriptorSetLayoutBinding b[2] = {
        {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 2, b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl_));
    VkPushConstantRange pcr{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(Push)};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_, 1, &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1}};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 2, sizes};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &pool_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_, 1, &dsl_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set_));
    counts_ = make_buffer(kWords * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    std::memset(counts_.data, 0, kWords * 4);
    image_ = make_image_2d(VK_FORMAT_R32_UINT, kSize, kSize,
                           VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = image_.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = VK_FORMAT_R32_UINT;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &vci, nullptr, &image_view_));
    VkDescriptorBufferInfo dbi{counts_.buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorImageInfo dii{VK_NULL_HANDLE, image_view_, VK_IMAGE_LAYOUT_GENERAL};
    VkWriteDescriptorSet w[2] = {
        {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr,
         &dbi},
        {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 1, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &dii}};
    vkUpdateDescriptorSets(device_, 2, w, 0, nullptr);
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      vkDestroyImageView(device_, image_view_, nullptr);
      vkDestroyDescriptorPool(device_, pool_, nullptr);
      vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
      vkDestroyShaderModule(device_, early_fs_, nullptr);
      if (query_vs_ != vs_) vkDestroyShaderModule(device_, query_vs_, nullptr);
    }
    GraphicsTest::TearDown();
  }

  // Begins rendering into a fresh target with the counting pipeline and its set bound;
  // the storage image is cleared to 0 first and left in GENERAL.
  void begin(VkCommandBuffer cb, Target& t) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b.newLayout = VK_IMAGE_LAYOUT_GENERAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image_.image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
    VkClearColorValue zero{};
    vkCmdClearColorImage(cb, image_.image, VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &b.subresourceRange);
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_GENERAL;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
    prepare(cb, t);
    begin_rendering(cb, t);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set_, 0, nullptr);
  }
  void push(VkCommandBuffer cb, const Push& p) {
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(p), &p);
  }
  uint32_t count(uint32_t bucket, uint32_t x, uint32_t y) const {
    uint32_t v;
    std::memcpy(&v, counts_.data + (size_t(bucket) * kPixels + y * kSize + x) * 4, 4);
    return v;
  }
  uint32_t word(uint32_t i) const {
    uint32_t v;
    std::memcpy(&v, counts_.data + size_t(i) * 4, 4);
    return v;
  }

  // A triangle with vertices in pixels, each a multiple of 1/256 (exact in
  // NDC and after snapping), appended to the vertex buffer; the first vertex index.
  uint32_t add_triangle(const double (&v)[3][2], float z) {
    uint32_t first = vertex_count_;
    for (int i = 0; i < 3; ++i) {
      const float p[4] = {float(v[i][0] / 32.0 - 1.0), float(v[i][1] / 32.0 - 1.0), z, 1.0f};
      std::memcpy(vertices_.data + size_t(vertex_count_++) * 16, p, 16);
    }
    return first;
  }
};

// Whether the pixel centre (x, y) is inside the triangle; the edges are
// evaluated exactly (in 1/256 pixel units) and a centre on an edge fails the
// test, so the triangle is chosen to have none.
bool inside_triangle(const double (&v)[3][2], int x, int y) {
  int64_t px = int64_t(x) * 256 + 128, py = int64_t(y) * 256 + 128;
  int64_t vx[3], vy[3];
  for (int i = 0; i < 3; ++i) vx[i] = int64_t(v[i][0] * 256), vy[i] = int64_t(v[i][1] * 256);
  int pos = 0, neg = 0;
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3;
    int64_t e = (vx[j] - vx[i]) * (py - vy[i]) - (vy[j] - vy[i]) * (px - vx[i]);
    EXPECT_NE(e, 0) << "pixel centre " << x << "," << y << " on an edge";
    pos += e > 0;
    neg += e < 0;
  }
  return pos == 3 || neg == 3;
}

bool in(const PixelRect& r, int x, int y) { return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1; }

const double kTri[3][2] = {{1 + 3 / 256.0, 2 + 5 / 256.0}, {61 + 7 / 256.0, 9 + 1 / 256.0},
                           {8 + 11 / 256.0, 58 + 9 / 256.0}};

}  // namespace

// Two overlapping rectangles and a triangle: each pixel counts the primitives
// covering its centre, nothing else (no helper lane of a partly covered quad);
// the storage image holds y * 64 + x + 1 exactly where something was drawn.
TEST_F(ShaderStores, FragmentAtomicsCountCoverageAndImageStore) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const PixelRect a{4, 4, 40, 30}, b{20, 10, 60, 50};
  VkCommandBuffer cb = begin_commands();
  begin(cb, t);
  Push p;
  p.store_image = 1;
  push(cb, p);
  draw_rect(cb, a, 0.5f);
  draw_rect(cb, b, 0.5f);
  vkCmdDraw(cb, 3, 1, add_triangle(kTri, 0.5f), 0);
  vkCmdEndRendering(cb);
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT};
  vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0, nullptr,
                       0, nullptr);
  TestBuffer img = make_buffer(kPixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {kSize, kSize, 1};
  vkCmdCopyImageToBuffer(cb, image_.image, VK_IMAGE_LAYOUT_GENERAL, img.buffer, 1, &region);
  submit_and_wait(cb);
  uint32_t total = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      uint32_t want = uint32_t(in(a, x, y)) + uint32_t(in(b, x, y)) + uint32_t(inside_triangle(kTri, x, y));
      ASSERT_EQ(count(0, x, y), want) << "pixel " << x << "," << y;
      uint32_t stored;
      std::memcpy(&stored, img.data + (size_t(y) * kSize + x) * 4, 4);
      ASSERT_EQ(stored, want ? uint32_t(y * 64 + x + 1) : 0u) << "pixel " << x << "," << y;
      total += want;
    }
  EXPECT_GT(total, 2000u);
}

// Demoted lanes ((x + y) % 3 == 0) write nothing; the others still count.
TEST_F(ShaderStores, DemotedLanesDoNotWrite) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  VkCommandBuffer cb = begin_commands();
  begin(cb, t);
  Push p;
  p.demote_mod = 3;
  push(cb, p);
  vkCmdDraw(cb, 3, 1, add_triangle(kTri, 0.5f), 0);
  vkCmdEndRendering(cb);
  submit_and_wait(cb);
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x)
      ASSERT_EQ(count(0, x, y), uint32_t(inside_triangle(kTri, x, y) && (x + y) % 3 != 0)) << x << "," << y;
}

// An occluder at depth 0.25 (counted in bucket 0), then a full-target
// rectangle at 0.5 with depth test LESS: with early fragment tests (bucket 1)
// the occluded fragments never run; without (bucket 2) every covered fragment
// runs before its late depth test discards it. Each draw has its own push
// constants (bucket), although all three are shaded when the pass ends.
TEST_F(ShaderStores, EarlyFragmentTestsSkipSideEffects) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  std::swap(fs_, early_fs_);
  VkPipeline early = make_pipeline(VK_SAMPLE_COUNT_1_BIT, 0xf);
  std::swap(fs_, early_fs_);
  pipelines_.push_back(early);
  const PixelRect occluder{16, 16, 48, 40}, all{0, 0, int(kSize), int(kSize)};
  VkCommandBuffer cb = begin_commands();
  begin(cb, t);
  set_depth(cb, true, true, VK_COMPARE_OP_LESS);
  Push p;
  push(cb, p);
  draw_rect(cb, occluder, 0.25f);
  p.bucket = 1;
  push(cb, p);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, early);
  draw_rect(cb, all, 0.5f);
  p.bucket = 2;
  push(cb, p);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, t.pipeline);
  draw_rect(cb, all, 0.5f);
  vkCmdEndRendering(cb);
  submit_and_wait(cb);
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      ASSERT_EQ(count(0, x, y), uint32_t(in(occluder, x, y))) << x << "," << y;
      ASSERT_EQ(count(1, x, y), uint32_t(!in(occluder, x, y))) << x << "," << y;
      ASSERT_EQ(count(2, x, y), 1u) << x << "," << y;
    }
}

// An indexed draw of 4 vertices used 3, 3, 2 and 1 times (and two more the
// index buffer never names): each vertex shades at least once and at most
// once per use, and stores its position.
TEST_F(ShaderStores, VertexAtomicsAndStores) {
  vs_ = module("store_vertex.vert");
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  const float pos[6][4] = {{-0.5f, -0.5f, 0.5f, 1}, {0.5f, -0.5f, 0.5f, 1}, {-0.5f, 0.5f, 0.5f, 1},
                           {0.5f, 0.5f, 0.5f, 1},   {0.9f, 0.9f, 0.5f, 1},  {-0.9f, 0.9f, 0.5f, 1}};
  std::memcpy(vertices_.data, pos, sizeof(pos));
  vertex_count_ = 6;
  const uint32_t indices[9] = {0, 1, 2, 2, 1, 3, 0, 0, 1};
  const uint32_t uses[6] = {3, 3, 2, 1, 0, 0};
  TestBuffer ib = make_buffer(sizeof(indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  std::memcpy(ib.data, indices, sizeof(indices));
  VkCommandBuffer cb = begin_commands();
  begin(cb, t);
  Push p;
  p.bucket = 3;
  push(cb, p);
  vkCmdBindIndexBuffer(cb, ib.buffer, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cb, 9, 1, 0, 0, 0);
  vkCmdEndRendering(cb);
  submit_and_wait(cb);
  for (uint32_t v = 0; v < 6; ++v) {
    uint32_t n = word(kVertexCounts + v);
    if (uses[v] == 0) {
      EXPECT_EQ(n, 0u) << "vertex " << v;
      continue;
    }
    EXPECT_GE(n, 1u) << "vertex " << v;
    EXPECT_LE(n, uses[v]) << "vertex " << v;
    for (int c = 0; c < 4; ++c) {
      uint32_t bits;
      std::memcpy(&bits, &pos[v][c], 4);
      EXPECT_EQ(word(kVertexPositions + 4 * v + c), bits) << "vertex " << v << " component " << c;
    }
  }
  // The quad's pixels ([16, 48) squared) were shaded once each (the third
  // triangle has no area), in bucket 3.
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x)
      ASSERT_EQ(count(3, x, y), uint32_t(x >= 16 && x < 48 && y >= 16 && y < 48)) << x << "," << y;
}
