// VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP_WITH_ADJACENCY through a geometry
// stage that records, per input primitive, gl_PrimitiveIDIn and the
// gl_VertexIndex of each of its six vertices (shaders/strip_adj_record.geom,
// rasterizer discard). The test computes the expected primitives itself from
// the spec's table ("Triangle Strips With Adjacency": the only / first /
// middle / last rows, odd and even), in the geometry stage's vertex order
// (1st, adjacent 1/2, 2nd, adjacent 2/3, 3rd, adjacent 3/1): strips of 4 to 13
// vertices, non-indexed and indexed, instanced, with primitive restart, and
// long strips across the renderer's chunks.
#include <algorithm>
#include <array>

#include "api/graphics_util.h"

using mosaic_test::load_spirv;
using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

using Record = std::array<uint32_t, 7>;  // gl_PrimitiveIDIn, then the six vertex indices
constexpr uint32_t kMaxRecords = 4096;   // strip_adj_record.geom's
constexpr uint32_t kRestart = 0xffffffffu;

// The spec's table for primitive i of a strip of n >= 6 vertices: strip
// positions of the 1st, 2nd, 3rd vertices and of the vertices adjacent to
// edges 1/2, 2/3, 3/1, returned in the geometry stage's order.
std::array<uint32_t, 6> spec_primitive(uint32_t i, uint32_t n) {
  const uint32_t count = (n - 4) / 2;
  uint32_t v1, v2, v3, a12, a23, a31;
  const bool odd = i % 2 == 1;
  if (count == 1) {  // only
    v1 = 0, v2 = 2, v3 = 4, a12 = 1, a23 = 5, a31 = 3;
  } else if (i == 0) {  // first
    v1 = 0, v2 = 2, v3 = 4, a12 = 1, a23 = 6, a31 = 3;
  } else if (i == count - 1) {  // last
    if (odd) v1 = 2 * i + 2, v2 = 2 * i, v3 = 2 * i + 4, a12 = 2 * i - 2, a23 = 2 * i + 3, a31 = 2 * i + 5;
    else v1 = 2 * i, v2 = 2 * i + 2, v3 = 2 * i + 4, a12 = 2 * i - 2, a23 = 2 * i + 5, a31 = 2 * i + 3;
  } else {  // middle
    if (odd) v1 = 2 * i + 2, v2 = 2 * i, v3 = 2 * i + 4, a12 = 2 * i - 2, a23 = 2 * i + 3, a31 = 2 * i + 6;
    else v1 = 2 * i, v2 = 2 * i + 2, v3 = 2 * i + 4, a12 = 2 * i - 2, a23 = 2 * i + 6, a31 = 2 * i + 3;
  }
  return {v1, a12, v2, a23, v3, a31};
}

uint32_t strip_primitives(uint32_t n) { return n >= 6 ? (n - 4) / 2 : 0; }

// The records of one instance of a draw of `indices` (a stream of vertex
// indices with restarts; gl_PrimitiveIDIn counts on across restarts).
void expect_stream(const std::vector<uint32_t>& indices, std::vector<Record>& out) {
  uint32_t id = 0;
  size_t seg = 0;
  for (size_t k = 0; k <= indices.size(); ++k) {
    if (k < indices.size() && indices[k] != kRestart) continue;
    const uint32_t n = uint32_t(k - seg);
    for (uint32_t i = 0; i < strip_primitives(n); ++i) {
      const std::array<uint32_t, 6> pos = spec_primitive(i, n);
      Record r{id++};
      for (int v = 0; v < 6; ++v) r[1 + v] = indices[seg + pos[v]];
      out.push_back(r);
    }
    seg = k + 1;
  }
}

class StripAdjacency : public VkTest {
 protected:
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  StripAdjacency() {
    f2_.features.geometryShader = VK_TRUE;
    f2_.features.vertexPipelineStoresAndAtomics = VK_TRUE;
    f2_.pNext = &f13_;
    f13_.dynamicRendering = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  static constexpr uint32_t kSize = 8;
  static constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;
  VkShaderModule vs_ = VK_NULL_HANDLE, gs_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkDescriptorPool dpool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE, restart_pipeline_ = VK_NULL_HANDLE;
  TestBuffer records_;

  VkShaderModule module(const char* name) {
    std::vector<uint32_t> code = load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateShaderModule(device_, &ci, nullptr, &m), VK_SUCCESS);
    return m;
  }

