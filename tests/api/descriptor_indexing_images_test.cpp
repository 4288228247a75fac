// Descriptor indexing over the image-like descriptor types (Vulkan 1.2),
// through the loader with the validation layer on: compute kernels whose
// invocations each pick their own storage image, uniform texel buffer and
// storage texel buffer (non-uniform indices: the lanes of one SIMD group name
// different descriptors) for loads, stores, atomics and size queries; a
// fragment shader reading an array of input attachments with a per-pixel
// index; descriptors written after the set was bound (update after bind, also
// for inline uniform blocks) and while a command buffer is pending
// (update-unused-while-pending); partially bound arrays with holes and a
// variable-count runtime array; implicit LOD with a quad's lanes on different
// textures (quadDivergentImplicitLod). Expected values are computed here from
// the contents the test uploads.
#include <algorithm>
#include <array>

#include "api/graphics_util.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

constexpr uint32_t kInvocations = 16;
constexpr VkDescriptorBindingFlags kUab = VK_DESCRIPTOR_BINDING_UPDATE_AFTER_BIND_BIT;
constexpr VkDescriptorBindingFlags kPartial = VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT;

uint32_t word(const TestBuffer& b, size_t i) {
  uint32_t v;
  std::memcpy(&v, b.data + i * 4, 4);
  return v;
}

