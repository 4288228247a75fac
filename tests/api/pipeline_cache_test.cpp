// Pipeline caches keep the JIT's machine code (icd/pipeline_cache.h). Data
// from one device's cache, given to another device's new cache, lets that
// device create the same pipeline without compiling (MOSAIC_JIT_STATS names a
// file here: one line per compile and per link of cached code) and compute the
// same results, checked against values computed in the test. Truncated,
// corrupt and foreign data is ignored: the pipeline is compiled as without a
// cache. With MOSAIC_BACKEND=interp there is no machine code: the data is the
// header alone and nothing is compiled either way.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include "api/vk_fixture.h"

using mosaic_test::VkTest;

namespace {

constexpr uint32_t kN = 1000;

std::vector<uint32_t> load_spirv(const char* name) {
  std::ifstream f(std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

bool jit_backend() {
  const char* b = std::getenv("MOSAIC_BACKEND");
  return !(b && std::string(b) == "interp");
}

// saxpy.comp (or saxpy_shared.comp, the same with a barrier) on one device:
// buffers, layouts and a command pool of its own.
class Saxpy {
 public:
  explicit Saxpy(VkDevice d, const char* shader = "saxpy") : dev_(d) {
    vkGetDeviceQueue(dev_, 0, 0, &queue_);
    std::vector<uint32_t> code = load_spirv(shader);
    EXPECT_FALSE(code.empty());
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(dev_, &smci, nullptr, &module_));
    VkDescriptorSetLayoutBinding b[2] = {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
                                         {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 2, b};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorSetLayout(dev_, &dslci, nullptr, &dsl_));
    VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, 8};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl_, 1, &pcr};
    EXPECT_EQ(VK_SUCCESS, vkCreatePipelineLayout(dev_, &plci, nullptr, &layout_));
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorPool(dev_, &dpci, nullptr, &dpool_));
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool_, 1, &dsl_};
    EXPECT_EQ(VK_SUCCESS, vkAllocateDescriptorSets(dev_, &ai, &set_));
    for (int i = 0; i < 2; ++i) {
      VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
      bci.size = kN * 4;
      bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
      EXPECT_EQ(VK_SUCCESS, vkCreateBuffer(dev_, &bci, nullptr, &buf_[i]));
      VkMemoryRequirements req;
      vkGetBufferMemoryRequirements(dev_, buf_[i], &req);
      VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size, 0};
      EXPECT_EQ(VK_SUCCESS, vkAllocateMemory(dev_, &mai, nullptr, &mem_[i]));
      EXPECT_EQ(VK_SUCCESS, vkBindBufferMemory(dev_, buf_[i], mem_[i], 0));
      EXPECT_EQ(VK_SUCCESS, vkMapMemory(dev_, mem_[i], 0, VK_WHOLE_SIZE, 0, reinterpret_cast<void**>(&data_[i])));
    }
    VkDescriptorBufferInfo bi[2] = {{buf_[0], 0, VK_WHOLE_SIZE}, {buf_[1], 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 2,
                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, bi, nullptr};
    vkUpdateDescriptorSets(dev_, 1, &w, 0, nullptr);
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    EXPECT_EQ(VK_SUCCESS, vkCreateCommandPool(dev_, &pci, nullptr, &pool_));
  }
  ~Saxpy() {
    vkDeviceWaitIdle(dev_);
    vkDestroyCommandPool(dev_, pool_, nullptr);
    for (int i = 0; i < 2; ++i) {
      vkDestroyBuffer(dev_, buf_[i], nullptr);
      vkFreeMemory(dev_, mem_[i], nullptr);
    }
    vkDestroyDescriptorPool(dev_, dpool_, nullptr);
    vkDestroyPipelineLayout(dev_, layout_, nullptr);
    vkDestroyDescriptorSetLayout(dev_, dsl_, nullptr);
    vkDestroyShaderModule(dev_, module_, nullptr);
  }

  // Creates the pipeline with `cache` (its creation time in *ms), runs
  // y = 2.5 x + y once and checks y against the values computed here.
  void run(VkPipelineCache cache, double* ms = nullptr) {
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module_,
                "main", nullptr};
    ci.layout = layout_;
    VkPipeline pipe = VK_NULL_HANDLE;
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(VK_SUCCESS, vkCreateComputePipelines(dev_, cache, 1, &ci, nullptr, &pipe));
    if (ms) *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (uint32_t i = 0; i < kN; ++i) {
      data_[0][i] = float(i) * 0.25f;
      data_[1][i] = 1.0f - float(i);
    }
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, pool_,
                                    VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
    VkCommandBuffer cb;
    ASSERT_EQ(VK_SUCCESS, vkAllocateCommandBuffers(dev_, &cai, &cb));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    ASSERT_EQ(VK_SUCCESS, vkBeginCommandBuffer(cb, &bi));
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipe);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    struct { float a; uint32_t n; } push{2.5f, kN};
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, &push);
    vkCmdDispatch(cb, (kN + 63) / 64, 1, 1);
    ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(cb));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    ASSERT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE));
    ASSERT_EQ(VK_SUCCESS, vkQueueWaitIdle(queue_));
    vkFreeCommandBuffers(dev_, pool_, 1, &cb);
    vkDestroyPipeline(dev_, pipe, nullptr);  // its code goes, so a later pipeline cannot share it in memory
    for (uint32_t i = 0; i < kN; ++i) {
      const float want = 2.5f * (float(i) * 0.25f) + (1.0f - float(i));  // exact in float: i * 0.625 + 1 - i
      ASSERT_EQ(data_[1][i], want) << "element " << i;
    }
  }

 private:
  VkDevice dev_;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkDescriptorPool dpool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkBuffer buf_[2] = {};
  VkDeviceMemory mem_[2] = {};
  float* data_[2] = {};
  VkCommandPool pool_ = VK_NULL_HANDLE;
};

