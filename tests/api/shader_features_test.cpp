// Shader-facing features through the loader with the validation layer on, each
// checked against values computed here: std430 uniform blocks
// (uniformBufferStandardLayout) and scalar blocks (scalarBlockLayout),
// dynamically indexed arrays of buffer descriptors, and out-of-bounds buffer
// accesses (robustBufferAccess), null-initialized workgroup memory
// (shaderZeroInitializeWorkgroupMemory), the Vulkan memory model
// (vulkanMemoryModel, vulkanMemoryModelDeviceScope), and 8/16-bit types and
// storage (shaderInt8/16, shaderFloat16, 8/16-bit storage features).
#include <fstream>
#include <iterator>
#include <set>

#include "api/vk_fixture.h"

using mosaic_test::TestBuffer;
using mosaic_test::VkTest;

namespace {

std::vector<uint32_t> load_spirv(const char* name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

struct Binding {
  VkDescriptorType type;
  uint32_t count = 1;
};

class ShaderFeatures : public VkTest {
 protected:
  VkPhysicalDeviceVulkan11Features f11_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_d_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;

  // The features these tests use are enabled (the validation layer checks the
  // shaders against them, so one the device does not report fails creation).
  ShaderFeatures() {
    f2_.pNext = &f11_;
    f11_.pNext = &f12_;
    f12_.pNext = &f13_;
    f2_.features.shaderInt16 = VK_TRUE;
    f11_.storageBuffer16BitAccess = VK_TRUE;
    f11_.uniformAndStorageBuffer16BitAccess = VK_TRUE;
    f11_.storagePushConstant16 = VK_TRUE;
    f12_.shaderInt8 = VK_TRUE;
    f12_.shaderFloat16 = VK_TRUE;
    f12_.storageBuffer8BitAccess = VK_TRUE;
    f12_.uniformAndStorageBuffer8BitAccess = VK_TRUE;
    f12_.storagePushConstant8 = VK_TRUE;
    f2_.features.robustBufferAccess = VK_TRUE;
    f2_.features.shaderUniformBufferArrayDynamicIndexing = VK_TRUE;
    f2_.features.shaderStorageBufferArrayDynamicIndexing = VK_TRUE;
    f12_.uniformBufferStandardLayout = VK_TRUE;
    f12_.scalarBlockLayout = VK_TRUE;
    f12_.timelineSemaphore = VK_TRUE;
    f12_.vulkanMemoryModel = VK_TRUE;
    f12_.vulkanMemoryModelDeviceScope = VK_TRUE;
    f13_.synchronization2 = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    f13_.shaderZeroInitializeWorkgroupMemory = VK_TRUE;
    device_features_chain_ = &f2_;
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      vkDestroyDescriptorPool(device_, pool_d_, nullptr);
      vkDestroyPipeline(device_, pipeline_, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
      vkDestroyShaderModule(device_, module_, nullptr);
    }
    VkTest::TearDown();
  }

  void build(const char* shader, const std::vector<Binding>& bindings, uint32_t push_size = 0) {
    std::vector<uint32_t> code = load_spirv(shader);
    ASSERT_FALSE(code.empty()) << shader;
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4,
                                  code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module_));
    std::vector<VkDescriptorSetLayoutBinding> b;
    std::vector<VkDescriptorPoolSize> sizes;
    for (uint32_t i = 0; i < bindings.size(); ++i) {
      b.push_back({i, bindings[i].type, bindings[i].count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
      sizes.push_back({bindings[i].type, bindings[i].count});
    }
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0,
                                          uint32_t(b.size()), b.data()};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &set_layout_));
    VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &set_layout_,
                                    push_size ? 1u : 0u, &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                  module_, "main", nullptr};
    cpci.layout = layout_;
    VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline_));
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1,
                                    uint32_t(sizes.size()), sizes.data()};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &pool_d_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_d_, 1,
                                     &set_layout_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set_));
  }

  void write_buffer(uint32_t binding, uint32_t element, VkDescriptorType type, const TestBuffer& buf,
                    VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE) {
    VkDescriptorBufferInfo bi{buf.buffer, offset, range};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, binding, element, 1, type, nullptr,
                           &bi, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }

  void dispatch(const void* push = nullptr, uint32_t push_size = 0, uint32_t groups = 1) {
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    if (push_size) vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size, push);
    vkCmdDispatch(cb, groups, 1, 1);
    submit_and_wait(cb);
  }
};