// A compute pipeline, its one set layout and one set from its own pool.
struct Kernel {
  VkDescriptorSetLayout dsl = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkShaderModule module = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

class DescriptorIndexingTypes : public VkTest {
 protected:
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES, &f12_};
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13_};
  std::vector<Kernel> kernels_;
  std::vector<VkImageView> views_;
  std::vector<VkBufferView> buffer_views_;

  DescriptorIndexingTypes() {
    f2_.features.shaderStorageImageArrayDynamicIndexing = VK_TRUE;
    f2_.features.shaderSampledImageArrayDynamicIndexing = VK_TRUE;
    f12_.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
    f12_.shaderInputAttachmentArrayDynamicIndexing = VK_TRUE;
    f12_.shaderUniformTexelBufferArrayDynamicIndexing = VK_TRUE;
    f12_.shaderStorageTexelBufferArrayDynamicIndexing = VK_TRUE;
    f12_.shaderStorageImageArrayNonUniformIndexing = VK_TRUE;
    f12_.shaderInputAttachmentArrayNonUniformIndexing = VK_TRUE;
    f12_.shaderUniformTexelBufferArrayNonUniformIndexing = VK_TRUE;
    f12_.shaderStorageTexelBufferArrayNonUniformIndexing = VK_TRUE;
    f12_.descriptorBindingStorageImageUpdateAfterBind = VK_TRUE;
    f12_.descriptorBindingUniformTexelBufferUpdateAfterBind = VK_TRUE;
    f12_.descriptorBindingStorageTexelBufferUpdateAfterBind = VK_TRUE;
    f12_.descriptorBindingUpdateUnusedWhilePending = VK_TRUE;
    f12_.descriptorBindingPartiallyBound = VK_TRUE;
    f12_.descriptorBindingVariableDescriptorCount = VK_TRUE;
    f12_.runtimeDescriptorArray = VK_TRUE;
    f12_.descriptorIndexing = VK_TRUE;
    f12_.timelineSemaphore = VK_TRUE;
    f13_.inlineUniformBlock = VK_TRUE;
    f13_.descriptorBindingInlineUniformBlockUpdateAfterBind = VK_TRUE;
    f13_.maintenance4 = VK_TRUE;  // glslang's LocalSizeId
    f13_.dynamicRendering = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (const Kernel& k : kernels_) {
        vkDestroyDescriptorPool(device_, k.pool, nullptr);
        vkDestroyPipeline(device_, k.pipeline, nullptr);
        vkDestroyShaderModule(device_, k.module, nullptr);
        vkDestroyPipelineLayout(device_, k.layout, nullptr);
        vkDestroyDescriptorSetLayout(device_, k.dsl, nullptr);
      }
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
      for (VkBufferView v : buffer_views_) vkDestroyBufferView(device_, v, nullptr);
    }
    VkTest::TearDown();
  }

  // Binding i of the layout is bindings[i] with flags[i]; `variable` is the
  // element count of the last binding when it has the variable-count flag.
  Kernel& make_kernel(const char* shader, const std::vector<VkDescriptorSetLayoutBinding>& bindings,
                      const std::vector<VkDescriptorBindingFlags>& flags, uint32_t variable = 0) {
    Kernel& k = kernels_.emplace_back();
    bool uab = false;
    std::vector<VkDescriptorPoolSize> sizes;
    for (size_t i = 0; i < bindings.size(); ++i) {
      uab = uab || (flags[i] & kUab);
      sizes.push_back({bindings[i].descriptorType, bindings[i].descriptorCount});
    }
    VkDescriptorSetLayoutBindingFlagsCreateInfo fci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO,
                                                    nullptr, uint32_t(flags.size()), flags.data()};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, &fci,
                                          uab ? VkDescriptorSetLayoutCreateFlags(
                                                    VK_DESCRIPTOR_SET_LAYOUT_CREATE_UPDATE_AFTER_BIND_POOL_BIT)
                                              : 0,
                                          uint32_t(bindings.size()), bindings.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &k.dsl));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &k.dsl, 0, nullptr};
    EXPECT_EQ(VK_SUCCESS, vkCreatePipelineLayout(device_, &plci, nullptr, &k.layout));
    std::vector<uint32_t> code = mosaic_test::load_spirv(shader);
    EXPECT_FALSE(code.empty()) << shader;
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4,
                                  code.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &smci, nullptr, &k.module));
    VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                  k.module, "main", nullptr};
    cpci.layout = k.layout;
    EXPECT_EQ(VK_SUCCESS, vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &k.pipeline));
    VkDescriptorPoolInlineUniformBlockCreateInfo inline_info{
        VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_INLINE_UNIFORM_BLOCK_CREATE_INFO, nullptr, uint32_t(bindings.size())};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, &inline_info,
                                    uab ? VkDescriptorPoolCreateFlags(VK_DESCRIPTOR_POOL_CREATE_UPDATE_AFTER_BIND_BIT)
                                        : 0,
                                    1, uint32_t(sizes.size()), sizes.data()};
    EXPECT_EQ(VK_SUCCESS, vkCreateDescriptorPool(device_, &dpci, nullptr, &k.pool));
    VkDescriptorSetVariableDescriptorCountAllocateInfo vai{
        VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO, nullptr, 1, &variable};
    const bool has_variable = !flags.empty() && (flags.back() & VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT);
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, has_variable ? &vai : nullptr,
                                     k.pool, 1, &k.dsl};
    EXPECT_EQ(VK_SUCCESS, vkAllocateDescriptorSets(device_, &dsai, &k.set));
    return k;
  }

  // Records the kernel's dispatch of one workgroup (set bound first).
  VkCommandBuffer record_dispatch(const Kernel& k) {
    VkCommandBuffer cb = begin_commands();
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout, 0, 1, &k.set, 0, nullptr);
    vkCmdDispatch(cb, 1, 1, 1);
    return cb;
  }

  void write_buffer(VkDescriptorSet set, uint32_t binding, const TestBuffer& b) {
    VkDescriptorBufferInfo bi{b.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, binding, 0, 1,
                           VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &bi, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }
  void write_image(VkDescriptorSet set, uint32_t binding, uint32_t element, VkDescriptorType type, VkImageView v) {
    VkDescriptorImageInfo ii{VK_NULL_HANDLE, v, VK_IMAGE_LAYOUT_GENERAL};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, binding, element, 1, type, &ii,
                           nullptr, nullptr};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }
  void write_texel(VkDescriptorSet set, uint32_t binding, uint32_t element, VkDescriptorType type, VkBufferView v) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, binding, element, 1, type, nullptr,
                           nullptr, &v};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  }

  VkImageView view_of(const TestImage& img, VkFormat f) {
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
  // A R32_UINT texel buffer of `texels`, element j = first + j, and its view.
  VkBufferView texel_buffer(VkBufferUsageFlags usage, uint32_t texels, uint32_t first, TestBuffer* out) {
    *out = make_buffer(VkDeviceSize(texels) * 4, usage);
    for (uint32_t j = 0; j < texels; ++j) {
      uint32_t v = first + j;
      std::memcpy(out->data + j * 4, &v, 4);
    }
    VkBufferViewCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO, nullptr, 0, out->buffer,
                              VK_FORMAT_R32_UINT, 0, VK_WHOLE_SIZE};
    VkBufferView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateBufferView(device_, &ci, nullptr, &v));
    buffer_views_.push_back(v);
    return v;
  }
  // The texels of a GENERAL-layout image (w x h, 4 bytes each), copied to a buffer.
  std::vector<uint32_t> read_image(const TestImage& img, uint32_t w, uint32_t h) {
    TestBuffer b = make_buffer(VkDeviceSize(w) * h * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkCommandBuffer cb = begin_commands();
    VkBufferImageCopy r{};
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    r.imageExtent = {w, h, 1};
    vkCmdCopyImageToBuffer(cb, img.image, VK_IMAGE_LAYOUT_GENERAL, b.buffer, 1, &r);
    submit_and_wait(cb);
    std::vector<uint32_t> out(size_t(w) * h);
    std::memcpy(out.data(), b.data, out.size() * 4);
    return out;
  }

  void storage_images(VkDescriptorBindingFlags flags, bool pending);
};