class PipelineCacheData : public VkTest {
 protected:
  std::string stats_path_;
  VkDevice second_ = VK_NULL_HANDLE;

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    stats_path_ = ::testing::TempDir() + "mosaic_jit_stats_" + std::to_string(::getpid()) + ".txt";
    std::remove(stats_path_.c_str());
    setenv("MOSAIC_JIT_STATS", stats_path_.c_str(), 1);
    setenv("MOSAIC_SHADER_CACHE_DISABLE", "1", 1);  // the on-disk cache would turn compiles into links
    // A second device on the same physical device: another VkDevice, as another process would have.
    float prio = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO, nullptr, 0, 0, 1, &prio};
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.maintenance4 = VK_TRUE;  // glslang writes LocalSizeId
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f13};
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &second_));
  }
  void TearDown() override {
    unsetenv("MOSAIC_JIT_STATS");
    std::remove(stats_path_.c_str());
    if (second_) vkDestroyDevice(second_, nullptr);
    VkTest::TearDown();
  }

  // Lines of the stats file since the last call: {compiles, links of cached code}.
  std::pair<int, int> take_counts() {
    std::ifstream f(stats_path_);
    int compiles = 0, links = 0;
    for (std::string line; std::getline(f, line);) {
      compiles += line.find(" insts: IR ") != std::string::npos;
      links += line.find("linked from a pipeline cache") != std::string::npos;
    }
    f.close();
    std::remove(stats_path_.c_str());
    return {compiles, links};
  }

  std::vector<uint8_t> data_of(VkDevice d, VkPipelineCache c) {
    size_t size = 0;
    EXPECT_EQ(VK_SUCCESS, vkGetPipelineCacheData(d, c, &size, nullptr));
    std::vector<uint8_t> data(size);
    EXPECT_EQ(VK_SUCCESS, vkGetPipelineCacheData(d, c, &size, data.data()));
    EXPECT_EQ(size, data.size());
    return data;
  }

  VkPipelineCache cache_from(VkDevice d, const std::vector<uint8_t>& data) {
    VkPipelineCacheCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO, nullptr, 0, data.size(), data.data()};
    VkPipelineCache c = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreatePipelineCache(d, &ci, nullptr, &c));
    return c;
  }

  // The cache data of `device_` after compiling saxpy into an empty cache.
  std::vector<uint8_t> filled_data(double* ms = nullptr) {
    Saxpy s(device_);
    VkPipelineCache c = cache_from(device_, {});
    s.run(c, ms);
    std::vector<uint8_t> data = data_of(device_, c);
    vkDestroyPipelineCache(device_, c, nullptr);
    EXPECT_EQ(take_counts(), std::make_pair(jit_backend() ? 1 : 0, 0));
    return data;
  }
};

}  // namespace

TEST_F(PipelineCacheData, HeaderIdentifiesTheDevice) {
  std::vector<uint8_t> data = filled_data();
  ASSERT_GE(data.size(), sizeof(VkPipelineCacheHeaderVersionOne));
  VkPipelineCacheHeaderVersionOne h;
  std::memcpy(&h, data.data(), sizeof(h));
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(physical_, &p);
  EXPECT_EQ(h.headerSize, sizeof(h));
  EXPECT_EQ(h.headerVersion, VK_PIPELINE_CACHE_HEADER_VERSION_ONE);
  EXPECT_EQ(h.vendorID, p.vendorID);
  EXPECT_EQ(h.deviceID, p.deviceID);
  EXPECT_EQ(std::memcmp(h.pipelineCacheUUID, p.pipelineCacheUUID, VK_UUID_SIZE), 0);
  if (jit_backend()) {
    EXPECT_GT(data.size(), sizeof(h) + 1024) << "no machine code in the data";
  }
  // A buffer too small for the header gets nothing; a buffer too small for
  // the entries gets the header and VK_INCOMPLETE.
  VkPipelineCache c = cache_from(device_, data);
  std::vector<uint8_t> part(data.size(), 0);
  size_t size = sizeof(h) - 1;
  EXPECT_EQ(VK_INCOMPLETE, vkGetPipelineCacheData(device_, c, &size, part.data()));
  EXPECT_EQ(size, 0u);
  if (data.size() > sizeof(h) + 64) {
    size = data.size() - 1;
    EXPECT_EQ(VK_INCOMPLETE, vkGetPipelineCacheData(device_, c, &size, part.data()));
    EXPECT_GE(size, sizeof(h));
    EXPECT_LT(size, data.size());
    EXPECT_EQ(std::memcmp(part.data(), data.data(), sizeof(h)), 0);
  }
  vkDestroyPipelineCache(device_, c, nullptr);
}