constexpr VkDescriptorType kUbo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
constexpr VkDescriptorType kSsbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
constexpr VkBufferUsageFlags kUboUsage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
constexpr VkBufferUsageFlags kSsboUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

void put_f(TestBuffer& b, size_t offset, float v) { std::memcpy(b.data + offset, &v, 4); }
float get_f(const TestBuffer& b, size_t offset) {
  float v;
  std::memcpy(&v, b.data + offset, 4);
  return v;
}
uint32_t get_u(const TestBuffer& b, size_t offset) {
  uint32_t v;
  std::memcpy(&v, b.data + offset, 4);
  return v;
}

}  // namespace

// Offsets as the std430 and scalar rules give them (written out here, not read
// from the shader): the uniform block's array has stride 4, not std140's 16; the
// scalar block packs vec3s at 12-byte strides from offset 4.
TEST_F(ShaderFeatures, Std430UniformAndScalarLayouts) {
  TestBuffer u = make_buffer(256, kUboUsage), s = make_buffer(256, kSsboUsage), o = make_buffer(256, kSsboUsage);
  const size_t u_offsets[] = {0, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40, 44};  // a[4], b, c, d[2]
  const size_t s_offsets[] = {0, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56};  // e, f[2], g, h
  std::vector<float> want;
  for (size_t i = 0; i < 12; ++i) {
    put_f(u, u_offsets[i], 1.5f + float(i));
    want.push_back(1.5f + float(i));
  }
  for (size_t i = 0; i < 15; ++i) {
    put_f(s, s_offsets[i], -10.25f * float(i + 1));
    want.push_back(-10.25f * float(i + 1));
  }
  build("layouts", {{kUbo}, {kSsbo}, {kSsbo}});
  write_buffer(0, 0, kUbo, u);
  write_buffer(1, 0, kSsbo, s);
  write_buffer(2, 0, kSsbo, o);
  dispatch();
  for (size_t i = 0; i < want.size(); ++i) EXPECT_EQ(get_f(o, i * 4), want[i]) << "member value " << i;
  // s.f[1] = s.f[0] + 1 at offsets 16, 20, 24; the neighbours are untouched.
  for (int j = 0; j < 3; ++j) EXPECT_EQ(get_f(s, 16 + j * 4), -10.25f * float(2 + j) + 1.0f) << "f[1][" << j << "]";
  EXPECT_EQ(get_f(s, 12), -10.25f * 4.0f);
  EXPECT_EQ(get_f(s, 28), -10.25f * 8.0f);
}

// u[perm[i]] and s[perm[i + 1]] for a permutation pushed at dispatch time.
TEST_F(ShaderFeatures, DynamicallyIndexedBufferArrays) {
  std::vector<TestBuffer> u, s;
  for (uint32_t d = 0; d < 3; ++d) {
    u.push_back(make_buffer(16, kUboUsage));
    s.push_back(make_buffer(16, kSsboUsage));
    for (uint32_t k = 0; k < 4; ++k) {
      uint32_t uv = 10 * (d + 1) + k, sv = 7 * d + k;
      std::memcpy(u[d].data + k * 4, &uv, 4);
      std::memcpy(s[d].data + k * 4, &sv, 4);
    }
  }
  TestBuffer o = make_buffer(64, kSsboUsage);
  build("arrays", {{kUbo, 3}, {kSsbo, 3}, {kSsbo}}, 12);
  for (uint32_t d = 0; d < 3; ++d) {
    write_buffer(0, d, kUbo, u[d]);
    write_buffer(1, d, kSsbo, s[d]);
  }
  write_buffer(2, 0, kSsbo, o);
  const uint32_t perm[3] = {2, 0, 1};
  dispatch(perm, sizeof(perm));
  uint32_t sval[3][4];
  for (uint32_t d = 0; d < 3; ++d)
    for (uint32_t k = 0; k < 4; ++k) sval[d][k] = 7 * d + k;
  for (uint32_t i = 0; i < 3; ++i) {
    uint32_t a = perm[i], b = perm[(i + 1) % 3];
    for (uint32_t k = 0; k < 4; ++k) {
      EXPECT_EQ(get_u(o, (i * 4 + k) * 4), (10 * (a + 1) + k) * 1000 + sval[b][k]) << i << "," << k;
      sval[b][k] += 1;
    }
  }
  for (uint32_t d = 0; d < 3; ++d)
    for (uint32_t k = 0; k < 4; ++k) EXPECT_EQ(get_u(s[d], k * 4), sval[d][k]) << "s[" << d << "]";
}