// The values an atomic add returned to the invocations adding `adds` must
// chain from `initial` to `final` in some order: each return is the counter
// before that invocation's own addition.
void expect_add_chain(std::vector<std::pair<uint32_t, uint32_t>> returned_and_added, uint32_t initial,
                      uint32_t final) {
  std::sort(returned_and_added.begin(), returned_and_added.end());
  uint32_t at = initial;
  for (const auto& [ret, add] : returned_and_added) {
    EXPECT_EQ(ret, at);
    at = ret + add;
  }
  EXPECT_EQ(at, final);
}

}  // namespace

TEST_F(DescriptorIndexingTypes, DescriptorIndexingIsReported) {
  VkPhysicalDeviceDescriptorIndexingFeatures dif{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DESCRIPTOR_INDEXING_FEATURES};
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &dif};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &v12};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(v12.descriptorIndexing);
  // Every member of the extension's structure is on (all are implemented).
  const VkBool32* first = &dif.shaderInputAttachmentArrayDynamicIndexing;
  const VkBool32* last = &dif.runtimeDescriptorArray;
  for (const VkBool32* p = first; p <= last; ++p) EXPECT_TRUE(*p) << "member " << (p - first);
  EXPECT_TRUE(f2.features.shaderStorageImageArrayDynamicIndexing);
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, exts.data());
  EXPECT_TRUE(std::any_of(exts.begin(), exts.end(), [](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, VK_EXT_DESCRIPTOR_INDEXING_EXTENSION_NAME) == 0;
  }));
  VkPhysicalDeviceDescriptorIndexingProperties dip{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DESCRIPTOR_INDEXING_PROPERTIES};
  VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES, &dip};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p12};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  // Buffers are indexed per lane in one pass; image-like descriptors are
  // handled once per distinct descriptor of a SIMD group (not native).
  EXPECT_TRUE(dip.shaderUniformBufferArrayNonUniformIndexingNative);
  EXPECT_TRUE(dip.shaderStorageBufferArrayNonUniformIndexingNative);
  EXPECT_FALSE(dip.shaderSampledImageArrayNonUniformIndexingNative);
  EXPECT_FALSE(dip.shaderStorageImageArrayNonUniformIndexingNative);
  EXPECT_FALSE(dip.shaderInputAttachmentArrayNonUniformIndexingNative);
  EXPECT_EQ(dip.maxPerStageDescriptorUpdateAfterBindStorageImages, p12.maxPerStageDescriptorUpdateAfterBindStorageImages);
  EXPECT_EQ(dip.maxDescriptorSetUpdateAfterBindInputAttachments, p12.maxDescriptorSetUpdateAfterBindInputAttachments);
  EXPECT_GE(dip.maxUpdateAfterBindDescriptorsInAllPools, 500000u);
  EXPECT_GE(dip.maxPerStageDescriptorUpdateAfterBindStorageImages, 500000u);
  EXPECT_GE(dip.maxDescriptorSetUpdateAfterBindStorageImages, 500000u);
}

