// Compute pipelines through the loader: descriptors (plain, dynamic, templates,
// copies), push constants, specialization constants, shared memory with
// barriers, DispatchBase and DispatchIndirect. Results are checked against
// values computed here in C++; bad SPIR-V must give an error.
#include <fstream>
#include <iterator>
#include <random>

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

class Compute : public VkTest {
 protected:
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_d_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;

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

  // Builds module, set layout (binding i has types[i]), pipeline and one set.
  void build(const char* shader, std::vector<VkDescriptorType> types, uint32_t push_size = 0,
             const VkSpecializationInfo* spec = nullptr) {
    std::vector<uint32_t> code = load_spirv(shader);
    ASSERT_FALSE(code.empty()) << shader;
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4,
                                  code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &module_));
    std::vector<VkDescriptorSetLayoutBinding> b;
    std::vector<VkDescriptorPoolSize> sizes;
    for (uint32_t i = 0; i < types.size(); ++i) {
      b.push_back({i, types[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
      sizes.push_back({types[i], 1});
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
                  module_, "main", spec};
    cpci.layout = layout_;
    VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline_));
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1,
                                    uint32_t(sizes.size()), sizes.data()};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &pool_d_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_d_, 1,
                                     &set_layout_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set_));
  }

  void write_buffer(uint32_t binding, VkDescriptorType type, const TestBuffer& buf, VkDeviceSize offset = 0,
                    VkDeviceSize range = VK_WHOLE_SIZE) {
    VkDescriptorBufferInfo bi{buf.buffer, offset, range};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, binding, 0, 1, type, nullptr, &bi,
                           nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }

  // Records bind + push + dispatch(es) through `record`, then submits and waits.
  template <class F>
  void run(F record, const uint32_t* dynamic = nullptr, uint32_t dynamic_count = 0) {
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, dynamic_count, dynamic);
    record(cb);
    submit_and_wait(cb);
  }
};

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;

}  // namespace

TEST_F(Compute, SaxpyWithPushConstants) {
  const uint32_t n = 1000;  // not a multiple of the workgroup size: the guard matters
  TestBuffer x = make_buffer(n * 4, kStorage), y = make_buffer(n * 4 + 64, kStorage);
  std::vector<float> xs(n), ys(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> d(-100.0f, 100.0f);
  for (uint32_t i = 0; i < n; ++i) xs[i] = d(rng), ys[i] = d(rng);
  std::memcpy(x.data, xs.data(), n * 4);
  std::memcpy(y.data, ys.data(), n * 4);
  const float sentinel = 12345.0f;
  for (int i = 0; i < 16; ++i) std::memcpy(y.data + n * 4 + i * 4, &sentinel, 4);
  build("saxpy", {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 8);
  write_buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, x);
  write_buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, y);
  struct {
    float a;
    uint32_t n;
  } push{2.5f, n};
  run([&](VkCommandBuffer cb) {
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, &push);
    vkCmdDispatch(cb, (n + 63) / 64, 1, 1);
  });
  for (uint32_t i = 0; i < n; ++i) {
    float got;
    std::memcpy(&got, y.data + i * 4, 4);
    // No contraction: a*x is rounded before the add, exactly as here.
    volatile float prod = 2.5f * xs[i];
    ASSERT_EQ(got, prod + ys[i]) << "element " << i;
  }
  for (int i = 0; i < 16; ++i) {
    float got;
    std::memcpy(&got, y.data + n * 4 + i * 4, 4);
    ASSERT_EQ(got, sentinel) << "write past n";
  }
}

TEST_F(Compute, SharedMemoryReductionWithBarriers) {
  const uint32_t groups = 37;
  TestBuffer in = make_buffer(groups * 256 * 4, kStorage), out = make_buffer(groups * 4, kStorage);
  std::vector<uint32_t> v(groups * 256);
  std::mt19937 rng(3);
  for (auto& e : v) e = rng() % 100000;
  std::memcpy(in.data, v.data(), v.size() * 4);
  std::memset(out.data, 0xff, groups * 4);
  build("reduce", {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER});
  write_buffer(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, in);
  write_buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, out);
  run([&](VkCommandBuffer cb) { vkCmdDispatch(cb, groups, 1, 1); });
  for (uint32_t g = 0; g < groups; ++g) {
    uint32_t want = 0;
    for (uint32_t i = 0; i < 256; ++i) want += v[g * 256 + i];
    uint32_t got;
    std::memcpy(&got, out.data + g * 4, 4);
    EXPECT_EQ(got, want) << "group " << g;
  }
}