// The spec's robust rules: out-of-bounds loads return zero or values from within
// the bound buffer's memory; stores must not touch memory outside the buffer.
// Mosaic is stricter and discards them (checked too: bytes outside the bound
// range keep their sentinels), as robustBufferAccess2 would require.
TEST_F(ShaderFeatures, RobustBufferAccess) {
  const uint32_t kSentinel = 0xdeadbeefu;
  TestBuffer in = make_buffer(256, kSsboUsage), ub = make_buffer(256, kUboUsage), w = make_buffer(256, kSsboUsage),
             o = make_buffer(128 * 4, kSsboUsage);
  std::set<uint32_t> in_values, u_values;
  for (uint32_t i = 0; i < 64; ++i) {
    uint32_t a = 100 + i, b = 5000 + i;
    std::memcpy(in.data + i * 4, &a, 4);
    std::memcpy(ub.data + i * 4, &b, 4);
    std::memcpy(w.data + i * 4, &kSentinel, 4);
    in_values.insert(a);  // any word of the buffer's memory is an allowed result
    u_values.insert(b);
  }
  build("robust", {{kSsbo}, {kUbo}, {kSsbo}, {kSsbo}});
  write_buffer(0, 0, kSsbo, in, 64, 64);  // elements 16..31 of the memory, as a[0..15]
  write_buffer(1, 0, kUbo, ub, 0, 64);    // v[0..3]
  write_buffer(2, 0, kSsbo, w, 64, 64);   // w[0..15] = words 16..31
  write_buffer(3, 0, kSsbo, o);
  dispatch();
  for (uint32_t i = 0; i < 64; ++i) {
    uint32_t a = get_u(o, i * 4), b = get_u(o, (64 + i) * 4);
    if (i < 16) {
      EXPECT_EQ(a, 116 + i);
      EXPECT_EQ(b, 5000 + i);
    } else {
      EXPECT_TRUE(a == 0 || in_values.count(a)) << "storage load " << i << " = " << a;
      EXPECT_TRUE(b == 0 || u_values.count(b)) << "uniform load " << i << " = " << b;
    }
  }
  for (uint32_t i = 0; i < 64; ++i) {
    uint32_t got = get_u(w, i * 4);
    if (i >= 16 && i < 32)
      EXPECT_EQ(got, 1000 + (i - 16)) << "in-range store " << i;
    else
      EXPECT_EQ(got, kSentinel) << "out-of-range store reached word " << i;
  }
}

// Shared counters declared "= {}" start at zero in every workgroup, although
// the workers reuse one block of shared memory for the workgroups they run.
TEST_F(ShaderFeatures, ZeroInitializedWorkgroupMemory) {
  const uint32_t groups = 24;
  TestBuffer o = make_buffer(groups * 17 * 4, kSsboUsage);
  build("zero_init", {{kSsbo}});
  write_buffer(0, 0, kSsbo, o);
  dispatch(nullptr, 0, groups);
  for (uint32_t g = 0; g < groups; ++g) {
    for (uint32_t k = 0; k < 16; ++k) {
      uint32_t want = 0;
      for (uint32_t i = k; i < 64; i += 16) want += i + g;
      EXPECT_EQ(get_u(o, (g * 17 + k) * 4), want) << "workgroup " << g << " counter " << k;
    }
    EXPECT_EQ(get_u(o, (g * 17 + 16) * 4), 64u) << "workgroup " << g << " total";
  }
}