// Storage images [6]: 0..3 written (4 and 5 are holes no invocation uses).
// Image k is (16 + k) x 3: row 0 holds 1000k + x, row 1 0xdead0000 + x, texel
// (0, 2) the counter 5000k. With `pending`, the command buffer is submitted
// gated on a timeline semaphore and the unused elements 4 and 5 are written
// while it is pending; otherwise elements 0..3 are written after the bind.
void DescriptorIndexingTypes::storage_images(VkDescriptorBindingFlags flags, bool pending) {
  constexpr uint32_t kImages = 4, kSlots = 6, kH = 3;
  Kernel& k = make_kernel("bindless_storage_images",
                          {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
                           {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kSlots, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}},
                          {0, flags});
  std::vector<TestImage> imgs;
  std::vector<VkImageView> views;
  for (uint32_t i = 0; i < kImages + 2; ++i) {
    const uint32_t w = 16 + i;
    std::vector<uint32_t> texels(w * kH, 0);
    for (uint32_t x = 0; x < w; ++x) {
      texels[x] = 1000 * i + x;
      texels[w + x] = 0xdead0000u + x;
    }
    texels[2 * w] = 5000 * i;
    imgs.push_back(upload_image_2d(VK_FORMAT_R32_UINT, w, kH,
                                   VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, texels.data(),
                                   texels.size() * 4));
    views.push_back(view_of(imgs.back(), VK_FORMAT_R32_UINT));
  }
  TestBuffer o = make_buffer(kInvocations * 3 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::memset(o.data, 0, o.size);
  write_buffer(k.set, 0, o);
  auto write_used = [&] {
    for (uint32_t i = 0; i < kImages; ++i) write_image(k.set, 1, i, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, views[i]);
  };
  if (pending) write_used();
  VkCommandBuffer cb = record_dispatch(k);
  if (!pending) {
    write_used();  // update after bind: the dispatch must see these
    submit_and_wait(cb);
  } else {
    ASSERT_EQ(VK_SUCCESS, vkEndCommandBuffer(cb));
    VkSemaphoreTypeCreateInfo sti{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO, nullptr, VK_SEMAPHORE_TYPE_TIMELINE, 0};
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &sti};
    VkSemaphore sem;
    VK_CHECK(vkCreateSemaphore(device_, &sci, nullptr, &sem));
    const uint64_t one = 1;
    VkTimelineSemaphoreSubmitInfo tsi{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO, nullptr, 1, &one};
    const VkPipelineStageFlags stage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO, &tsi, 1, &sem, &stage, 1, &cb};
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence));
    VK_CHECK(vkQueueSubmit(queue_, 1, &si, fence));
    // Pending (waiting for the semaphore): elements 4 and 5 are not used by it.
    write_image(k.set, 1, 4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, views[5]);
    write_image(k.set, 1, 5, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, views[4]);
    EXPECT_EQ(VK_NOT_READY, vkGetFenceStatus(device_, fence));
    EXPECT_EQ(word(o, 2), 0u);  // it has not run yet
    VkSemaphoreSignalInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO, nullptr, sem, 1};
    VK_CHECK(vkSignalSemaphore(device_, &signal));
    VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
    vkDestroyFence(device_, fence, nullptr);
    vkDestroySemaphore(device_, sem, nullptr);
    vkFreeCommandBuffers(device_, pool_, 1, &cb);
  }

  std::vector<std::vector<std::pair<uint32_t, uint32_t>>> returns(kImages);
  std::vector<uint32_t> counter(kImages);
  for (uint32_t i = 0; i < kImages; ++i) counter[i] = 5000 * i;
  for (uint32_t i = 0; i < kInvocations; ++i) {
    const uint32_t img = (i * 3 + 1) % kImages;
    EXPECT_EQ(word(o, i * 3 + 0), 1000 * img + i) << i;
    EXPECT_EQ(word(o, i * 3 + 2), 16 + img) << i;
    returns[img].push_back({word(o, i * 3 + 1), i + 1});
    counter[img] += i + 1;
  }
  for (uint32_t img = 0; img < kImages + 2; ++img) {
    const uint32_t w = 16 + img;
    std::vector<uint32_t> t = read_image(imgs[img], w, kH);
    for (uint32_t x = 0; x < w; ++x) {
      EXPECT_EQ(t[x], 1000 * img + x) << img << " " << x;
      const bool stored = img < kImages && x < kInvocations && (x * 3 + 1) % kImages == img;
      EXPECT_EQ(t[w + x], stored ? x * 100 + img : 0xdead0000u + x) << img << " " << x;
    }
    EXPECT_EQ(t[2 * w], img < kImages ? counter[img] : 5000 * img) << img;
    if (img < kImages) expect_add_chain(returns[img], 5000 * img, counter[img]);
  }
}

