// VK_EXT_custom_border_color through the loader with the validation layer on:
// a float custom colour on an RGBA8_UNORM image and an int one (sampler
// created without a format: customBorderColorWithoutFormat) on an RGBA32_SINT
// image, sampled with CLAMP_TO_BORDER at coordinates on both sides of the
// edges; the expected texels are the test's own image contents and colours.
// Also maxCustomBorderColorSamplers: the sampler past it is refused, and
// destroying one makes room again.
#include <cmath>
#include <vector>

#include "api/graphics_util.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

constexpr uint32_t kSize = 2, kInvocations = 8;

class CustomBorderColor : public VkTest {
 protected:
  VkPhysicalDeviceCustomBorderColorFeaturesEXT cbc_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES, &cbc_};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13_};
  std::vector<VkSampler> samplers_;
  std::vector<VkImageView> views_;

  CustomBorderColor() {
    device_extensions_.push_back(VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
    cbc_.customBorderColors = VK_TRUE;
    cbc_.customBorderColorWithoutFormat = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkSampler s : samplers_) vkDestroySampler(device_, s, nullptr);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
    }
    VkTest::TearDown();
  }

  VkResult make_sampler(VkBorderColor border, VkFormat format, const VkClearColorValue& color, VkSampler* out) {
    VkSamplerCustomBorderColorCreateInfoEXT cbci{VK_STRUCTURE_TYPE_SAMPLER_CUSTOM_BORDER_COLOR_CREATE_INFO_EXT};
    cbci.customBorderColor = color;
    cbci.format = format;
    VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO, &cbci};
    sci.addressModeU = sci.addressModeV = sci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    sci.borderColor = border;
    *out = VK_NULL_HANDLE;
    VkResult r = vkCreateSampler(device_, &sci, nullptr, out);
    if (r == VK_SUCCESS) samplers_.push_back(*out);
    return r;
  }

  // A 2x2 sampled image in GENERAL layout holding `bytes`, and its view.
  VkImageView image_with(VkFormat f, const std::vector<uint8_t>& bytes) {
    TestImage img = upload_image_2d(f, kSize, kSize, VK_IMAGE_USAGE_SAMPLED_BIT, bytes.data(), bytes.size());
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
};

}  // namespace

TEST_F(CustomBorderColor, ReportedFeaturesAndLimit) {
  VkPhysicalDeviceCustomBorderColorFeaturesEXT f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.customBorderColors && f.customBorderColorWithoutFormat);
  VkPhysicalDeviceCustomBorderColorPropertiesEXT p{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_EQ(p.maxCustomBorderColorSamplers, 4096u);
}

TEST_F(CustomBorderColor, FloatAndIntColoursOutsideTheImage) {
  // Texel (x, y): RGBA8 (10 + 40x + 80y, ...) and RGBA32_SINT (x - 5, y + 7, -x, 100).
  std::vector<uint8_t> u8(kSize * kSize * 4), s32(kSize * kSize * 16);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      uint32_t t = y * kSize + x;
      for (uint32_t c = 0; c < 4; ++c) u8[t * 4 + c] = uint8_t(10 + 40 * x + 80 * y + c);
      int32_t v[4] = {int32_t(x) - 5, int32_t(y) + 7, -int32_t(x), 100};
      std::memcpy(&s32[t * 16], v, 16);
    }
  VkImageView tex = image_with(VK_FORMAT_R8G8B8A8_UNORM, u8);
  VkImageView itex = image_with(VK_FORMAT_R32G32B32A32_SINT, s32);
  // Values exact in UNORM8 (51/255 = 0.2 ...), so a quantising implementation would agree.
  VkClearColorValue fc{}, ic{};
  fc.float32[0] = 0.2f, fc.float32[1] = 0.4f, fc.float32[2] = 0.6f, fc.float32[3] = 1.0f;
  ic.int32[0] = -7, ic.int32[1] = 42, ic.int32[2] = 1000, ic.int32[3] = -1;
  VkSampler fs, is;
  VK_CHECK(make_sampler(VK_BORDER_COLOR_FLOAT_CUSTOM_EXT, VK_FORMAT_R8G8B8A8_UNORM, fc, &fs));
  VK_CHECK(make_sampler(VK_BORDER_COLOR_INT_CUSTOM_EXT, VK_FORMAT_UNDEFINED, ic, &is));

  std::vector<uint32_t> code = mosaic_test::load_spirv("border");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module));
  VkDescriptorSetLayoutBinding b[3] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 3, b};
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
  TestBuffer o = make_buffer(kInvocations * 32, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  VkDescriptorImageInfo ii[2] = {{fs, tex, VK_IMAGE_LAYOUT_GENERAL}, {is, itex, VK_IMAGE_LAYOUT_GENERAL}};
  VkDescriptorBufferInfo ob{o.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w[2] = {
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, ii,
       nullptr, nullptr},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 2, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &ob,
       nullptr}};
  vkUpdateDescriptorSets(device_, 2, w, 0, nullptr);
  VkCommandBuffer cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cb, 1, 1, 1);
  submit_and_wait(cb);

  for (uint32_t k = 0; k < kInvocations; ++k) {
    // u = k / 4 - 0.5 on a 2-texel row, nearest: texel floor(2u) when in [0, 2), else the border.
    const int x = int(std::floor((float(k) * 0.25f - 0.5f) * 2.0f));
    float f[4];
    int32_t i[4];
    std::memcpy(f, o.data + k * 16, 16);
    std::memcpy(i, o.data + kInvocations * 16 + k * 16, 16);
    for (uint32_t c = 0; c < 4; ++c) {
      if (x >= 0 && x < int(kSize)) {
        EXPECT_EQ(f[c], float(10 + 40 * x + c) / 255.0f) << k << " " << c;
        int32_t want[4] = {x - 5, 7, -x, 100};
        EXPECT_EQ(i[c], want[c]) << k << " " << c;
      } else {
        EXPECT_EQ(f[c], fc.float32[c]) << "border " << k << " " << c;
        EXPECT_EQ(i[c], ic.int32[c]) << "border " << k << " " << c;
      }
    }
  }
  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
}

// Past the limit is an application error the validation layer reports, so this
// one runs without it: the ICD must refuse cleanly, never crash.
class CustomBorderColorLimit : public CustomBorderColor {
 protected:
  CustomBorderColorLimit() { use_validation_ = false; }
};

TEST_F(CustomBorderColorLimit, SamplerPastTheLimitIsRefused) {
  VkClearColorValue c{};
  c.float32[3] = 1.0f;
  VkSampler s;
  for (uint32_t k = 0; k < 4096; ++k) ASSERT_EQ(VK_SUCCESS, make_sampler(VK_BORDER_COLOR_FLOAT_CUSTOM_EXT, VK_FORMAT_UNDEFINED, c, &s)) << k;
  EXPECT_EQ(VK_ERROR_OUT_OF_DEVICE_MEMORY, make_sampler(VK_BORDER_COLOR_FLOAT_CUSTOM_EXT, VK_FORMAT_UNDEFINED, c, &s));
  EXPECT_EQ(s, VK_NULL_HANDLE);
  // Standard border colours are not counted.
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  VK_CHECK(vkCreateSampler(device_, &sci, nullptr, &s));
  samplers_.push_back(s);
  vkDestroySampler(device_, samplers_.front(), nullptr);
  samplers_.erase(samplers_.begin());
  EXPECT_EQ(VK_SUCCESS, make_sampler(VK_BORDER_COLOR_INT_CUSTOM_EXT, VK_FORMAT_UNDEFINED, c, &s));
}
