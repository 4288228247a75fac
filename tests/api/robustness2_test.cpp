// VK_EXT_robustness2 through the loader with the validation layer on: every
// kind of descriptor read on both sides of its exact bounds
// (robustBufferAccess2, robustImageAccess2: zero with (0, 0, 1) for the G, B, A
// a format lacks), stores past a storage buffer's range dropped, and the same
// shader with every descriptor VK_NULL_HANDLE (nullDescriptor: zeros, size
// queries 0). Expected values are computed here from the bounds and contents.
#include <vector>

#include "api/graphics_util.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

constexpr uint32_t kOne = 0x3f800000u;  // 1.0f
constexpr uint32_t kSentinel = 0xdeadbeefu;
constexpr uint32_t kInvocations = 16;
// Ranges: 18 bytes of storage buffer (words 0..3 whole, word 4 partly outside),
// 24 bytes of uniform buffer (u[0] and u[1].xy), 5 R32_UINT and 3 RGBA8 texels,
// a 4x4 storage image and a 2x2 sampled image.
constexpr VkDeviceSize kSsboRange = 18, kUboRange = 24, kWriteOffset = 16;
constexpr uint32_t kUtbTexels = 5, kStbTexels = 3, kImg = 4, kTex = 2;

const VkDescriptorType kTypes[8] = {
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,        VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
    VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,  VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER,
    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,         VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,        VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};

class Robustness2 : public VkTest {
 protected:
  VkPhysicalDeviceRobustness2FeaturesEXT r2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES, &r2_};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13_};
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_d_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
  std::vector<VkImageView> views_;
  std::vector<VkBufferView> buffer_views_;

  Robustness2() {
    device_extensions_.push_back(VK_EXT_ROBUSTNESS_2_EXTENSION_NAME);
    f2_.features.robustBufferAccess = VK_TRUE;  // robustBufferAccess2 requires it
    f13_.robustImageAccess = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;
    r2_.robustBufferAccess2 = VK_TRUE;
    r2_.robustImageAccess2 = VK_TRUE;
    r2_.nullDescriptor = VK_TRUE;
    device_features_chain_ = &f2_;
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
      for (VkBufferView v : buffer_views_) vkDestroyBufferView(device_, v, nullptr);
      vkDestroySampler(device_, sampler_, nullptr);
      vkDestroyDescriptorPool(device_, pool_d_, nullptr);
      vkDestroyPipeline(device_, pipeline_, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
      vkDestroyShaderModule(device_, module_, nullptr);
    }
    VkTest::TearDown();
  }

  void build() {
    std::vector<uint32_t> code = mosaic_test::load_spirv("robust2");
    ASSERT_FALSE(code.empty());
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4,
                                  code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module_));
    VkDescriptorSetLayoutBinding b[8];
    VkDescriptorPoolSize sizes[8];
    for (uint32_t i = 0; i < 8; ++i) {
      b[i] = {i, kTypes[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
      sizes[i] = {kTypes[i], 1};
    }
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 8, b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl_));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_, 0, nullptr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                  module_, "main", nullptr};
    cpci.layout = layout_;
    VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline_));
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 8, sizes};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &pool_d_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_d_, 1, &dsl_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set_));
    VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    VK_CHECK(vkCreateSampler(device_, &sci, nullptr, &sampler_));
  }

  void write(uint32_t binding, const VkDescriptorBufferInfo* bi, const VkDescriptorImageInfo* ii,
             const VkBufferView* tv) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, binding, 0, 1, kTypes[binding], ii,
                           bi, tv};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }

  VkBufferView buffer_view(const TestBuffer& b, VkFormat f, VkDeviceSize range) {
    VkBufferViewCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO, nullptr, 0, b.buffer, f, 0, range};
    VkBufferView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateBufferView(device_, &ci, nullptr, &v));
    buffer_views_.push_back(v);
    return v;
  }

  // An image in GENERAL layout holding `bytes` (tightly packed), and its view.
  VkImageView image_with(VkFormat f, uint32_t size, VkImageUsageFlags usage, const std::vector<uint8_t>& bytes) {
    TestImage img = upload_image_2d(f, size, size, usage, bytes.data(), bytes.size());
    VkImageViewCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    ci.image = img.image;
    ci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    ci.format = f;
    ci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &ci, nullptr, &v));
    views_.push_back(v);
    return v;
  }

  void dispatch() {
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdDispatch(cb, 1, 1, 1);
    submit_and_wait(cb);
  }

  static uint32_t word(const TestBuffer& b, size_t i) {
    uint32_t v;
    std::memcpy(&v, b.data + i * 4, 4);
    return v;
  }
  static void put(TestBuffer& b, size_t i, uint32_t v) { std::memcpy(b.data + i * 4, &v, 4); }
  // o[i * 6 + k] of the shader, as 4 words.
  static std::vector<uint32_t> vec(const TestBuffer& o, uint32_t i, uint32_t k) {
    std::vector<uint32_t> v(4);
    for (uint32_t c = 0; c < 4; ++c) v[c] = word(o, (i * 6 + k) * 4 + c);
    return v;
  }
};