  VkPipeline make_pipeline(bool restart) {
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs_, "main"},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_GEOMETRY_BIT, gs_, "main"}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP_WITH_ADJACENCY;
    ia.primitiveRestartEnable = restart;
    VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
    VkRect2D scissor{{0, 0}, {kSize, kSize}};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                         &viewport, 1, &scissor};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.rasterizerDiscardEnable = VK_TRUE;
    rs.lineWidth = 1.0f;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &kFormat;
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
    gp.stageCount = 2;
    gp.pStages = stages;
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pViewportState = &vp;
    gp.pRasterizationState = &rs;
    gp.layout = layout_;
    VkPipeline p = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &p), VK_SUCCESS);
    return p;
  }

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    vs_ = module("strip_adj.vert");
    gs_ = module("strip_adj_record.geom");
    VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_GEOMETRY_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl_));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool_, 1, &dsl_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set_));
    records_ = make_buffer(4 + kMaxRecords * 32, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    VkDescriptorBufferInfo dbi{records_.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 1,
                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &dbi};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
    pipeline_ = make_pipeline(false);
    restart_pipeline_ = make_pipeline(true);
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      vkDestroyPipeline(device_, pipeline_, nullptr);
      vkDestroyPipeline(device_, restart_pipeline_, nullptr);
      vkDestroyDescriptorPool(device_, dpool_, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
      vkDestroyShaderModule(device_, vs_, nullptr);
      vkDestroyShaderModule(device_, gs_, nullptr);
    }
    VkTest::TearDown();
  }

  // One draw: vkCmdDraw(count, instances, first) without indices, else
  // vkCmdDrawIndexed of `indices`; returns the records, sorted.
  std::vector<Record> draw(uint32_t count, uint32_t first, const std::vector<uint32_t>& indices = {},
                           bool restart = false, uint32_t instances = 1) {
    std::memset(records_.data, 0, records_.size);
    TestImage img = make_image_2d(kFormat, kSize, kSize, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view;
    EXPECT_EQ(vkCreateImageView(device_, &vci, nullptr, &view), VK_SUCCESS);
    TestBuffer ib = make_buffer(std::max<size_t>(indices.size(), 1) * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!indices.empty()) std::memcpy(ib.data, indices.data(), indices.size() * 4);
    VkCommandBuffer cb = begin_commands();
    mosaic_test::begin_color_rendering(cb, img.image, view, kSize);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, restart ? restart_pipeline_ : pipeline_);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set_, 0, nullptr);
    if (indices.empty()) {
      vkCmdDraw(cb, count, instances, first, 0);
    } else {
      vkCmdBindIndexBuffer(cb, ib.buffer, 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cb, uint32_t(indices.size()), instances, 0, 0, 0);
    }
    mosaic_test::end_color_rendering(cb, img.image);
    submit_and_wait(cb);
    vkDestroyImageView(device_, view, nullptr);
    uint32_t n;
    std::memcpy(&n, records_.data, 4);
    EXPECT_LE(n, kMaxRecords);
    std::vector<Record> out;
    for (uint32_t s = 0; s < std::min(n, kMaxRecords); ++s) {
      uint32_t w[8];
      std::memcpy(w, records_.data + 4 + size_t(s) * 32, 32);
      EXPECT_EQ(w[7], 0x5eedu) << "record " << s;
      Record r;
      std::copy(w, w + 7, r.begin());
      out.push_back(r);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
};

void expect_records(const std::vector<Record>& got, std::vector<Record> want, const std::string& what) {
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got.size(), want.size()) << what;
  int bad = 0;
  for (size_t i = 0; i < std::min(got.size(), want.size()); ++i)
    if (got[i] != want[i] && bad++ < 4) {
      std::string g, w;
      for (uint32_t v : got[i]) g += " " + std::to_string(v);
      for (uint32_t v : want[i]) w += " " + std::to_string(v);
      ADD_FAILURE() << what << ": record " << i << " is" << g << ", want" << w;
    }
}

std::vector<uint32_t> iota_from(uint32_t first, uint32_t n) {
  std::vector<uint32_t> v(n);
  for (uint32_t k = 0; k < n; ++k) v[k] = first + k;
  return v;
}

}  // namespace

TEST_F(StripAdjacency, NonIndexedStripsOfFourToThirteenVertices) {
  for (uint32_t n = 4; n <= 13; ++n) {
    std::vector<Record> want;
    expect_stream(iota_from(100, n), want);
    expect_records(draw(n, 100), want, "n = " + std::to_string(n));
  }
}

TEST_F(StripAdjacency, InstancesCountPrimitivesFromZero) {
  std::vector<Record> want;
  expect_stream(iota_from(7, 11), want);
  expect_stream(iota_from(7, 11), want);
  expect_records(draw(11, 7, {}, false, 2), want, "two instances");
}

TEST_F(StripAdjacency, IndexedStripsWithRestart) {
  // Strips of 6..13 vertices and two too short for a primitive, indices
  // scattered so that each table position is told apart.
  std::vector<uint32_t> idx;
  uint32_t k = 0;
  for (uint32_t n : {6u, 9u, 5u, 13u, 7u, 4u, 8u, 12u, 10u, 11u}) {
    if (!idx.empty()) idx.push_back(kRestart);
    for (uint32_t i = 0; i < n; ++i, ++k) idx.push_back((k * 37u) % 1009u + 3u);
  }
  std::vector<Record> want;
  expect_stream(idx, want);
  expect_records(draw(0, 0, idx, true), want, "restart");
  // Indexed without primitive restart.
  std::vector<uint32_t> one(idx.begin(), idx.begin() + 6);
  want.clear();
  expect_stream(one, want);
  expect_records(draw(0, 0, one, false), want, "indexed, no restart");
}

TEST_F(StripAdjacency, LongStripsAcrossChunks) {
  // Thousands of positions: the renderer splits them into chunks, and a
  // primitive near a chunk's end reads positions of the next one.
  std::vector<Record> want;
  expect_stream(iota_from(0, 2601), want);
  expect_records(draw(2601, 0), want, "non-indexed 2601");
  std::vector<uint32_t> idx;
  for (uint32_t k = 0; k < 3000; ++k) idx.push_back(k % 53 == 52 ? kRestart : (k * 7919u) % 65521u);
  want.clear();
  expect_stream(idx, want);
  expect_records(draw(0, 0, idx, true), want, "indexed 3000 with restarts");
}