// The last workgroup to arrive (device-scope acquire-release counter) sums the
// partial sums the others published before their release. Many workgroups on
// all workers make the arrival order vary; the sum must not.
TEST_F(ShaderFeatures, VulkanMemoryModelMessagePassing) {
  const uint32_t groups = 200;
  TestBuffer partial = make_buffer(groups * 4, kSsboUsage), counter = make_buffer(8, kSsboUsage);
  build("memory_model", {{kSsbo}, {kSsbo}});
  write_buffer(0, 0, kSsbo, partial);
  write_buffer(1, 0, kSsbo, counter);
  for (int round = 0; round < 3; ++round) {
    std::memset(counter.data, 0, 8);
    dispatch(nullptr, 0, groups);
    uint64_t total = 0;
    for (uint32_t g = 0; g < groups; ++g) {
      uint32_t want = 0;
      for (uint32_t i = 0; i < 32; ++i) want += g * 32 + i;
      EXPECT_EQ(get_u(partial, g * 4), want) << "partial sum of workgroup " << g;
      total += want;
    }
    EXPECT_EQ(get_u(counter, 0), groups) << "arrivals";
    EXPECT_EQ(get_u(counter, 4), uint32_t(total)) << "round " << round;
  }
}

// int16 wrap-around, float16 products rounded to half (ties to even, overflow to
// infinity, denormal results: expected values from double products rounded
// once by the compiler's _Float16), and byte stores that leave the even bytes
// as they were.
TEST_F(ShaderFeatures, SmallTypesAndStorage) {
  TestBuffer s = make_buffer(128, kSsboUsage), u = make_buffer(16, kUboUsage);
  const int16_t s_in[16] = {0, 1, -1, 1000, -1000, 32767, -32768, 12345, -12345, 300, -300, 7, -7, 16384, -16385, 99};
  const double h_in[16] = {1.0, -1.5, 1.0 + 1.0 / 1024, 256.0, 255.875, 300.0, 0.00006103515625, 0.0078125,
                           -0.000244140625, 3.140625, 0.1, 65504.0, -0.0, 181.0, 181.125, 2.0 + 3.0 / 1024};
  auto half_bits = [](double d) { _Float16 v = static_cast<_Float16>(d); uint16_t b; std::memcpy(&b, &v, 2); return b; };
  auto half_value = [](uint16_t b) { _Float16 v; std::memcpy(&v, &b, 2); return double(v); };
  for (int i = 0; i < 16; ++i) {
    std::memcpy(s.data + 2 * i, &s_in[i], 2);
    uint16_t hb = half_bits(h_in[i]);
    std::memcpy(s.data + 32 + 2 * i, &hb, 2);
  }
  for (int i = 0; i < 32; ++i) s.data[64 + i] = uint8_t(0xa0 + i);
  const int8_t k = -3;
  const uint16_t m = 0xbeef;
  std::memset(u.data, 0, 16);
  std::memcpy(u.data + 0, &k, 1);
  std::memcpy(u.data + 2, &m, 2);  // std140: uint16_t m at offset 2
  struct { int16_t add; uint8_t shift; uint8_t pad; } push{-20000, 4, 0};
  build("small_types", {{kSsbo}, {kUbo}}, 4);
  write_buffer(0, 0, kSsbo, s);
  write_buffer(1, 0, kUbo, u);
  dispatch(&push, 4);
  for (int i = 0; i < 16; ++i) {
    int16_t got;
    std::memcpy(&got, s.data + 2 * i, 2);
    EXPECT_EQ(got, int16_t(s_in[i] * k + push.add)) << "s[" << i << "]";
    uint16_t hb = half_bits(h_in[i]), hgot;
    std::memcpy(&hgot, s.data + 32 + 2 * i, 2);
    EXPECT_EQ(hgot, half_bits(half_value(hb) * half_value(hb))) << "h[" << i << "]";
    EXPECT_EQ(s.data[64 + 2 * i], uint8_t(0xa0 + 2 * i)) << "even byte " << 2 * i;
    EXPECT_EQ(s.data[64 + 2 * i + 1], uint8_t((m >> 4) + i)) << "odd byte " << 2 * i + 1;
  }
}