// Built-ins over a 3D grid with DispatchBase, local size and a constant from
// specialization, and a uniform buffer.
TEST_F(Compute, BuiltinsSpecConstantsAndDispatchBase) {
  const uint32_t lx = 3, scale = 5, base[3] = {1, 2, 0}, count[3] = {2, 3, 2};
  uint32_t spec_data[2] = {lx, scale};
  VkSpecializationMapEntry entries[2] = {{0, 0, 4}, {1, 4, 4}};
  VkSpecializationInfo spec{2, entries, 8, spec_data};
  build("ids", {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 0, &spec);
  TestBuffer u = make_buffer(256, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  uint32_t ubase = 1000;
  std::memcpy(u.data, &ubase, 4);
  // gl_NumWorkGroups is the dispatched count; global ids include the base.
  const uint32_t gnx = count[0] * lx, gny = count[1] * 2;
  const uint32_t records = (base[0] + count[0]) * lx * (base[1] + count[1]) * 2 * (base[2] + count[2]) * 4;
  TestBuffer out = make_buffer(uint64_t(records) * 16, kStorage);
  std::memset(out.data, 0xee, out.size);
  write_buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, u);
  write_buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, out);
  // vkCmdDispatchBase needs VK_PIPELINE_CREATE_DISPATCH_BASE_BIT on the pipeline:
  // rebuild with it.
  vkDestroyPipeline(device_, pipeline_, nullptr);
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.flags = VK_PIPELINE_CREATE_DISPATCH_BASE_BIT;
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                module_, "main", &spec};
  cpci.layout = layout_;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline_));
  run([&](VkCommandBuffer cb) { vkCmdDispatchBase(cb, base[0], base[1], base[2], count[0], count[1], count[2]); });
  uint32_t seen = 0;
  for (uint32_t gz = base[2]; gz < base[2] + count[2]; ++gz)
    for (uint32_t gy = base[1]; gy < base[1] + count[1]; ++gy)
      for (uint32_t gx = base[0]; gx < base[0] + count[0]; ++gx)
        for (uint32_t ly = 0; ly < 2; ++ly)
          for (uint32_t lxi = 0; lxi < lx; ++lxi) {
            uint32_t x = gx * lx + lxi, y = gy * 2 + ly, z = gz;
            uint32_t idx = x + gnx * (y + gny * z);
            ASSERT_LT(uint64_t(idx) * 16 + 16, out.size);
            uint32_t rec[4];
            std::memcpy(rec, out.data + uint64_t(idx) * 16, 16);
            EXPECT_EQ(rec[0], gx);
            EXPECT_EQ(rec[1], gy);
            EXPECT_EQ(rec[2], gz);
            EXPECT_EQ(rec[3], ubase + scale * (ly * lx + lxi));
            ++seen;
          }
  EXPECT_EQ(seen, count[0] * count[1] * count[2] * lx * 2);
}