constexpr VkBufferUsageFlags kSsbo = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

uint32_t unorm8(uint32_t v) {
  float f = float(v) / 255.0f;
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

}  // namespace

TEST_F(Robustness2, ReportedFeaturesAndProperties) {
  VkPhysicalDeviceRobustness2FeaturesEXT f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.robustBufferAccess2 && f.robustImageAccess2 && f.nullDescriptor);
  VkPhysicalDeviceRobustness2PropertiesEXT p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  // The range is not rounded up: the test below reads a word 2 bytes past an 18-byte range as 0.
  EXPECT_EQ(p.robustStorageBufferAccessSizeAlignment, 1u);
  EXPECT_EQ(p.robustUniformBufferAccessSizeAlignment, 1u);
}

TEST_F(Robustness2, ReadsOutsideExactBoundsGiveSubstitutedZeros) {
  build();
  TestBuffer s = make_buffer(64, kSsbo), u = make_buffer(64, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
             utb = make_buffer(64, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT),
             stb = make_buffer(64, VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT), w = make_buffer(64, kSsbo),
             o = make_buffer(kInvocations * 6 * 16, kSsbo);
  // Memory past every range holds non-zero values: a read of them would show.
  for (uint32_t i = 0; i < 16; ++i) {
    put(s, i, 100 + i);
    put(u, i, 200 + i);
    put(utb, i, 300 + i);
    put(stb, i, 0x04030201u * (i + 1));
    put(w, i, kSentinel);
  }
  std::vector<uint8_t> img_bytes(kImg * kImg * 4), tex_bytes(kTex * kTex * 2);
  for (uint32_t t = 0; t < kImg * kImg; ++t) {
    float v = float(t) + 0.5f;
    std::memcpy(&img_bytes[t * 4], &v, 4);
  }
  for (uint32_t t = 0; t < kTex * kTex * 2; ++t) tex_bytes[t] = uint8_t(10 * (t + 1));
  VkImageView img = image_with(VK_FORMAT_R32_SFLOAT, kImg, VK_IMAGE_USAGE_STORAGE_BIT, img_bytes);
  VkImageView tex = image_with(VK_FORMAT_R8G8_UNORM, kTex, VK_IMAGE_USAGE_SAMPLED_BIT, tex_bytes);
  VkBufferView utb_v = buffer_view(utb, VK_FORMAT_R32_UINT, kUtbTexels * 4);
  VkBufferView stb_v = buffer_view(stb, VK_FORMAT_R8G8B8A8_UNORM, kStbTexels * 4);
  VkDescriptorBufferInfo sb{s.buffer, 0, kSsboRange}, ub{u.buffer, 0, kUboRange}, wb{w.buffer, kWriteOffset, kSsboRange},
      ob{o.buffer, 0, VK_WHOLE_SIZE};
  VkDescriptorImageInfo ii{VK_NULL_HANDLE, img, VK_IMAGE_LAYOUT_GENERAL}, ti{sampler_, tex, VK_IMAGE_LAYOUT_GENERAL};
  write(0, &sb, nullptr, nullptr);
  write(1, &ub, nullptr, nullptr);
  write(2, nullptr, nullptr, &utb_v);
  write(3, nullptr, nullptr, &stb_v);
  write(4, nullptr, &ii, nullptr);
  write(5, nullptr, &ti, nullptr);
  write(6, &wb, nullptr, nullptr);
  write(7, &ob, nullptr, nullptr);
  dispatch();

  for (uint32_t i = 0; i < kInvocations; ++i) {
    const int x = int(i) - 4;
    // Storage buffer: whole words inside the 18 bytes only; length 18 / 4.
    EXPECT_EQ(vec(o, i, 0), (std::vector<uint32_t>{i < 4 ? 100 + i : 0, 4, kUtbTexels, kImg})) << i;
    // Uniform buffer u[i & 3]: words 0..5 of the 24 bytes.
    std::vector<uint32_t> want(4);
    for (uint32_t c = 0; c < 4; ++c) {
      uint32_t wi = (i & 3) * 4 + c;
      want[c] = wi < 6 ? 200 + wi : 0;
    }
    EXPECT_EQ(vec(o, i, 1), want) << i;
    // R32_UINT texel buffer: (v, 0, 0, 1) inside, (0, 0, 0, 1) outside.
    EXPECT_EQ(vec(o, i, 2), (std::vector<uint32_t>{i < kUtbTexels ? 300 + i : 0, 0, 0, 1})) << i;
    // RGBA8 storage texel buffer: the format has alpha, so (0, 0, 0, 0) outside.
    if (i < kStbTexels)
      EXPECT_EQ(vec(o, i, 3), (std::vector<uint32_t>{unorm8(1 * (i + 1)), unorm8(2 * (i + 1)), unorm8(3 * (i + 1)),
                                                     unorm8(4 * (i + 1))})) << i;
    else
      EXPECT_EQ(vec(o, i, 3), (std::vector<uint32_t>{0, 0, 0, 0})) << i;
    // R32_SFLOAT storage image at (x, 1): (0, 0, 0, 1.0) outside.
    if (x >= 0 && x < int(kImg)) {
      float v = float(1 * kImg + uint32_t(x)) + 0.5f;
      uint32_t bits;
      std::memcpy(&bits, &v, 4);
      EXPECT_EQ(vec(o, i, 4), (std::vector<uint32_t>{bits, 0, 0, kOne})) << i;
    } else {
      EXPECT_EQ(vec(o, i, 4), (std::vector<uint32_t>{0, 0, 0, kOne})) << i;
    }
    // R8G8_UNORM sampled image, texelFetch at (x, 1): (r, g, 0, 1) inside, (0, 0, 0, 1) outside.
    if (x >= 0 && x < int(kTex)) {
      uint32_t t = (1 * kTex + uint32_t(x)) * 2;
      EXPECT_EQ(vec(o, i, 5), (std::vector<uint32_t>{unorm8(10 * (t + 1)), unorm8(10 * (t + 2)), 0, kOne})) << i;
    } else {
      EXPECT_EQ(vec(o, i, 5), (std::vector<uint32_t>{0, 0, 0, kOne})) << i;
    }
  }
  // Stores: w[0..3] inside the 18 bytes from byte 16; w[4] (bytes 32..35, two
  // of them outside) and the rest are dropped.
  for (uint32_t k = 0; k < 16; ++k) {
    uint32_t rel = k - kWriteOffset / 4;
    bool in = k >= kWriteOffset / 4 && rel < 4;
    EXPECT_EQ(word(w, k), in ? 1000 + rel : kSentinel) << "word " << k;
  }
}

TEST_F(Robustness2, NullDescriptorsReadZerosAndDropWrites) {
  build();
  TestBuffer o = make_buffer(kInvocations * 6 * 16, kSsbo);
  std::memset(o.data, 0x5a, o.size);
  VkDescriptorBufferInfo nb{VK_NULL_HANDLE, 0, VK_WHOLE_SIZE}, ob{o.buffer, 0, VK_WHOLE_SIZE};
  VkDescriptorImageInfo ii{VK_NULL_HANDLE, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_GENERAL},
      ti{sampler_, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_GENERAL};
  VkBufferView nv = VK_NULL_HANDLE;
  write(0, &nb, nullptr, nullptr);
  write(1, &nb, nullptr, nullptr);
  write(2, nullptr, nullptr, &nv);
  write(3, nullptr, nullptr, &nv);
  write(4, nullptr, &ii, nullptr);
  write(5, nullptr, &ti, nullptr);
  write(6, &nb, nullptr, nullptr);
  write(7, &ob, nullptr, nullptr);
  dispatch();
  const std::vector<uint32_t> zero{0, 0, 0, 0};
  for (uint32_t i = 0; i < kInvocations; ++i)
    for (uint32_t k = 0; k < 6; ++k) EXPECT_EQ(vec(o, i, k), zero) << "invocation " << i << " read " << k;
}

namespace {

// Vertex input under robustBufferAccess2 and nullDescriptor: points whose
// attribute comes from a 40-byte buffer with a 16-byte stride (vertex 2 lies
// inside the range but past its last whole stride, so it is out of bounds)
// and from a null vertex buffer.
class Robustness2Vertex : public mosaic_test::GraphicsTest {
 protected:
  VkPhysicalDeviceRobustness2FeaturesEXT r2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT};
  Robustness2Vertex() {
    device_extensions_.push_back(VK_EXT_ROBUSTNESS_2_EXTENSION_NAME);
    features2_.features.robustBufferAccess = VK_TRUE;
    r2_.robustBufferAccess2 = VK_TRUE;
    r2_.nullDescriptor = VK_TRUE;
    features13_.pNext = &r2_;
  }
};

}  // namespace

