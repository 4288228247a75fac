// BC1-BC5 images through the loader with the validation layer on: format
// properties, an upload with a padded bufferRowLength and partial blocks at
// the mip edge, an image-to-image copy, then texelFetch, textureGather and a
// linear sample in a compute shader. The blocks are built here so that every
// decoded texel follows from the spec's palette formulas (expected values are
// computed here, not read back from Mosaic).
#include <array>
#include <cmath>

#include "api/graphics_util.h"
#include "api/vk_fixture.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;
using mosaic_test::load_spirv;

namespace {

constexpr uint32_t kW = 10, kH = 6, kLevels = 2;
using Rgba = std::array<float, 4>;

// Block (bx, by) of level L: BC1 with red/green endpoints (4-colour palette)
// or, on odd blocks, blue/white (3-colour palette, index 3 transparent black);
// BC4 with 255/0 (8 values) or, on odd blocks, 0/255 (6 values with 0 and 1).
bool odd_block(uint32_t x, uint32_t y, uint32_t level) { return ((x / 4 + y / 4 + level) & 1u) != 0; }
uint32_t bc1_index(uint32_t x, uint32_t y, uint32_t level) { return (x + 2 * y + level) % 4; }
uint32_t bc4_index(uint32_t x, uint32_t y, uint32_t level) { return (x + 3 * y + level) % 8; }

Rgba bc1_texel(uint32_t x, uint32_t y, uint32_t level) {
  const uint32_t i = bc1_index(x, y, level);
  if (!odd_block(x, y, level)) {
    const Rgba p[4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {2.0f / 3, 1.0f / 3, 0, 1}, {1.0f / 3, 2.0f / 3, 0, 1}};
    return p[i];
  }
  const Rgba p[4] = {{0, 0, 1, 1}, {1, 1, 1, 1}, {0.5f, 0.5f, 1, 1}, {0, 0, 0, 0}};
  return p[i];
}
float bc4_texel(uint32_t x, uint32_t y, uint32_t level) {
  const uint32_t i = bc4_index(x, y, level);
  if (!odd_block(x, y, level)) return i == 0 ? 1.0f : i == 1 ? 0.0f : float(8 - i) / 7.0f;
  return i == 0 ? 0.0f : i == 1 ? 1.0f : i == 6 ? 0.0f : i == 7 ? 1.0f : float(i - 1) / 5.0f;
}

void encode_bc1(uint32_t bx, uint32_t by, uint32_t level, uint8_t out[8]) {
  const bool odd = odd_block(bx * 4, by * 4, level);
  const uint16_t c0 = odd ? 0x001F : 0xF800, c1 = odd ? 0xFFFF : 0x07E0;
  uint32_t idx = 0;
  for (uint32_t t = 0; t < 16; ++t) idx |= bc1_index(bx * 4 + t % 4, by * 4 + t / 4, level) << (2 * t);
  const uint8_t b[8] = {uint8_t(c0), uint8_t(c0 >> 8), uint8_t(c1), uint8_t(c1 >> 8),
                        uint8_t(idx), uint8_t(idx >> 8), uint8_t(idx >> 16), uint8_t(idx >> 24)};
  std::memcpy(out, b, 8);
}
void encode_bc4(uint32_t bx, uint32_t by, uint32_t level, uint8_t out[8]) {
  const bool odd = odd_block(bx * 4, by * 4, level);
  uint64_t v = odd ? 0xFF00u : 0x00FFu;
  for (uint32_t t = 0; t < 16; ++t) v |= uint64_t(bc4_index(bx * 4 + t % 4, by * 4 + t / 4, level)) << (16 + 3 * t);
  for (int i = 0; i < 8; ++i) out[i] = uint8_t(v >> (8 * i));
}

VkFormatFeatureFlags optimal(VkPhysicalDevice pd, VkFormat f) {
  VkFormatProperties p{};
  vkGetPhysicalDeviceFormatProperties(pd, f, &p);
  return p.optimalTilingFeatures;
}

const VkFormat kDecoded[] = {VK_FORMAT_BC1_RGB_UNORM_BLOCK, VK_FORMAT_BC1_RGB_SRGB_BLOCK, VK_FORMAT_BC1_RGBA_UNORM_BLOCK,
                             VK_FORMAT_BC1_RGBA_SRGB_BLOCK, VK_FORMAT_BC2_UNORM_BLOCK,     VK_FORMAT_BC2_SRGB_BLOCK,
                             VK_FORMAT_BC3_UNORM_BLOCK,     VK_FORMAT_BC3_SRGB_BLOCK,      VK_FORMAT_BC4_UNORM_BLOCK,
                             VK_FORMAT_BC4_SNORM_BLOCK,     VK_FORMAT_BC5_UNORM_BLOCK,     VK_FORMAT_BC5_SNORM_BLOCK};

class BcImage : public VkTest {};

}  // namespace

