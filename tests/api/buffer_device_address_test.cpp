// bufferDeviceAddress through the loader: vkGetBufferDeviceAddress and its KHR
// alias, and a compute shader (shaders/bda.comp) that reaches buffers only
// through PhysicalStorageBuffer pointers: from push constants, from a uniform
// buffer, from a uvec2 and from integer arithmetic; a linked list whose nodes
// hold the next node's address; writes and atomics through a pointer; and
// bogus addresses, which read 0 and whose writes land nowhere. Every expected
// value is computed here from the buffers' contents.
#include <fstream>
#include <iterator>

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

class BufferDeviceAddress : public VkTest {
 protected:
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13_};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12_};
  BufferDeviceAddress() {
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    device_extensions_ = {"VK_KHR_buffer_device_address"};  // for the KHR alias
    f12_.bufferDeviceAddress = VK_TRUE;
    f2_.features.shaderInt64 = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  VkDeviceAddress address(const TestBuffer& b) {
    VkBufferDeviceAddressInfo info{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO, nullptr, b.buffer};
    return vkGetBufferDeviceAddress(device_, &info);
  }
};

constexpr VkBufferUsageFlags kAddressable = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;

struct Push {
  uint64_t data, out, head, bogus[3];
  uint32_t data2[2];
};
static_assert(sizeof(Push) == 56);

}  // namespace

TEST_F(BufferDeviceAddress, FeatureAndAddresses) {
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceBufferDeviceAddressFeatures fb{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_BUFFER_DEVICE_ADDRESS_FEATURES, &f12};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &fb};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f12.bufferDeviceAddress);
  EXPECT_TRUE(fb.bufferDeviceAddress);
  EXPECT_FALSE(fb.bufferDeviceAddressCaptureReplay);
  EXPECT_FALSE(fb.bufferDeviceAddressMultiDevice);
  EXPECT_TRUE(f2.features.shaderInt64);
  EXPECT_FALSE(f12.shaderBufferInt64Atomics);

  TestBuffer a = make_buffer(256, kAddressable);
  TestBuffer b = make_buffer(256, kAddressable);
  VkDeviceAddress aa = address(a), ab = address(b);
  EXPECT_NE(aa, 0u);
  EXPECT_NE(ab, 0u);
  // Distinct buffers do not overlap.
  EXPECT_TRUE(aa + 256 <= ab || ab + 256 <= aa);
  auto khr = reinterpret_cast<PFN_vkGetBufferDeviceAddressKHR>(vkGetDeviceProcAddr(device_, "vkGetBufferDeviceAddressKHR"));
  ASSERT_NE(khr, nullptr);
  VkBufferDeviceAddressInfo info{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO, nullptr, a.buffer};
  EXPECT_EQ(khr(device_, &info), aa);
}

TEST_F(BufferDeviceAddress, ComputeThroughPointers) {
  std::vector<uint32_t> code = load_spirv("bda");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module));
  VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &binding};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Push)};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 1, &range};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module,
                "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline));

  // Data A (push constant) and B (uniform buffer): count, pad, values[32].
  TestBuffer da = make_buffer(34 * 4, kAddressable), db = make_buffer(34 * 4, kAddressable);
  std::vector<uint32_t> A(34), B(34);
  A[0] = 555;
  B[0] = 777;
  for (uint32_t k = 0; k < 32; ++k) {
    A[2 + k] = 1000 + k * 17;
    B[2 + k] = 50000 + k * k;
  }
  std::memcpy(da.data, A.data(), A.size() * 4);
  std::memcpy(db.data, B.data(), B.size() * 4);
  // Five nodes of 16 bytes (next pointer, value) in the order of `slot`.
  TestBuffer list = make_buffer(5 * 16, kAddressable);
  const uint32_t slot[5] = {3, 0, 4, 1, 2};
  const uint32_t value[5] = {11, 22, 33, 44, 55};
  const uint64_t base = address(list);
  for (int k = 0; k < 5; ++k) {
    uint64_t next = k + 1 < 5 ? base + slot[k + 1] * 16 : 0;
    std::memcpy(list.data + slot[k] * 16, &next, 8);
    std::memcpy(list.data + slot[k] * 16 + 8, &value[k], 4);
  }
  std::vector<uint8_t> list_before(list.data, list.data + 80);
  TestBuffer out = make_buffer(128 * 4, kAddressable);
  std::memset(out.data, 0, 128 * 4);
  TestBuffer ubo = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  const uint64_t ubo_words[2] = {address(db), base + slot[1] * 16};
  std::memcpy(ubo.data, ubo_words, 16);

  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
  VkDescriptorPool dpool;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dpool));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  VkDescriptorBufferInfo bi{ubo.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1,
                         VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, nullptr, &bi, nullptr};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);

  Push pc{};
  pc.data = address(da);
  pc.out = address(out);
  pc.head = base + slot[0] * 16;
  // Near null, an unmapped high address, and one whose word would wrap past 2^64.
  pc.bogus[0] = 8;
  pc.bogus[1] = 0x00007ff0deadbee0ull;
  pc.bogus[2] = 0xfffffffffffffff8ull;
  pc.data2[0] = uint32_t(pc.data);
  pc.data2[1] = uint32_t(pc.data >> 32);

  VkCommandBuffer cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cb, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Push), &pc);
  vkCmdDispatch(cb, 1, 1, 1);
  submit_and_wait(cb);

  std::vector<uint32_t> r(128);
  std::memcpy(r.data(), out.data, 128 * 4);
  uint32_t sum = 0;
  for (uint32_t k = 0; k < 5; ++k) sum += value[k] * (k + 1);
  uint32_t total = 0;
  for (uint32_t i = 0; i < 16; ++i) {
    EXPECT_EQ(r[i], A[2 + i] * 3 + B[2 + i + 1]) << "push constant and UBO pointers, invocation " << i;
    EXPECT_EQ(r[16 + i], sum + 5 * 1000) << "linked list, invocation " << i;
    EXPECT_EQ(r[32 + i], value[1 + i % 4]) << "list from the UBO, invocation " << i;
    EXPECT_EQ(r[48 + i], A[2 + 15 - i] + A[0]) << "uvec2 pointer, invocation " << i;
    EXPECT_EQ(r[64 + i], 1u) << "bogus address reads 0, invocation " << i;
    EXPECT_EQ(r[81 + i], A[2 + i]) << "pointer from integer arithmetic, invocation " << i;
    EXPECT_EQ(r[97 + i], 1u) << "pointer as uvec2, invocation " << i;
    total += i + 1;
  }
  EXPECT_EQ(r[80], total) << "atomicAdd through a pointer";
  // Nothing else was written: the inputs are intact.
  EXPECT_EQ(0, std::memcmp(da.data, A.data(), A.size() * 4));
  EXPECT_EQ(0, std::memcmp(db.data, B.data(), B.size() * 4));
  EXPECT_EQ(0, std::memcmp(list.data, list_before.data(), 80));
  for (uint32_t k = 113; k < 128; ++k) EXPECT_EQ(r[k], 0u) << k;

  vkDestroyDescriptorPool(device_, dpool, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyShaderModule(device_, module, nullptr);
}