TEST_F(Robustness2Vertex, AttributesPastTheLastStrideAndFromNullBuffersAreZeroWithAlphaOne) {
  Target& t = make_target(VK_SAMPLE_COUNT_1_BIT);
  auto module = [&](const char* name) {
    std::vector<uint32_t> code = mosaic_test::load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &m));
    return m;
  };
  VkShaderModule vs = module("robust_vertex.vert"), fs = module("robust_vertex.frag");
  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main"}};
  VkVertexInputBindingDescription bind{0, 16, VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attr{1, 0, VK_FORMAT_R32G32_SFLOAT, 0};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0, 1,
                                          &bind, 1, &attr};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
  VkRect2D scissor{{0, 0}, {kSize, kSize}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                       &viewport, 1, &scissor};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  VkPipelineColorBlendAttachmentState cba{};
  cba.colorWriteMask = 0xf;
  VkPipelineColorBlendStateCreateInfo cb_state{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb_state.attachmentCount = 1;
  cb_state.pAttachments = &cba;
  VkFormat color = VK_FORMAT_R8G8B8A8_UNORM;
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO, nullptr, 0, 1, &color,
                                   VK_FORMAT_D32_SFLOAT};
  VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  gp.stageCount = 2;
  gp.pStages = stages;
  gp.pVertexInputState = &vi;
  gp.pInputAssemblyState = &ia;
  gp.pViewportState = &vp;
  gp.pRasterizationState = &rs;
  gp.pMultisampleState = &ms;
  gp.pDepthStencilState = &ds;
  gp.pColorBlendState = &cb_state;
  gp.layout = layout_;
  VkPipeline pipeline;
  VK_CHECK(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &pipeline));

  TestBuffer vb = make_buffer(40, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  const float x[3] = {0.2f, 0.4f, 0.6f};  // at bytes 0, 16, 32; y = 0.5
  for (uint32_t v = 0; v < 3; ++v) {
    const float xy[2] = {x[v], 0.5f};
    std::memcpy(vb.data + v * 16, xy, 8);
  }
  VkCommandBuffer cb = begin_commands();
  prepare(cb, t);
  begin_rendering(cb, t);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
  VkDeviceSize zero = 0;
  vkCmdBindVertexBuffers(cb, 0, 1, &vb.buffer, &zero);
  vkCmdDraw(cb, 4, 1, 0, 0);  // row 0
  VkBuffer null_buffer = VK_NULL_HANDLE;
  vkCmdBindVertexBuffers(cb, 0, 1, &null_buffer, &zero);
  vkCmdDraw(cb, 4, 1, 0, 1);  // row 1
  vkCmdEndRendering(cb);
  submit_and_wait(cb);
  std::vector<uint8_t> red = read_red(t);
  // Pixel (x, y) is row y from the top; NDC y -1 is the top row.
  const int want[2][4] = {{102, 153, 51, 51}, {51, 51, 51, 51}};
  for (uint32_t row = 0; row < 2; ++row)
    for (uint32_t v = 0; v < 4; ++v)
      EXPECT_NEAR(int(red[row * kSize + v]), want[row][v], 1) << "row " << row << " vertex " << v;
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyShaderModule(device_, vs, nullptr);
  vkDestroyShaderModule(device_, fs, nullptr);
}