TEST_F(PipelineCacheData, RoundTripToAnotherDeviceNeedsNoCompile) {
  double cold = 0, warm = 0, none = 0;
  std::vector<uint8_t> data = filled_data(&cold);
  {
    Saxpy s(second_);
    VkPipelineCache c = cache_from(second_, data);
    s.run(c, &warm);  // the results are checked inside
    EXPECT_EQ(take_counts(), std::make_pair(0, jit_backend() ? 1 : 0)) << "{compiles, links}";
    // Its data holds the same entries.
    EXPECT_EQ(data_of(second_, c).size(), data.size());
    vkDestroyPipelineCache(second_, c, nullptr);
    s.run(VK_NULL_HANDLE, &none);  // without a cache: compiled at the first dispatch
    EXPECT_EQ(take_counts(), std::make_pair(jit_backend() ? 1 : 0, 0));
  }
  std::printf("saxpy pipeline creation: empty cache %.2f ms (compiles), filled cache %.2f ms (links), "
              "no cache %.2f ms (compiles at the first dispatch)\n", cold, warm, none);
}

// A compute shader with a barrier has machine code too (a coroutine per SIMD
// group): it is kept, and linked on another device without compiling.
TEST_F(PipelineCacheData, BarrierShaderRoundTripNeedsNoCompile) {
  std::vector<uint8_t> data;
  {
    Saxpy s(device_, "saxpy_shared");
    VkPipelineCache c = cache_from(device_, {});
    s.run(c);
    data = data_of(device_, c);
    vkDestroyPipelineCache(device_, c, nullptr);
    EXPECT_EQ(take_counts(), std::make_pair(jit_backend() ? 1 : 0, 0)) << "{compiles, links}";
  }
  if (jit_backend()) {
    EXPECT_GT(data.size(), sizeof(VkPipelineCacheHeaderVersionOne) + 1024) << "no machine code";
  }
  Saxpy s(second_, "saxpy_shared");
  VkPipelineCache c = cache_from(second_, data);
  s.run(c);  // the results are checked inside
  EXPECT_EQ(take_counts(), std::make_pair(0, jit_backend() ? 1 : 0)) << "{compiles, links}";
  vkDestroyPipelineCache(second_, c, nullptr);
}

TEST_F(PipelineCacheData, MergedCachesCarryTheCode) {
  std::vector<uint8_t> data = filled_data();
  Saxpy s(second_);
  VkPipelineCache src = cache_from(second_, data), dst = cache_from(second_, {});
  ASSERT_EQ(VK_SUCCESS, vkMergePipelineCaches(second_, dst, 1, &src));
  vkDestroyPipelineCache(second_, src, nullptr);
  EXPECT_EQ(data_of(second_, dst).size(), data.size());
  s.run(dst);
  EXPECT_EQ(take_counts(), std::make_pair(0, jit_backend() ? 1 : 0)) << "{compiles, links}";
  vkDestroyPipelineCache(second_, dst, nullptr);
}

// Every kind of bad data is ignored: the cache starts empty, the pipeline is
// compiled and computes the right results.
TEST_F(PipelineCacheData, BadDataIsIgnored) {
  const std::vector<uint8_t> good = filled_data();
  ASSERT_GE(good.size(), sizeof(VkPipelineCacheHeaderVersionOne));
  std::vector<std::pair<const char*, std::vector<uint8_t>>> bad;
  bad.push_back({"10 bytes of header", std::vector<uint8_t>(good.begin(), good.begin() + 10)});
  auto flipped = [&](size_t at) {
    std::vector<uint8_t> d = good;
    d[at] ^= 0x5a;
    return d;
  };
  bad.push_back({"another pipelineCacheUUID", flipped(16 + 3)});
  bad.push_back({"another vendorID", flipped(8)});
  bad.push_back({"wrong headerSize", flipped(0)});
  if (good.size() > 200) {
    bad.push_back({"a corrupt byte in the machine code", flipped(good.size() / 2)});
    bad.push_back({"truncated entries", std::vector<uint8_t>(good.begin(), good.end() - 7)});
    bad.push_back({"a corrupt entry count", flipped(32 + 12)});
  }
  std::vector<uint8_t> noise(4096);
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = uint8_t(i * 2654435761u >> 13);
  bad.push_back({"noise", noise});
  Saxpy s(second_);
  for (const auto& [what, data] : bad) {
    VkPipelineCache c = cache_from(second_, data);
    s.run(c);
    EXPECT_EQ(take_counts(), std::make_pair(jit_backend() ? 1 : 0, 0)) << what << ": {compiles, links}";
    vkDestroyPipelineCache(second_, c, nullptr);
  }
}
