// Storage images and texel buffers through the loader with the validation
// layer: every reported storage format stores and loads values packed here
// independently (from the spec's format descriptions), image atomics from
// several workgroups, texel buffers with offsets, sizes and out-of-range
// accesses, and the reported format features.
#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <iterator>
#include <vector>

#include "api/vk_fixture.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

std::vector<uint32_t> load_spirv(const std::string& name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

// ---- The test's own description of the storage formats (Vulkan spec, "Formats").
enum class Num { Unorm, Snorm, Uint, Sint, Float, Uf11, Uf10 };
struct Comp {
  int channel;  // 0 R, 1 G, 2 B, 3 A
  int offset, bits;
};
struct Fmt {
  VkFormat format;
  Num num;
  uint32_t bytes;
  std::vector<Comp> comps;
};
std::vector<Comp> seq(int n, int bits) {  // R, G, B, A in consecutive bits from bit 0
  std::vector<Comp> c;
  for (int k = 0; k < n; ++k) c.push_back({k, k * bits, bits});
  return c;
}
const std::vector<Fmt>& storage_formats() {
  static const std::vector<Fmt> f = {
      {VK_FORMAT_R8G8B8A8_UNORM, Num::Unorm, 4, seq(4, 8)},
      {VK_FORMAT_R8G8B8A8_SNORM, Num::Snorm, 4, seq(4, 8)},
      {VK_FORMAT_R8G8B8A8_UINT, Num::Uint, 4, seq(4, 8)},
      {VK_FORMAT_R8G8B8A8_SINT, Num::Sint, 4, seq(4, 8)},
      {VK_FORMAT_R16G16B16A16_UINT, Num::Uint, 8, seq(4, 16)},
      {VK_FORMAT_R16G16B16A16_SINT, Num::Sint, 8, seq(4, 16)},
      {VK_FORMAT_R16G16B16A16_SFLOAT, Num::Float, 8, seq(4, 16)},
      {VK_FORMAT_R32_UINT, Num::Uint, 4, seq(1, 32)},
      {VK_FORMAT_R32_SINT, Num::Sint, 4, seq(1, 32)},
      {VK_FORMAT_R32_SFLOAT, Num::Float, 4, seq(1, 32)},
      {VK_FORMAT_R32G32_UINT, Num::Uint, 8, seq(2, 32)},
      {VK_FORMAT_R32G32_SINT, Num::Sint, 8, seq(2, 32)},
      {VK_FORMAT_R32G32_SFLOAT, Num::Float, 8, seq(2, 32)},
      {VK_FORMAT_R32G32B32A32_UINT, Num::Uint, 16, seq(4, 32)},
      {VK_FORMAT_R32G32B32A32_SINT, Num::Sint, 16, seq(4, 32)},
      {VK_FORMAT_R32G32B32A32_SFLOAT, Num::Float, 16, seq(4, 32)},
      // shaderStorageImageExtendedFormats
      {VK_FORMAT_R16G16_SFLOAT, Num::Float, 4, seq(2, 16)},
      {VK_FORMAT_B10G11R11_UFLOAT_PACK32, Num::Uf11, 4, {{0, 0, 11}, {1, 11, 11}, {2, 22, 10}}},
      {VK_FORMAT_R16_SFLOAT, Num::Float, 2, seq(1, 16)},
      {VK_FORMAT_R16G16B16A16_UNORM, Num::Unorm, 8, seq(4, 16)},
      {VK_FORMAT_A2B10G10R10_UNORM_PACK32, Num::Unorm, 4, {{0, 0, 10}, {1, 10, 10}, {2, 20, 10}, {3, 30, 2}}},
      {VK_FORMAT_R16G16_UNORM, Num::Unorm, 4, seq(2, 16)},
      {VK_FORMAT_R8G8_UNORM, Num::Unorm, 2, seq(2, 8)},
      {VK_FORMAT_R16_UNORM, Num::Unorm, 2, seq(1, 16)},
      {VK_FORMAT_R8_UNORM, Num::Unorm, 1, seq(1, 8)},
      {VK_FORMAT_R16G16B16A16_SNORM, Num::Snorm, 8, seq(4, 16)},
      {VK_FORMAT_R16G16_SNORM, Num::Snorm, 4, seq(2, 16)},
      {VK_FORMAT_R8G8_SNORM, Num::Snorm, 2, seq(2, 8)},
      {VK_FORMAT_R16_SNORM, Num::Snorm, 2, seq(1, 16)},
      {VK_FORMAT_R8_SNORM, Num::Snorm, 1, seq(1, 8)},
      {VK_FORMAT_R16G16_SINT, Num::Sint, 4, seq(2, 16)},
      {VK_FORMAT_R8G8_SINT, Num::Sint, 2, seq(2, 8)},
      {VK_FORMAT_R16_SINT, Num::Sint, 2, seq(1, 16)},
      {VK_FORMAT_R8_SINT, Num::Sint, 1, seq(1, 8)},
      {VK_FORMAT_A2B10G10R10_UINT_PACK32, Num::Uint, 4, {{0, 0, 10}, {1, 10, 10}, {2, 20, 10}, {3, 30, 2}}},
      {VK_FORMAT_R16G16_UINT, Num::Uint, 4, seq(2, 16)},
      {VK_FORMAT_R8G8_UINT, Num::Uint, 2, seq(2, 8)},
      {VK_FORMAT_R16_UINT, Num::Uint, 2, seq(1, 16)},
      {VK_FORMAT_R8_UINT, Num::Uint, 1, seq(1, 8)},
  };
  return f;
}

// The value each kind of format gets: exactly representable in every format of
// the kind (the 2-bit alpha and the 10/11-bit floats included).
union Value {
  float f[4];
  int32_t i[4];
  uint32_t u[4];
};
Value value_for(Num n) {
  Value v;
  switch (n) {
    case Num::Unorm: v.f[0] = 0.25f, v.f[1] = 0.5f, v.f[2] = 0.75f, v.f[3] = 1.0f; break;
    case Num::Snorm: v.f[0] = -0.25f, v.f[1] = 0.5f, v.f[2] = -0.75f, v.f[3] = 1.0f; break;
    case Num::Float: v.f[0] = 0.25f, v.f[1] = -0.5f, v.f[2] = 1.5f, v.f[3] = 2.0f; break;
    case Num::Uf11: case Num::Uf10: v.f[0] = 0.25f, v.f[1] = 0.5f, v.f[2] = 1.5f, v.f[3] = 1.0f; break;
    case Num::Uint: v.u[0] = 5, v.u[1] = 9, v.u[2] = 3, v.u[3] = 2; break;
    case Num::Sint: v.i[0] = -3, v.i[1] = 7, v.i[2] = -1, v.i[3] = 1; break;
  }
  return v;
}

// A small float with `mbits` mantissa bits, exponent bias 15, exactly
// representable (half, and the 11/10-bit unsigned floats).
uint32_t small_float(float x, int mbits, bool sign_bit) {
  if (x == 0.0f) return 0;
  int e;
  float m = std::frexp(std::fabs(x), &e);  // |x| = m * 2^e, m in [0.5, 1)
  uint32_t bits = (uint32_t(e - 1 + 15) << mbits) | uint32_t((m * 2.0f - 1.0f) * float(1u << mbits));
  if (sign_bit && x < 0.0f) bits |= 1u << (mbits + 5);
  return bits;
}

uint64_t encode_component(const Fmt& f, const Comp& c, const Value& v) {
  const uint64_t mask = c.bits == 32 ? 0xffffffffull : (1ull << c.bits) - 1;
  const float x = v.f[c.channel];
  switch (f.num) {
    case Num::Unorm: return uint64_t(std::lround(double(x) * double(mask)));
    case Num::Snorm: return uint64_t(std::lround(double(x) * double(mask >> 1))) & mask;
    case Num::Uint: return v.u[c.channel] & mask;
    case Num::Sint: return uint64_t(int64_t(v.i[c.channel])) & mask;
    case Num::Float: {
      if (c.bits == 16) return small_float(x, 10, true);
      uint32_t b;
      std::memcpy(&b, &x, 4);
      return b;
    }
    case Num::Uf11: case Num::Uf10: return small_float(x, c.bits == 11 ? 6 : 5, false);
  }
  return 0;
}

std::vector<uint8_t> pack(const Fmt& f, const Value& v) {
  std::vector<uint8_t> t(f.bytes, 0);
  for (const Comp& c : f.comps) {
    const uint64_t e = encode_component(f, c, v);
    for (int b = 0; b < c.bits; ++b)
      if ((e >> b) & 1u) t[size_t(c.offset + b) / 8] |= uint8_t(1u << ((c.offset + b) % 8));
  }
  return t;
}

class StorageImage : public VkTest {
 protected:
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 features_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13_};
  StorageImage() {
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    f13_.synchronization2 = VK_TRUE;
    features_.features.shaderStorageImageExtendedFormats = VK_TRUE;
    features_.features.shaderStorageImageReadWithoutFormat = VK_TRUE;
    features_.features.shaderStorageImageWriteWithoutFormat = VK_TRUE;
    features_.features.shaderStorageImageMultisample = VK_TRUE;
    device_features_chain_ = &features_;
  }
  struct Pipe {
    VkShaderModule module = VK_NULL_HANDLE;
    VkDescriptorSetLayout dsl = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkDescriptorPool pool = VK_NULL_HANDLE;
  };
  std::deque<Pipe> pipes_;  // references stay valid as it grows
  std::vector<VkImageView> views_;
  std::vector<VkBufferView> buffer_views_;

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
      for (VkBufferView v : buffer_views_) vkDestroyBufferView(device_, v, nullptr);
      for (Pipe& p : pipes_) {
        vkDestroyDescriptorPool(device_, p.pool, nullptr);
        vkDestroyPipeline(device_, p.pipeline, nullptr);
        vkDestroyPipelineLayout(device_, p.layout, nullptr);
        vkDestroyDescriptorSetLayout(device_, p.dsl, nullptr);
        vkDestroyShaderModule(device_, p.module, nullptr);
      }
    }
    VkTest::TearDown();
  }

  // A compute pipeline whose binding i has types[i]; its pool holds `sets` sets.
  Pipe& pipeline(const std::string& shader, const std::vector<VkDescriptorType>& types, uint32_t push, uint32_t sets) {
    Pipe& p = pipes_.emplace_back();
    std::vector<uint32_t> code = load_spirv(shader);
    EXPECT_FALSE(code.empty()) << shader;
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &smci, nullptr, &p.module));
    std::vector<VkDescriptorSetLayoutBinding> b;
    std::vector<VkDescriptorPoolSize> sizes;
    for (uint32_t i = 0; i < types.size(); ++i) {
      b.push_back({i, types[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
      sizes.push_back({types[i], sets});
    }
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0,
                                          uint32_t(b.size()), b.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &p.dsl));
    VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, push};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &p.dsl,
                                    push ? 1u : 0u, &pcr};
    EXPECT_EQ(VK_SUCCESS, vkCreatePipelineLayout(device_, &plci, nullptr, &p.layout));
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                  p.module, "main", nullptr};
    cpci.layout = p.layout;
    EXPECT_EQ(VK_SUCCESS, vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &p.pipeline));
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, sets,
                                    uint32_t(sizes.size()), sizes.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorPool(device_, &dpci, nullptr, &p.pool));
    return p;
  }
  VkDescriptorSet allocate(const Pipe& p) {
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, p.pool, 1, &p.dsl};
    VkDescriptorSet s = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkAllocateDescriptorSets(device_, &dsai, &s));
    return s;
  }
  VkImageView view(const TestImage& img, VkImageViewType type, uint32_t layers = 1) {
    VkImageViewCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    ci.image = img.image;
    ci.viewType = type;
    ci.format = img.info.format;
    ci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
    VkImageView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &ci, nullptr, &v));
    views_.push_back(v);
    return v;
  }
  VkBufferView buffer_view(const TestBuffer& b, VkFormat f, VkDeviceSize offset, VkDeviceSize range) {
    VkBufferViewCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO, nullptr, 0, b.buffer, f, offset, range};
    VkBufferView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateBufferView(device_, &ci, nullptr, &v));
    buffer_views_.push_back(v);
    return v;
  }
  void write_image(VkDescriptorSet s, uint32_t binding, VkImageView v) {
    VkDescriptorImageInfo ii{VK_NULL_HANDLE, v, VK_IMAGE_LAYOUT_GENERAL};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, s, binding, 0, 1,
                           VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &ii, nullptr, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }
  void write_buffer(VkDescriptorSet s, uint32_t binding, const TestBuffer& b) {
    VkDescriptorBufferInfo bi{b.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, s, binding, 0, 1,
                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &bi, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }
  void write_texel(VkDescriptorSet s, uint32_t binding, VkDescriptorType type, VkBufferView v) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, s, binding, 0, 1, type, nullptr, nullptr, &v};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }
  static void barrier(VkCommandBuffer cb) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_MEMORY_WRITE_BIT,
                       VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
  }
  static void to_general(VkCommandBuffer cb, VkImage image, uint32_t layers = 1) {
    VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    ib.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
    ib.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    ib.newLayout = VK_IMAGE_LAYOUT_GENERAL;
    ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    ib.image = image;
    ib.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &ib);
  }
  static void copy(VkCommandBuffer cb, const TestBuffer& b, const TestImage& img, bool to_image) {
    VkBufferImageCopy r{};
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, img.info.arrayLayers};
    r.imageExtent = img.info.extent;
    if (to_image) vkCmdCopyBufferToImage(cb, b.buffer, img.image, VK_IMAGE_LAYOUT_GENERAL, 1, &r);
    else vkCmdCopyImageToBuffer(cb, img.image, VK_IMAGE_LAYOUT_GENERAL, b.buffer, 1, &r);
  }
};

