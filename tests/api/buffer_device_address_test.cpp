// bufferDeviceAddress through the loader: vkGetBufferDeviceAddress and its KHR
// alias, and a compute shader (shaders/bda.comp) that reaches buffers only
// through PhysicalStorageBuffer pointers: from push constants, from a uniform
// buffer, from a uvec2 and from integer arithmetic; a linked list whose nodes
// hold the next node's address; writes and atomics through a pointer; and
// bogus addresses, which read 0 and whose writes land nowhere. Every expected
// value is computed here from the buffers' contents.
#include "api/graphics_util.h"
#include "api/vk_fixture.h"

using mosaic_test::load_spirv;
using mosaic_test::TestBuffer;
using mosaic_test::VkTest;

namespace {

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
  EXPECT_TRUE(f12.shaderBufferInt64Atomics);  // compiler_atomic64_test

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

// bda.comp's pipeline (a uniform buffer at binding 0, the push constants) and
// one dispatch of 16 invocations writing 128 words through pc.out.
class BdaPipeline {
 public:
  explicit BdaPipeline(VkDevice device) : device_(device) {
    std::vector<uint32_t> code = load_spirv("bda");
    EXPECT_FALSE(code.empty());
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &smci, nullptr, &module_));
    VkDescriptorSetLayoutBinding binding{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &binding};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl_));
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Push)};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_, 1, &range};
    EXPECT_EQ(VK_SUCCESS, vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module_,
                  "main", nullptr};
    cpci.layout = layout_;
    EXPECT_EQ(VK_SUCCESS, vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline_));
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorPool(device_, &dpci, nullptr, &pool_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_, 1, &dsl_};
    EXPECT_EQ(VK_SUCCESS, vkAllocateDescriptorSets(device_, &dsai, &set_));
  }
  ~BdaPipeline() {
    vkDestroyDescriptorPool(device_, pool_, nullptr);
    vkDestroyPipeline(device_, pipeline_, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
    vkDestroyShaderModule(device_, module_, nullptr);
  }
  void record(VkCommandBuffer cb, const TestBuffer& ubo, const Push& pc) {
    VkDescriptorBufferInfo bi{ubo.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 1,
                           VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, nullptr, &bi, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Push), &pc);
    vkCmdDispatch(cb, 1, 1, 1);
  }

 private:
  VkDevice device_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

void set_bogus(Push& pc) {
  // Near null, an unmapped high address, and one whose word would wrap past 2^64.
  pc.bogus[0] = 8;
  pc.bogus[1] = 0x00007ff0deadbee0ull;
  pc.bogus[2] = 0xfffffffffffffff8ull;
}

TEST_F(BufferDeviceAddress, ComputeThroughPointers) {
  BdaPipeline bda(device_);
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

  Push pc{};
  pc.data = address(da);
  pc.out = address(out);
  pc.head = base + slot[0] * 16;
  set_bogus(pc);
  pc.data2[0] = uint32_t(pc.data);
  pc.data2[1] = uint32_t(pc.data >> 32);
  VkCommandBuffer cb = begin_commands();
  bda.record(cb, ubo, pc);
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
}

// Buffers that alias one allocation: a small buffer inside a large one must not
// hide the rest of the large one (the registry merges overlapping ranges), and
// a destroyed buffer's memory is no longer reachable.
TEST_F(BufferDeviceAddress, AliasedAndDestroyedBuffers) {
  BdaPipeline bda(device_);
  TestBuffer big = make_buffer(1024, kAddressable);
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = 16;
  bci.usage = kAddressable;
  VkBuffer small;
  VK_CHECK(vkCreateBuffer(device_, &bci, nullptr, &small));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, small, &req);
  ASSERT_LE(req.alignment + 16 + 200, 1024u);
  VK_CHECK(vkBindBufferMemory(device_, small, big.memory, req.alignment));
  // Data starts 24 bytes before the small buffer: its 16 values run past its end.
  const uint64_t data_offset = req.alignment - 24;
  std::vector<uint32_t> words(256);
  for (uint32_t k = 0; k < 256; ++k) words[k] = 0x1000 + k * 3;
  std::memcpy(big.data, words.data(), 1024);
  TestBuffer out = make_buffer(128 * 4, kAddressable);
  TestBuffer ubo = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  TestBuffer gone = make_buffer(256, kAddressable);
  std::memset(gone.data, 0x5a, 256);
  const uint64_t gone_address = address(gone);

  Push pc{};
  pc.data = address(big) + data_offset;
  pc.out = address(out);
  set_bogus(pc);
  pc.data2[0] = uint32_t(gone_address);
  pc.data2[1] = uint32_t(gone_address >> 32);
  const uint64_t ubo_words[2] = {pc.data, 0};
  std::memcpy(ubo.data, ubo_words, 16);
  // `gone` is destroyed (its memory stays allocated): its range is unreachable.
  vkDestroyBuffer(device_, gone.buffer, nullptr);
  for (TestBuffer& b : buffers_)
    if (b.buffer == gone.buffer) b.buffer = VK_NULL_HANDLE;
  std::memset(out.data, 0, 128 * 4);
  VkCommandBuffer cb = begin_commands();
  bda.record(cb, ubo, pc);
  submit_and_wait(cb);
  std::vector<uint32_t> r(128);
  std::memcpy(r.data(), out.data, 128 * 4);
  const uint32_t* values = &words[data_offset / 4 + 2];
  for (uint32_t i = 0; i < 16; ++i) {
    EXPECT_EQ(r[i], values[i] * 3 + values[i + 1]) << "invocation " << i;
    EXPECT_EQ(r[81 + i], values[i]) << "invocation " << i;
    EXPECT_EQ(r[48 + i], 0u) << "a destroyed buffer reads 0, invocation " << i;
    EXPECT_EQ(r[16 + i], 0u) << "a null list";
  }
  vkDestroyBuffer(device_, small, nullptr);
}