TEST_F(Compute, DynamicOffsetsAndIndirectDispatch) {
  build("dynamic", {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC});
  TestBuffer u = make_buffer(1024, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
  TestBuffer o = make_buffer(1024, kStorage);
  TestBuffer ind = make_buffer(64, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  for (uint32_t i = 0; i < 256; ++i) std::memcpy(u.data + i * 4, &i, 4);
  std::memset(o.data, 0, 1024);
  VkDispatchIndirectCommand cmd{1, 1, 1};
  std::memcpy(ind.data + 16, &cmd, sizeof(cmd));
  write_buffer(0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, u, 0, 16);
  write_buffer(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, o, 0, 16);
  const uint32_t offsets[2] = {256, 512};  // uniform words 64..67 -> storage words 128..131
  run([&](VkCommandBuffer cb) { vkCmdDispatchIndirect(cb, ind.buffer, 16); }, offsets, 2);
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t got;
    std::memcpy(&got, o.data + i * 4, 4);
    uint32_t want = (i >= 128 && i < 132) ? (64 + (i - 128)) * 3 + 1 : 0;
    ASSERT_EQ(got, want) << "word " << i;
  }
}

TEST_F(Compute, UpdateTemplateAndCopy) {
  build("saxpy", {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, 8);
  TestBuffer x = make_buffer(256, kStorage), y = make_buffer(256, kStorage);
  for (uint32_t i = 0; i < 64; ++i) {
    float fx = float(i), fy = 1.0f;
    std::memcpy(x.data + i * 4, &fx, 4);
    std::memcpy(y.data + i * 4, &fy, 4);
  }
  // Binding 0 by template, binding 1 by copying from a second set.
  VkDescriptorBufferInfo infos[1] = {{x.buffer, 0, VK_WHOLE_SIZE}};
  VkDescriptorUpdateTemplateEntry e{0, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 0, sizeof(VkDescriptorBufferInfo)};
  VkDescriptorUpdateTemplateCreateInfo tci{VK_STRUCTURE_TYPE_DESCRIPTOR_UPDATE_TEMPLATE_CREATE_INFO};
  tci.descriptorUpdateEntryCount = 1;
  tci.pDescriptorUpdateEntries = &e;
  tci.templateType = VK_DESCRIPTOR_UPDATE_TEMPLATE_TYPE_DESCRIPTOR_SET;
  tci.descriptorSetLayout = set_layout_;
  VkDescriptorUpdateTemplate tmpl;
  VK_CHECK(vkCreateDescriptorUpdateTemplate(device_, &tci, nullptr, &tmpl));
  vkUpdateDescriptorSetWithTemplate(device_, set_, tmpl, infos);
  vkDestroyDescriptorUpdateTemplate(device_, tmpl, nullptr);

  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
  VkDescriptorPool pool2;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &pool2));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool2, 1, &set_layout_};
  VkDescriptorSet other;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &other));
  VkDescriptorBufferInfo ybi{y.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, other, 1, 0, 1,
                         VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &ybi, nullptr};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  VkCopyDescriptorSet c{VK_STRUCTURE_TYPE_COPY_DESCRIPTOR_SET, nullptr, other, 1, 0, set_, 1, 0, 1};
  vkUpdateDescriptorSets(device_, 0, nullptr, 1, &c);
  // A pool of one set has none left.
  VkDescriptorSet none = VK_NULL_HANDLE;
  EXPECT_EQ(VK_ERROR_OUT_OF_POOL_MEMORY, vkAllocateDescriptorSets(device_, &dsai, &none));
  struct {
    float a;
    uint32_t n;
  } push{-2.0f, 64};
  run([&](VkCommandBuffer cb) {
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, &push);
    vkCmdDispatch(cb, 1, 1, 1);
  });
  for (uint32_t i = 0; i < 64; ++i) {
    float got;
    std::memcpy(&got, y.data + i * 4, 4);
    ASSERT_EQ(got, -2.0f * float(i) + 1.0f) << i;
  }
  vkDestroyDescriptorPool(device_, pool2, nullptr);
}

class ComputeNoLayers : public VkTest {
 protected:
  ComputeNoLayers() { use_validation_ = false; }  // the layer rejects bad SPIR-V before Mosaic sees it
};

TEST_F(ComputeNoLayers, BadSpirvIsRejected) {
  std::vector<uint32_t> good = load_spirv("saxpy");
  ASSERT_GT(good.size(), 20u);
  std::mt19937 rng(11);
  auto try_module = [&](const std::vector<uint32_t>& words) {
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, words.size() * 4,
                                words.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    VkResult r = vkCreateShaderModule(device_, &ci, nullptr, &m);
    if (r == VK_SUCCESS) vkDestroyShaderModule(device_, m, nullptr);
    return r;
  };
  EXPECT_EQ(VK_SUCCESS, try_module(good));
  // Truncations, all of them invalid.
  for (size_t len : {size_t(1), size_t(4), size_t(5), good.size() / 2, good.size() - 1}) {
    std::vector<uint32_t> t(good.begin(), good.begin() + long(len));
    EXPECT_NE(VK_SUCCESS, try_module(t)) << "truncated to " << len << " words";
  }
  // Random words.
  for (int i = 0; i < 50; ++i) {
    std::vector<uint32_t> r(5 + rng() % 200);
    for (auto& w : r) w = rng();
    if (i % 2) r[0] = 0x07230203;  // with a valid magic number
    EXPECT_NE(VK_SUCCESS, try_module(r));
  }
  // Corrupted modules may be valid by chance; they must just not crash, and
  // must not crash at pipeline creation either.
  for (int i = 0; i < 100; ++i) {
    std::vector<uint32_t> c = good;
    for (int k = 0; k < 3; ++k) c[5 + rng() % (c.size() - 5)] ^= 1u << (rng() % 32);
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, c.size() * 4, c.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    if (vkCreateShaderModule(device_, &ci, nullptr, &m) != VK_SUCCESS) continue;
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    VkPipelineLayout layout;
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, m,
                  "main", nullptr};
    cpci.layout = layout;
    VkPipeline p = VK_NULL_HANDLE;
    if (vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &p) == VK_SUCCESS)
      vkDestroyPipeline(device_, p, nullptr);
    vkDestroyPipelineLayout(device_, layout, nullptr);
    vkDestroyShaderModule(device_, m, nullptr);
  }
}