constexpr VkImageUsageFlags kUsage =
    VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
constexpr VkBufferUsageFlags kBufUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                         VK_BUFFER_USAGE_TRANSFER_DST_BIT;

}  // namespace

TEST_F(StorageImage, ReportedFormatFeaturesAreTheTestedOnes) {
  for (int id = 1; id <= 184; ++id) {
    const VkFormat f = VkFormat(id);
    const Fmt* tested = nullptr;
    for (const Fmt& s : storage_formats())
      if (s.format == f) tested = &s;
    VkFormatProperties3 p3{VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_3};
    VkFormatProperties2 p2{VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_2, &p3};
    vkGetPhysicalDeviceFormatProperties2(physical_, f, &p2);
    const bool atomic = f == VK_FORMAT_R32_UINT || f == VK_FORMAT_R32_SINT;
    EXPECT_EQ((p3.optimalTilingFeatures & VK_FORMAT_FEATURE_2_STORAGE_IMAGE_BIT) != 0, tested != nullptr) << id;
    EXPECT_EQ((p3.bufferFeatures & VK_FORMAT_FEATURE_2_STORAGE_TEXEL_BUFFER_BIT) != 0, tested != nullptr) << id;
    EXPECT_EQ((p3.optimalTilingFeatures & VK_FORMAT_FEATURE_2_STORAGE_IMAGE_ATOMIC_BIT) != 0, atomic) << id;
    EXPECT_EQ((p3.bufferFeatures & VK_FORMAT_FEATURE_2_STORAGE_TEXEL_BUFFER_ATOMIC_BIT) != 0, atomic) << id;
    EXPECT_EQ(p3.linearTilingFeatures & VK_FORMAT_FEATURE_2_STORAGE_IMAGE_BIT, 0u) << id;
    const VkFormatFeatureFlags2 without = VK_FORMAT_FEATURE_2_STORAGE_READ_WITHOUT_FORMAT_BIT |
                                          VK_FORMAT_FEATURE_2_STORAGE_WRITE_WITHOUT_FORMAT_BIT;
    EXPECT_EQ(p3.optimalTilingFeatures & without, tested ? without : 0) << id;
    EXPECT_EQ(p3.bufferFeatures & without, tested ? without : 0) << id;
    // The legacy query agrees on the bits both forms have.
    EXPECT_EQ(VkFormatFeatureFlags2(p2.formatProperties.optimalTilingFeatures), p3.optimalTilingFeatures & 0x7fffffffu);
  }
  VkPhysicalDeviceFeatures f;
  vkGetPhysicalDeviceFeatures(physical_, &f);
  EXPECT_TRUE(f.shaderStorageImageExtendedFormats && f.shaderStorageImageReadWithoutFormat &&
              f.shaderStorageImageWriteWithoutFormat);
  EXPECT_TRUE(f.shaderStorageImageMultisample);
  // Every storage format offers storageImageSampleCounts for 2D optimal storage images.
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  EXPECT_EQ(props.limits.storageImageSampleCounts, VkSampleCountFlags(VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT));
  for (const Fmt& sf : storage_formats()) {
    VkImageFormatProperties ifp;
    ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceImageFormatProperties(physical_, sf.format, VK_IMAGE_TYPE_2D,
                                                                   VK_IMAGE_TILING_OPTIMAL, VK_IMAGE_USAGE_STORAGE_BIT,
                                                                   0, &ifp));
    EXPECT_EQ(ifp.sampleCounts & props.limits.storageImageSampleCounts, props.limits.storageImageSampleCounts)
        << sf.format;
  }
}