TEST_F(DescriptorIndexingTypes, StorageImagesNonUniformUpdatedAfterBind) { storage_images(kUab | kPartial, false); }

TEST_F(DescriptorIndexingTypes, StorageImagesUnusedUpdatedWhilePending) {
  storage_images(VK_DESCRIPTOR_BINDING_UPDATE_UNUSED_WHILE_PENDING_BIT | kPartial, true);
}

// Uniform texel buffers [3] (buffer u: 32 + u texels, 300u + j) and a
// variable-count runtime array of storage texel buffers (5 of up to 8; 0, 2
// and 4 written, 1 and 3 holes; buffer s: 48 + s texels, 10000s + j, texel 40
// an OR counter from 0), all written after the bind.
TEST_F(DescriptorIndexingTypes, TexelBuffersNonUniformVariableCountUpdatedAfterBind) {
  constexpr uint32_t kUniform = 3, kStorageMax = 8, kStorageCount = 5;
  Kernel& k = make_kernel(
      "bindless_texel_buffers",
      {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
       {1, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kUniform, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
       {2, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, kStorageMax, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}},
      {0, kUab, kUab | kPartial | VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT}, kStorageCount);
  TestBuffer ub[kUniform], sb[kStorageCount];
  VkBufferView uv[kUniform], sv[kStorageCount];
  for (uint32_t u = 0; u < kUniform; ++u)
    uv[u] = texel_buffer(VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, 32 + u, 300 * u, &ub[u]);
  for (uint32_t s = 0; s < kStorageCount; s += 2) {
    sv[s] = texel_buffer(VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT, 48 + s, 10000 * s, &sb[s]);
    std::memset(sb[s].data + 40 * 4, 0, 4);
  }
  TestBuffer o = make_buffer(kInvocations * 5 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  write_buffer(k.set, 0, o);
  VkCommandBuffer cb = record_dispatch(k);
  for (uint32_t u = 0; u < kUniform; ++u) write_texel(k.set, 1, u, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, uv[u]);
  for (uint32_t s = 0; s < kStorageCount; s += 2)
    write_texel(k.set, 2, s, VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, sv[s]);
  submit_and_wait(cb);

  uint32_t bits[kStorageCount] = {};
  for (uint32_t i = 0; i < kInvocations; ++i) bits[(i % 3) * 2] |= 1u << i;
  for (uint32_t i = 0; i < kInvocations; ++i) {
    const uint32_t u = (i * 5 + 2) % kUniform, s = (i % 3) * 2;
    EXPECT_EQ(word(o, i * 5 + 0), 300 * u + i) << i;
    EXPECT_EQ(word(o, i * 5 + 1), 32 + u) << i;
    EXPECT_EQ(word(o, i * 5 + 2), 10000 * s + i) << i;
    const uint32_t before = word(o, i * 5 + 3);  // the counter before this invocation's own bit
    EXPECT_EQ(before & (1u << i), 0u) << i;
    EXPECT_EQ(before & ~bits[s], 0u) << i;
    EXPECT_EQ(word(o, i * 5 + 4), 48 + s) << i;
  }
  for (uint32_t s = 0; s < kStorageCount; s += 2) {
    for (uint32_t j = 0; j < 48 + s; ++j) {
      uint32_t want = 10000 * s + j;
      if (j >= 16 && j < 16 + kInvocations && ((j - 16) % 3) * 2 == s) want = (j - 16) * 7 + s;
      if (j == 40) want = bits[s];
      EXPECT_EQ(word(sb[s], j), want) << s << " " << j;
    }
  }
  for (uint32_t u = 0; u < kUniform; ++u)
    for (uint32_t j = 0; j < 32 + u; ++j) EXPECT_EQ(word(ub[u], j), 300 * u + j);
}

// An inline uniform block with the update-after-bind flag, written after the
// bind: the dispatch reads the new bytes.
TEST_F(DescriptorIndexingTypes, InlineUniformBlockUpdatedAfterBind) {
  Kernel& k = make_kernel("inline_block_uab",
                          {{0, VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, 16, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
                           {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}},
                          {kUab, 0});
  TestBuffer o = make_buffer(16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  write_buffer(k.set, 1, o);
  const uint32_t v[4] = {11, 22, 33, 44};
  VkWriteDescriptorSetInlineUniformBlock data{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_INLINE_UNIFORM_BLOCK, nullptr, 16,
                                              v};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, &data, k.set, 0, 0, 16,
                         VK_DESCRIPTOR_TYPE_INLINE_UNIFORM_BLOCK, nullptr, nullptr, nullptr};
  VkCommandBuffer cb = record_dispatch(k);
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
  submit_and_wait(cb);
  for (uint32_t i = 0; i < 4; ++i) EXPECT_EQ(word(o, i), v[i]);
}

// One subpass with 3 input attachments (32x32 RGBA8, attachment a at (x, y)
// holding (7x + a, 5y + 3a, 40 + 70a, 255 - a)) read through an array of
// subpassInput with the per-pixel index (x + 2y) % 3 into a colour attachment.
TEST_F(DescriptorIndexingTypes, InputAttachmentArrayNonUniformIndex) {
  constexpr uint32_t kSize = 32, kInputs = 3;
  constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;
  auto texel = [](uint32_t a, uint32_t x, uint32_t y) {
    return std::array<uint8_t, 4>{uint8_t(7 * x + a), uint8_t(5 * y + 3 * a), uint8_t(40 + 70 * a), uint8_t(255 - a)};
  };
  VkImageView views[kInputs + 1];
  for (uint32_t a = 0; a < kInputs; ++a) {
    std::vector<uint8_t> bytes(kSize * kSize * 4);
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x) std::memcpy(&bytes[(y * kSize + x) * 4], texel(a, x, y).data(), 4);
    TestImage img = upload_image_2d(kFormat, kSize, kSize, VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT, bytes.data(),
                                    bytes.size());
    views[a] = view_of(img, kFormat);
  }
  TestImage out = make_image_2d(kFormat, kSize, kSize,
                                VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  views[kInputs] = view_of(out, kFormat);

  VkAttachmentDescription in_att{0, kFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_LOAD,
                                 VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                 VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL};
  VkAttachmentDescription out_att{0, kFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                                  VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                  VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
                                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
  VkAttachmentDescription atts[kInputs + 1] = {in_att, in_att, in_att, out_att};
  VkAttachmentReference in_refs[kInputs] = {
      {0, VK_IMAGE_LAYOUT_GENERAL}, {1, VK_IMAGE_LAYOUT_GENERAL}, {2, VK_IMAGE_LAYOUT_GENERAL}};
  VkAttachmentReference out_ref{kInputs, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, kInputs, in_refs, 1, &out_ref, nullptr, nullptr, 0,
                           nullptr};
  VkSubpassDependency dep{0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                          VK_ACCESS_TRANSFER_READ_BIT, 0};
  VkRenderPassCreateInfo rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, nullptr, 0, kInputs + 1, atts, 1, &sub, 1,
                              &dep};
  VkRenderPass pass;
  VK_CHECK(vkCreateRenderPass(device_, &rpci, nullptr, &pass));
  VkFramebufferCreateInfo fbci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, kInputs + 1, views, kSize,
                               kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fbci, nullptr, &fb));

  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, kInputs, VK_SHADER_STAGE_FRAGMENT_BIT,
                                 nullptr};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkShaderModule modules[2];
  const char* names[2] = {"fullscreen.vert", "input_array.frag"};
  for (int i = 0; i < 2; ++i) {
    std::vector<uint32_t> code = mosaic_test::load_spirv(names[i]);
    ASSERT_FALSE(code.empty()) << names[i];
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &modules[i]));
  }
  VkPipeline pipeline = mosaic_test::make_vertexless_pipeline(device_, modules[0], modules[1], layout, kSize, pass, 0);
  ASSERT_NE(pipeline, VK_NULL_HANDLE);
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, kInputs};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
  VkDescriptorPool dp;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dp));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dp, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  for (uint32_t a = 0; a < kInputs; ++a) write_image(set, 0, a, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, views[a]);

  TestBuffer result = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandBuffer cb = begin_commands();
  VkClearValue clears[kInputs + 1] = {};
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, {{0, 0}, {kSize, kSize}},
                           kInputs + 1, clears};
  vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
  vkCmdDraw(cb, 3, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
  vkCmdCopyImageToBuffer(cb, out.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, result.buffer, 1, &region);
  submit_and_wait(cb);

  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const std::array<uint8_t, 4> want = texel((x + 2 * y) % kInputs, x, y);
      const uint8_t* px = result.data + (y * kSize + x) * 4;
      for (int c = 0; c < 4; ++c) ASSERT_EQ(px[c], want[c]) << "pixel " << x << "," << y << " channel " << c;
    }
  vkDestroyDescriptorPool(device_, dp, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  for (VkShaderModule m : modules) vkDestroyShaderModule(device_, m, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// quadDivergentImplicitLod: on a 32x32 target, uv = FragCoord / 32 moves
// 1/32 per pixel, so texture k (64 << k texels square, nearest filtering and
// mip selection) is sampled at lambda = log2((64 << k) / 32) = 1 + k, whose
// level holds its own colour. Pixels alternate between the two textures in a
// checkerboard, so every quad's derivatives come from lanes of both.
TEST_F(DescriptorIndexingTypes, QuadDivergentImplicitLod) {
  constexpr uint32_t kSize = 32;
  constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;
  VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p12};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_TRUE(p12.quadDivergentImplicitLod);
  auto level_colour = [](uint32_t k, uint32_t level) {
    return std::array<uint8_t, 4>{uint8_t(30 * level + 100 * k), uint8_t(10 + k), uint8_t(200 - 20 * level), 255};
  };
  VkImageView tex_views[2];
  VkCommandBuffer cb = begin_commands();
  for (uint32_t k = 0; k < 2; ++k) {
    const uint32_t size = 64u << k, levels = 7 + k;
    TestImage img = make_image_2d(kFormat, size, size, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                  levels);
    VkImageMemoryBarrier ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    ib.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    ib.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    ib.newLayout = VK_IMAGE_LAYOUT_GENERAL;
    ib.srcQueueFamilyIndex = ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    ib.image = img.image;
    ib.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 1};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &ib);
    for (uint32_t l = 0; l < levels; ++l) {
      const std::array<uint8_t, 4> c = level_colour(k, l);
      VkClearColorValue v{{c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, c[3] / 255.0f}};
      VkImageSubresourceRange r{VK_IMAGE_ASPECT_COLOR_BIT, l, 1, 0, 1};
      vkCmdClearColorImage(cb, img.image, VK_IMAGE_LAYOUT_GENERAL, &v, 1, &r);
    }
    ib.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    ib.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    ib.oldLayout = ib.newLayout = VK_IMAGE_LAYOUT_GENERAL;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &ib);
    VkImageViewCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    ci.image = img.image;
    ci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    ci.format = kFormat;
    ci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &ci, nullptr, &tex_views[k]));
    views_.push_back(tex_views[k]);
  }
  submit_and_wait(cb);
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;  // NEAREST filters too (zero-initialised)
  sci.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler;
  VK_CHECK(vkCreateSampler(device_, &sci, nullptr, &sampler));

  VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 0, nullptr};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkShaderModule modules[2];
  const char* names[2] = {"fullscreen.vert", "quad_divergent_lod.frag"};
  for (int i = 0; i < 2; ++i) {
    std::vector<uint32_t> code = mosaic_test::load_spirv(names[i]);
    ASSERT_FALSE(code.empty()) << names[i];
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &modules[i]));
  }
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = 1;
  ri.pColorAttachmentFormats = &kFormat;
  VkPipeline pipeline =
      mosaic_test::make_vertexless_pipeline(device_, modules[0], modules[1], layout, kSize, VK_NULL_HANDLE, 0, &ri);
  ASSERT_NE(pipeline, VK_NULL_HANDLE);
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
  VkDescriptorPool dp;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dp));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dp, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  VkDescriptorImageInfo ii[2] = {{sampler, tex_views[0], VK_IMAGE_LAYOUT_GENERAL},
                                 {sampler, tex_views[1], VK_IMAGE_LAYOUT_GENERAL}};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 2,
                         VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, ii, nullptr, nullptr};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);

  TestImage target = make_image_2d(kFormat, kSize, kSize,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  VkImageView target_view = view_of(target, kFormat);
  TestBuffer result = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  cb = begin_commands();
  mosaic_test::begin_color_rendering(cb, target.image, target_view, kSize);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
  vkCmdDraw(cb, 3, 1, 0, 0);
  mosaic_test::end_color_rendering(cb, target.image);
  VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
  vkCmdCopyImageToBuffer(cb, target.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, result.buffer, 1, &region);
  submit_and_wait(cb);

  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const uint32_t k = (x ^ y) & 1u;
      const std::array<uint8_t, 4> want = level_colour(k, 1 + k);
      const uint8_t* px = result.data + (y * kSize + x) * 4;
      for (int c = 0; c < 4; ++c) ASSERT_EQ(px[c], want[c]) << "pixel " << x << "," << y << " channel " << c;
    }
  vkDestroyDescriptorPool(device_, dp, nullptr);
  vkDestroyPipeline(device_, pipeline, nullptr);
  for (VkShaderModule m : modules) vkDestroyShaderModule(device_, m, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroySampler(device_, sampler, nullptr);
}