TEST_F(BcImage, FormatPropertiesOfDecodedFormats) {
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                                    VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  const VkFormatFeatureFlags never = VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT |
                                     VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT;
  for (VkFormat f : kDecoded) {
    EXPECT_EQ(optimal(physical_, f) & need, need) << f;
    EXPECT_EQ(optimal(physical_, f) & never, 0u) << f;
    VkImageFormatProperties p{};
    EXPECT_EQ(vkGetPhysicalDeviceImageFormatProperties(physical_, f, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
                                                       VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, 0, &p),
              VK_SUCCESS) << f;
    EXPECT_EQ(p.sampleCounts, VkSampleCountFlags(VK_SAMPLE_COUNT_1_BIT));
    EXPECT_EQ(vkGetPhysicalDeviceImageFormatProperties(physical_, f, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
                                                       VK_IMAGE_USAGE_STORAGE_BIT, 0, &p),
              VK_ERROR_FORMAT_NOT_SUPPORTED) << f;
    EXPECT_EQ(vkGetPhysicalDeviceImageFormatProperties(physical_, f, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL,
                                                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, 0, &p),
              VK_ERROR_FORMAT_NOT_SUPPORTED) << f;
  }
}

TEST_F(BcImage, UploadCopyAndSample) {
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  TestImage src[2] = {make_image_2d(VK_FORMAT_BC1_RGBA_UNORM_BLOCK, kW, kH, usage, kLevels),
                      make_image_2d(VK_FORMAT_BC4_UNORM_BLOCK, kW, kH, usage, kLevels)};
  TestImage dst[2] = {make_image_2d(VK_FORMAT_BC1_RGBA_UNORM_BLOCK, kW, kH, usage, kLevels),
                      make_image_2d(VK_FORMAT_BC4_UNORM_BLOCK, kW, kH, usage, kLevels)};
  // Level 0 (3x2 blocks) with bufferRowLength 16 texels (a spare block per
  // row) and bufferImageHeight 8; level 1 (5x3 texels: 2x1 partial blocks) packed.
  const VkDeviceSize level1_at = 4 * 2 * 8;
  TestBuffer staging[2] = {make_buffer(level1_at + 2 * 8, VK_BUFFER_USAGE_TRANSFER_SRC_BIT),
                           make_buffer(level1_at + 2 * 8, VK_BUFFER_USAGE_TRANSFER_SRC_BIT)};
  for (uint32_t by = 0; by < 2; ++by)
    for (uint32_t bx = 0; bx < 3; ++bx) {
      encode_bc1(bx, by, 0, staging[0].data + (by * 4 + bx) * 8);
      encode_bc4(bx, by, 0, staging[1].data + (by * 4 + bx) * 8);
    }
  for (uint32_t bx = 0; bx < 2; ++bx) {
    encode_bc1(bx, 0, 1, staging[0].data + level1_at + bx * 8);
    encode_bc4(bx, 0, 1, staging[1].data + level1_at + bx * 8);
  }
  auto barrier = [](VkCommandBuffer cb, VkImage img, VkImageLayout from, VkImageLayout to, VkAccessFlags src,
                    VkAccessFlags dstm, VkPipelineStageFlags dst_stage) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = src;
    b.dstAccessMask = dstm;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = img;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, kLevels, 0, 1};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
  };
  VkCommandBuffer cb = begin_commands();
  for (int k = 0; k < 2; ++k) {
    barrier(cb, src[k].image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    barrier(cb, dst[k].image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkBufferImageCopy up[2] = {{0, 16, 8, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kW, kH, 1}},
                               {level1_at, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 1, 0, 1}, {0, 0, 0}, {kW / 2, kH / 2, 1}}};
    vkCmdCopyBufferToImage(cb, staging[k].buffer, src[k].image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 2, up);
    barrier(cb, src[k].image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    VkImageCopy copies[2] = {
        {{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kW, kH, 1}},
        {{VK_IMAGE_ASPECT_COLOR_BIT, 1, 0, 1}, {0, 0, 0}, {VK_IMAGE_ASPECT_COLOR_BIT, 1, 0, 1}, {0, 0, 0},
         {kW / 2, kH / 2, 1}}};
    vkCmdCopyImage(cb, src[k].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst[k].image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 2, copies);
    barrier(cb, dst[k].image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
  }
  submit_and_wait(cb);

  VkImageView views[2];
  for (int k = 0; k < 2; ++k) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = dst[k].image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = dst[k].info.format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, kLevels, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &vci, nullptr, &views[k]));
  }
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.magFilter = sci.minFilter = VK_FILTER_LINEAR;
  sci.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler;
  VK_CHECK(vkCreateSampler(device_, &sci, nullptr, &sampler));

  std::vector<uint32_t> code = load_spirv("bc_fetch");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module));
  VkDescriptorSetLayoutBinding bindings[3] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 3, bindings};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline));
  VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 2, sizes};
  VkDescriptorPool dpool;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  const uint32_t texels = kW * kH + (kW / 2) * (kH / 2);
  TestBuffer out = make_buffer((2 * texels + 2) * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(out.data, 0xcd, out.size);
  VkDescriptorImageInfo ii[2] = {{sampler, views[0], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                 {sampler, views[1], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
  VkDescriptorBufferInfo bi{out.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w[3] = {
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &ii[0],
       nullptr, nullptr},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 1, 0, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &ii[1],
       nullptr, nullptr},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 2, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &bi,
       nullptr}};
  vkUpdateDescriptorSets(device_, 3, w, 0, nullptr);
  cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cb, 1, 1, 1);
  submit_and_wait(cb);

  auto got = [&](uint32_t i, int c) {
    float f;
    std::memcpy(&f, out.data + i * 16 + c * 4, 4);
    return f;
  };
  // The palettes round to 8-bit codes: within one code of the exact fractions.
  const float tol = 1.0f / 255 + 1e-6f;
  uint32_t n = 0;
  for (uint32_t level = 0; level < kLevels; ++level)
    for (uint32_t y = 0; y < (kH >> level); ++y)
      for (uint32_t x = 0; x < (kW >> level); ++x, n += 2) {
        const Rgba want = bc1_texel(x, y, level);
        for (int c = 0; c < 4; ++c)
          EXPECT_NEAR(got(n, c), want[c], tol) << "BC1 level " << level << " (" << x << "," << y << ") c" << c;
        EXPECT_NEAR(got(n + 1, 0), bc4_texel(x, y, level), 1e-6f) << "BC4 level " << level << " (" << x << "," << y << ")";
        EXPECT_EQ(got(n + 1, 1), 0.0f);
        EXPECT_EQ(got(n + 1, 2), 0.0f);
        EXPECT_EQ(got(n + 1, 3), 1.0f);
      }
  // (0.5, 0.5) of the 10x6 level: footprint x 4..5, y 2..3, weights 1/2.
  const float gather_want[4] = {bc4_texel(4, 3, 0), bc4_texel(5, 3, 0), bc4_texel(5, 2, 0), bc4_texel(4, 2, 0)};
  for (int m = 0; m < 4; ++m) EXPECT_NEAR(got(n, m), gather_want[m], 1e-6f) << "gather texel " << m;
  for (int c = 0; c < 4; ++c) {
    float want = 0.25f * (bc1_texel(4, 2, 0)[c] + bc1_texel(5, 2, 0)[c] + bc1_texel(4, 3, 0)[c] + bc1_texel(5, 3, 0)[c]);
    EXPECT_NEAR(got(n + 1, c), want, tol) << "linear sample c" << c;
  }

  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
  vkDestroySampler(device_, sampler, nullptr);
  for (VkImageView v : views) vkDestroyImageView(device_, v, nullptr);
}