TEST_F(StorageImage, EveryStorageFormatStoresAndLoadsWithoutAFormat) {
  const uint32_t kinds = 3;
  Pipe* pipes[kinds] = {&pipeline("storage_fmt_f", {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 16, 64),
                        &pipeline("storage_fmt_i", {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 16, 64),
                        &pipeline("storage_fmt_u", {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 16, 64)};
  for (const Fmt& f : storage_formats()) {
    SCOPED_TRACE(int(f.format));
    const Value v = value_for(f.num);
    const std::vector<uint8_t> texel = pack(f, v);
    TestImage src = make_image_2d(f.format, 4, 4, kUsage), dst = make_image_2d(f.format, 4, 4, kUsage);
    TestBuffer up = make_buffer(16 * f.bytes, kBufUsage), down = make_buffer(16 * f.bytes, kBufUsage);
    TestBuffer out = make_buffer(16 * 16, kBufUsage);
    for (uint32_t t = 0; t < 16; ++t) std::memcpy(up.data + t * f.bytes, texel.data(), f.bytes);
    std::memset(down.data, 0xcd, 16 * f.bytes);
    const int kind = f.num == Num::Sint ? 1 : f.num == Num::Uint ? 2 : 0;
    Pipe& p = *pipes[kind];
    VkDescriptorSet set = allocate(p);
    write_image(set, 0, view(src, VK_IMAGE_VIEW_TYPE_2D));
    write_image(set, 1, view(dst, VK_IMAGE_VIEW_TYPE_2D));
    write_buffer(set, 2, out);
    VkCommandBuffer cb = begin_commands();
    to_general(cb, src.image);
    to_general(cb, dst.image);
    copy(cb, up, src, true);
    barrier(cb);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
    vkCmdPushConstants(cb, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, 16, &v);
    vkCmdDispatch(cb, 1, 1, 1);
    barrier(cb);
    copy(cb, down, dst, false);
    barrier(cb);
    submit_and_wait(cb);
    for (uint32_t t = 0; t < 16; ++t)
      ASSERT_EQ(0, std::memcmp(down.data + t * f.bytes, texel.data(), f.bytes)) << "stored texel " << t;
    // Loads: the components the format has, then 0, 0 and 1 for the others.
    for (uint32_t t = 0; t < 16; ++t) {
      Value got;
      std::memcpy(&got, out.data + t * 16, 16);
      for (int k = 0; k < 4; ++k) {
        const Comp* c = nullptr;
        for (const Comp& fc : f.comps)
          if (fc.channel == k) c = &fc;
        if (kind) {
          const int32_t want = c ? v.i[k] : k == 3 ? 1 : 0;
          ASSERT_EQ(got.i[k], want) << "texel " << t << " component " << k;
        } else {
          const float want = c ? v.f[k] : k == 3 ? 1.0f : 0.0f;
          // UNORM/SNORM values are the nearest code: within half a step.
          double tol = 0.0;
          if (c && f.num == Num::Unorm) tol = 0.5 / double((1ull << c->bits) - 1);
          if (c && f.num == Num::Snorm) tol = 0.5 / double((1ull << (c->bits - 1)) - 1);
          ASSERT_NEAR(got.f[k], want, tol + 1e-7) << "texel " << t << " component " << k;
        }
      }
    }
  }
}

TEST_F(StorageImage, AtomicsFromManyWorkgroupsOnOneTexel) {
  Pipe& p = pipeline("storage_atomics", {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                         VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 0, 1);
  TestImage u = make_image_2d(VK_FORMAT_R32_UINT, 8, 1, kUsage), s = make_image_2d(VK_FORMAT_R32_SINT, 2, 1, kUsage);
  const uint32_t u0[8] = {7, 500, 3, 0xffffffffu, 0x40000000u, 0x13572468u, 99, 77};
  const int32_t s0[2] = {-5, 20};
  TestBuffer up = make_buffer(48, kBufUsage), down = make_buffer(48, kBufUsage), out = make_buffer(2048, kBufUsage);
  std::memcpy(up.data, u0, 32);
  std::memcpy(up.data + 32, s0, 8);
  VkDescriptorSet set = allocate(p);
  write_image(set, 0, view(u, VK_IMAGE_VIEW_TYPE_2D));
  write_image(set, 1, view(s, VK_IMAGE_VIEW_TYPE_2D));
  write_buffer(set, 2, out);
  VkCommandBuffer cb = begin_commands();
  to_general(cb, u.image);
  to_general(cb, s.image);
  copy(cb, up, u, true);
  VkBufferImageCopy r{32, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {2, 1, 1}};
  vkCmdCopyBufferToImage(cb, up.buffer, s.image, VK_IMAGE_LAYOUT_GENERAL, 1, &r);
  barrier(cb);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cb, 4, 1, 1);
  barrier(cb);
  copy(cb, down, u, false);
  vkCmdCopyImageToBuffer(cb, s.image, VK_IMAGE_LAYOUT_GENERAL, down.buffer, 1, &r);
  barrier(cb);
  submit_and_wait(cb);
  uint32_t got[8];
  int32_t sgot[2];
  std::memcpy(got, down.data, 32);
  std::memcpy(sgot, down.data + 32, 8);
  uint32_t x = u0[5];
  for (uint32_t i = 0; i < 256; ++i) x ^= i * 2654435761u;
  EXPECT_EQ(got[0], 7u + 255u * 256u / 2u);
  EXPECT_EQ(got[1], 10u);
  EXPECT_EQ(got[2], 255u);
  EXPECT_EQ(got[3], 0u);
  EXPECT_EQ(got[4], 0x40000000u | 0x1fffffffu);
  EXPECT_EQ(got[5], x);
  EXPECT_EQ(sgot[0], -100);
  EXPECT_EQ(sgot[1], 155);
  // Exchange: the olds and the final value are the initial value and every
  // invocation's value, each once. Compare-exchange: exactly one invocation
  // saw 77 and its value stayed; every later one saw that value.
  std::vector<uint32_t> seen = {got[6]}, want = {99};
  uint32_t winners = 0;
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t e, c;
    std::memcpy(&e, out.data + i * 4, 4);
    std::memcpy(&c, out.data + 1024 + i * 4, 4);
    seen.push_back(e);
    want.push_back(i + 1000);
    if (c == 77) {
      ++winners;
      EXPECT_EQ(got[7], i + 5000);
    } else {
      EXPECT_EQ(c, got[7]) << i;
    }
  }
  std::sort(seen.begin(), seen.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(seen, want);
  EXPECT_EQ(winners, 1u);
}

TEST_F(StorageImage, TexelBuffersWithOffsetsSizesAndBounds) {
  Pipe& p = pipeline("texel_buffers", {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER,
                                       VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 0, 1);
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  const VkDeviceSize align = props.limits.minTexelBufferOffsetAlignment;
  const VkBufferUsageFlags tb = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
  // utb: 100 RGBA8 texels starting one alignment in; counts: 5 words at 2 alignments;
  // vecs: 120 vec4 with 8 more after the view that must stay untouched.
  TestBuffer utb = make_buffer(align + 400, tb), counts = make_buffer(2 * align + 20, tb);
  TestBuffer vecs = make_buffer(128 * 16, tb), out = make_buffer(128 * 16 + 16, kBufUsage);
  for (uint32_t k = 0; k < align + 400; ++k) utb.data[k] = uint8_t(k * 13 + 1);
  std::memset(counts.data, 0, 2 * align + 20);
  std::vector<float> v0(128 * 4);
  for (uint32_t k = 0; k < v0.size(); ++k) v0[k] = float(k) * 0.5f - 7.0f;
  std::memcpy(vecs.data, v0.data(), v0.size() * 4);
  VkDescriptorSet set = allocate(p);
  write_texel(set, 0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, buffer_view(utb, VK_FORMAT_R8G8B8A8_UNORM, align, 400));
  write_texel(set, 1, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER,
              buffer_view(counts, VK_FORMAT_R32_UINT, 2 * align, VK_WHOLE_SIZE));
  write_texel(set, 2, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER,
              buffer_view(vecs, VK_FORMAT_R32G32B32A32_SFLOAT, 0, 120 * 16));
  write_buffer(set, 3, out);
  VkCommandBuffer cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cb, 2, 1, 1);
  barrier(cb);
  submit_and_wait(cb);
  for (uint32_t i = 0; i < 128; ++i) {
    float got[4];
    std::memcpy(got, out.data + i * 16, 16);
    for (uint32_t k = 0; k < 4; ++k) {
      const float want = i < 100 ? float(utb.data[align + i * 4 + k]) / 255.0f : 0.0f;
      ASSERT_NEAR(got[k], want, 1e-6) << i << " " << k;
      const float* nv = reinterpret_cast<const float*>(vecs.data) + i * 4;
      ASSERT_EQ(nv[k], i < 120 ? v0[i * 4 + k] * 3.0f + 1.0f : v0[i * 4 + k]) << i << " " << k;
    }
  }
  for (uint32_t e = 0; e < 5; ++e) {
    uint32_t sum = 0, got;
    for (uint32_t i = e; i < 128; i += 5) sum += i;
    std::memcpy(&got, counts.data + 2 * align + e * 4, 4);
    EXPECT_EQ(got, sum) << e;
  }
  uint32_t sizes[3];
  std::memcpy(sizes, out.data + 128 * 16, 12);
  EXPECT_EQ(sizes[0], 100u);
  EXPECT_EQ(sizes[1], 5u);
  EXPECT_EQ(sizes[2], 120u);
}

TEST_F(StorageImage, EveryDimensionalityStoresWhereTheCoordinatesSay) {
  const VkDescriptorType si = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  Pipe& p = pipeline("storage_dims", {si, si, si, si, si, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 0, 1);
  auto image = [&](VkImageType type, VkExtent3D e, uint32_t layers, VkImageCreateFlags flags) {
    VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ci.flags = flags;
    ci.imageType = type;
    ci.format = VK_FORMAT_R32_UINT;
    ci.extent = e;
    ci.mipLevels = 1;
    ci.arrayLayers = layers;
    ci.samples = VK_SAMPLE_COUNT_1_BIT;
    ci.tiling = VK_IMAGE_TILING_OPTIMAL;
    ci.usage = kUsage;
    return make_image(ci);
  };
  TestImage imgs[5] = {image(VK_IMAGE_TYPE_1D, {4, 1, 1}, 1, 0), image(VK_IMAGE_TYPE_1D, {4, 1, 1}, 3, 0),
                       image(VK_IMAGE_TYPE_2D, {4, 4, 1}, 3, 0), image(VK_IMAGE_TYPE_3D, {4, 4, 6}, 1, 0),
                       image(VK_IMAGE_TYPE_2D, {4, 4, 1}, 6, VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT)};
  const VkImageViewType types[5] = {VK_IMAGE_VIEW_TYPE_1D, VK_IMAGE_VIEW_TYPE_1D_ARRAY, VK_IMAGE_VIEW_TYPE_2D_ARRAY,
                                    VK_IMAGE_VIEW_TYPE_3D, VK_IMAGE_VIEW_TYPE_CUBE};
  TestBuffer out = make_buffer(4 * (16 + 96), kBufUsage);
  std::vector<TestBuffer> down;
  VkDescriptorSet set = allocate(p);
  for (int k = 0; k < 5; ++k) {
    write_image(set, uint32_t(k), view(imgs[k], types[k], imgs[k].info.arrayLayers));
    down.push_back(make_buffer(4 * 96, kBufUsage));
  }
  write_buffer(set, 5, out);
  VkCommandBuffer cb = begin_commands();
  for (int k = 0; k < 5; ++k) {
    to_general(cb, imgs[k].image, imgs[k].info.arrayLayers);
    vkCmdFillBuffer(cb, down[k].buffer, 0, VK_WHOLE_SIZE, 0);
  }
  barrier(cb);
  for (int k = 0; k < 5; ++k) {  // start from zeros
    copy(cb, down[k], imgs[k], true);
  }
  barrier(cb);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
  vkCmdDispatch(cb, 1, 1, 1);
  barrier(cb);
  for (int k = 0; k < 5; ++k) copy(cb, down[k], imgs[k], false);
  barrier(cb);
  submit_and_wait(cb);
  auto texel = [&](int k, uint32_t i) {
    uint32_t v;
    std::memcpy(&v, down[k].data + 4 * i, 4);
    return v;
  };
  auto value = [](uint32_t x, uint32_t y, uint32_t z) { return x + 10 * y + 100 * z + 1; };
  // Buffer layout of the copies: layer-major, then z, y, x.
  for (uint32_t x = 0; x < 4; ++x) {
    EXPECT_EQ(texel(0, x), value(x, 0, 0));
    for (uint32_t l = 0; l < 3; ++l) EXPECT_EQ(texel(1, l * 4 + x), value(x, 0, l));
    for (uint32_t y = 0; y < 4; ++y) {
      for (uint32_t l = 0; l < 3; ++l) EXPECT_EQ(texel(2, l * 16 + y * 4 + x), value(x, y, l));
      for (uint32_t z = 0; z < 6; ++z) {
        EXPECT_EQ(texel(3, z * 16 + y * 4 + x), value(x, y, z));
        EXPECT_EQ(texel(4, z * 16 + y * 4 + x), value(x, y, z));  // face z
      }
    }
  }
  uint32_t o[16 + 96];
  std::memcpy(o, out.data, sizeof(o));
  const uint32_t sizes[11] = {4, 4, 3, 4, 4, 3, 4, 4, 6, 4, 4};
  for (int k = 0; k < 11; ++k) EXPECT_EQ(o[k], sizes[k]) << k;
  // The load ran before or after the other invocation's store (no barrier): either is fine.
  for (uint32_t lane = 0; lane < 96; ++lane) {
    const uint32_t x = lane % 4, y = (lane / 4) % 4, z = lane / 16;
    EXPECT_TRUE(o[16 + lane] == 0 || o[16 + lane] == value(x, y, 5 - z)) << lane;
  }
}

TEST_F(StorageImage, UniformTexelBuffersFetchEveryStorageFormat) {
  const VkDescriptorType types[2] = {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  Pipe* pipes[3] = {&pipeline("texel_fetch_f", {types[0], types[1]}, 0, 64),
                    &pipeline("texel_fetch_i", {types[0], types[1]}, 0, 64),
                    &pipeline("texel_fetch_u", {types[0], types[1]}, 0, 64)};
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  const VkDeviceSize align = props.limits.minTexelBufferOffsetAlignment;
  for (const Fmt& f : storage_formats()) {
    SCOPED_TRACE(int(f.format));
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(physical_, f.format, &fp);
    ASSERT_TRUE(fp.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT);
    const Value v = value_for(f.num);
    const std::vector<uint8_t> texel = pack(f, v);
    TestBuffer tb = make_buffer(align + 8 * f.bytes, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
    TestBuffer out = make_buffer(8 * 16, kBufUsage);
    std::memset(tb.data, 0x5a, align + 8 * f.bytes);  // past the view: not zeros
    for (uint32_t t = 0; t < 6; ++t) std::memcpy(tb.data + align + t * f.bytes, texel.data(), f.bytes);
    const int kind = f.num == Num::Sint ? 1 : f.num == Num::Uint ? 2 : 0;
    Pipe& p = *pipes[kind];
    VkDescriptorSet set = allocate(p);
    write_texel(set, 0, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, buffer_view(tb, f.format, align, 6 * f.bytes));
    write_buffer(set, 1, out);
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
    vkCmdDispatch(cb, 1, 1, 1);
    barrier(cb);
    submit_and_wait(cb);
    for (uint32_t t = 0; t < 8; ++t) {
      Value got;
      std::memcpy(&got, out.data + t * 16, 16);
      for (int k = 0; k < 4; ++k) {
        const Comp* c = nullptr;
        for (const Comp& fc : f.comps)
          if (fc.channel == k) c = &fc;
        if (t >= 6) {  // robustBufferAccess2: zeros, with 1 for an alpha the format lacks
          const uint32_t one = kind ? 1u : 0x3f800000u;
          ASSERT_EQ(got.u[k], !c && k == 3 ? one : 0u) << "texel " << t << " component " << k;
        } else if (kind) {
          ASSERT_EQ(got.i[k], c ? v.i[k] : k == 3 ? 1 : 0) << "texel " << t << " component " << k;
        } else {
          double tol = 0.0;
          if (c && f.num == Num::Unorm) tol = 0.5 / double((1ull << c->bits) - 1);
          if (c && f.num == Num::Snorm) tol = 0.5 / double((1ull << (c->bits - 1)) - 1);
          ASSERT_NEAR(got.f[k], c ? v.f[k] : k == 3 ? 1.0f : 0.0f, tol + 1e-7) << "texel " << t << " component " << k;
        }
      }
    }
  }
}

// shaderStorageImageMultisample: a compute shader stores every sample of an
// 8x4 4-sample RGBA32F image and adds to every sample of an R32_UINT one from
// 256 invocations, imageSamples gives 4; a second shader reads each sample
// back with imageLoad, and vkCmdResolveImage averages the samples. Every value
// is computed here and exact in float.
TEST_F(StorageImage, MultisampledStoreAtomicLoadResolve) {
  const std::vector<VkDescriptorType> types = {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                               VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  Pipe& w = pipeline("storage_ms_write", types, 0, 1);
  Pipe& rd = pipeline("storage_ms_read", types, 0, 1);
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  ci.extent = {8, 4, 1};
  ci.mipLevels = ci.arrayLayers = 1;
  ci.samples = VK_SAMPLE_COUNT_4_BIT;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = kUsage | VK_IMAGE_USAGE_SAMPLED_BIT;
  TestImage img = make_image(ci);
  ci.usage = kUsage;
  ci.format = VK_FORMAT_R32_UINT;
  TestImage counts = make_image(ci);
  TestImage resolved = make_image_2d(VK_FORMAT_R32G32B32A32_SFLOAT, 8, 4, kUsage);
  TestBuffer wout = make_buffer(8, kBufUsage), rout = make_buffer(128 * 16 + 128 * 4, kBufUsage),
             down = make_buffer(32 * 16, kBufUsage), fout = make_buffer(160 * 16 + 4, kBufUsage);
  // The same image read through a sampled-image descriptor (texelFetch of a texture2DMS).
  Pipe& f = pipeline("sampled_ms_fetch", {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 0, 1);
  VkDescriptorSet fs = allocate(f);
  {
    VkDescriptorImageInfo ii{VK_NULL_HANDLE, view(img, VK_IMAGE_VIEW_TYPE_2D), VK_IMAGE_LAYOUT_GENERAL};
    VkWriteDescriptorSet wr{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, fs, 0, 0, 1,
                            VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, &ii, nullptr, nullptr};
    vkUpdateDescriptorSets(device_, 1, &wr, 0, nullptr);
  }
  write_buffer(fs, 1, fout);
  VkDescriptorSet ws = allocate(w), rs = allocate(rd);
  for (VkDescriptorSet set : {ws, rs}) {
    write_image(set, 0, view(img, VK_IMAGE_VIEW_TYPE_2D));
    write_image(set, 1, view(counts, VK_IMAGE_VIEW_TYPE_2D));
  }
  write_buffer(ws, 2, wout);
  write_buffer(rs, 2, rout);
  VkCommandBuffer cb = begin_commands();
  to_general(cb, img.image);
  to_general(cb, counts.image);
  to_general(cb, resolved.image);
  VkClearColorValue start{};
  start.uint32[0] = 1000;
  const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(cb, counts.image, VK_IMAGE_LAYOUT_GENERAL, &start, 1, &range);
  barrier(cb);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, w.pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, w.layout, 0, 1, &ws, 0, nullptr);
  vkCmdDispatch(cb, 4, 1, 1);
  barrier(cb);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, rd.pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, rd.layout, 0, 1, &rs, 0, nullptr);
  vkCmdDispatch(cb, 1, 1, 1);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, f.pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, f.layout, 0, 1, &fs, 0, nullptr);
  vkCmdDispatch(cb, 1, 1, 1);
  barrier(cb);
  VkImageResolve res{{VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0},
                     {8, 4, 1}};
  vkCmdResolveImage(cb, img.image, VK_IMAGE_LAYOUT_GENERAL, resolved.image, VK_IMAGE_LAYOUT_GENERAL, 1, &res);
  barrier(cb);
  copy(cb, down, resolved, false);
  barrier(cb);
  submit_and_wait(cb);
  int32_t samples[2];
  std::memcpy(samples, wout.data, 8);
  EXPECT_EQ(samples[0], 4);
  EXPECT_EQ(samples[1], 4);
  auto expected = [](int x, int y, int s, int k) {
    const float v[4] = {float(x) * 0.25f + float(s), float(y) * 0.5f - float(s), float(s) * 0.125f, float(1 + x + 8 * y)};
    return v[k];
  };
  int32_t fetched_samples = 0;
  std::memcpy(&fetched_samples, fout.data + 160 * 16, 4);
  EXPECT_EQ(fetched_samples, 4);  // textureSamples
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) {
      const int p = x + 8 * y;
      for (int s = 0; s < 4; ++s) {
        float got[4];
        uint32_t count;
        std::memcpy(got, rout.data + size_t(p * 4 + s) * 16, 16);
        std::memcpy(&count, rout.data + 128 * 16 + size_t(p * 4 + s) * 4, 4);
        for (int k = 0; k < 4; ++k) EXPECT_EQ(got[k], expected(x, y, s, k)) << x << "," << y << " sample " << s;
        std::memcpy(got, fout.data + size_t(p * 4 + s) * 16, 16);
        for (int k = 0; k < 4; ++k) EXPECT_EQ(got[k], expected(x, y, s, k)) << x << "," << y << " texelFetch sample " << s;
        // Invocations i = p + 32 s and i + 128 added i + 1 each.
        const uint32_t i = uint32_t(p + 32 * s);
        EXPECT_EQ(count, 1000u + (i + 1) + (i + 129)) << x << "," << y << " sample " << s;
      }
      float outside[4];
      std::memcpy(outside, fout.data + (128 + size_t(p)) * 16, 16);
      for (int k = 0; k < 4; ++k) EXPECT_EQ(outside[k], 0.0f) << x << "," << y << " sample " << 4 + p;
      float avg[4];
      std::memcpy(avg, down.data + size_t(p) * 16, 16);
      for (int k = 0; k < 4; ++k) {
        const float want = (expected(x, y, 0, k) + expected(x, y, 1, k) + expected(x, y, 2, k) + expected(x, y, 3, k)) / 4;
        EXPECT_EQ(avg[k], want) << x << "," << y << " component " << k;
      }
    }
}
