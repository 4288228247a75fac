// The Vulkan 1.3 specification's "Feature Requirements" (features every 1.3
// implementation must support, with their conditions) and "Limit Requirements"
// (the minimum or maximum each limit must reach), checked against what Mosaic
// reports. What Mosaic does not meet yet is listed in kKnownMissing, one line
// each with the reason: a requirement outside the set that is not met fails,
// and so does one inside the set that is now met, so the set only shrinks.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "api/vk_fixture.h"
#include "raster/draw.h"

using namespace mosaic_test;

namespace {

// Everything the requirements are stated in.
struct Caps {
  VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceProperties2 p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  VkPhysicalDeviceVulkan11Properties p11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
  VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
  VkPhysicalDeviceVulkan13Properties p13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_PROPERTIES};
  std::set<std::string> extensions;

  explicit Caps(VkPhysicalDevice pd) {
    f.pNext = &f11, f11.pNext = &f12, f12.pNext = &f13;
    vkGetPhysicalDeviceFeatures2(pd, &f);
    p.pNext = &p11, p11.pNext = &p12, p12.pNext = &p13;
    vkGetPhysicalDeviceProperties2(pd, &p);
    uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> e(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, e.data());
    for (const VkExtensionProperties& x : e) extensions.insert(x.extensionName);
  }
  bool ext(const char* name) const { return extensions.count(name) != 0; }
};

// A requirement: its name as the spec words it, and whether it is met.
struct Requirement {
  std::string name;
  bool met;
};

// The "Feature Requirements" for Vulkan 1.0 to 1.3 (Vulkan 1.4's are not ours).
std::vector<Requirement> feature_requirements(const Caps& c) {
  const VkPhysicalDeviceFeatures& f = c.f.features;
  const VkPhysicalDeviceVulkan11Features& v11 = c.f11;
  const VkPhysicalDeviceVulkan12Features& v12 = c.f12;
  const VkPhysicalDeviceVulkan13Features& v13 = c.f13;
  const bool di = v12.descriptorIndexing || c.ext("VK_EXT_descriptor_indexing");
  std::vector<Requirement> r = {
      // 1.0 (VK_KHR_portability_subset is not advertised).
      {"robustBufferAccess", bool(f.robustBufferAccess)},
      // 1.1.
      {"storageBuffer16BitAccess if uniformAndStorageBuffer16BitAccess",
       !v11.uniformAndStorageBuffer16BitAccess || v11.storageBuffer16BitAccess},
      {"multiview", bool(v11.multiview)},
      {"shaderDrawParameters if VK_KHR_shader_draw_parameters",
       !c.ext("VK_KHR_shader_draw_parameters") || v11.shaderDrawParameters},
      // 1.2.
      {"subgroupBroadcastDynamicId", bool(v12.subgroupBroadcastDynamicId)},
      {"samplerMirrorClampToEdge if VK_KHR_sampler_mirror_clamp_to_edge",
       !c.ext("VK_KHR_sampler_mirror_clamp_to_edge") || v12.samplerMirrorClampToEdge},
      {"drawIndirectCount if VK_KHR_draw_indirect_count", !c.ext("VK_KHR_draw_indirect_count") || v12.drawIndirectCount},
      {"storageBuffer8BitAccess if uniformAndStorageBuffer8BitAccess",
       !v12.uniformAndStorageBuffer8BitAccess || v12.storageBuffer8BitAccess},
      {"shaderInt64 if shaderSharedInt64Atomics or shaderBufferInt64Atomics",
       !(v12.shaderSharedInt64Atomics || v12.shaderBufferInt64Atomics) || f.shaderInt64},
      {"descriptorIndexing if VK_EXT_descriptor_indexing", !c.ext("VK_EXT_descriptor_indexing") || v12.descriptorIndexing},
      {"shaderOutputViewportIndex and shaderOutputLayer if VK_EXT_shader_viewport_index_layer",
       !c.ext("VK_EXT_shader_viewport_index_layer") || (v12.shaderOutputViewportIndex && v12.shaderOutputLayer)},
      {"samplerFilterMinmax if VK_EXT_sampler_filter_minmax",
       !c.ext("VK_EXT_sampler_filter_minmax") || v12.samplerFilterMinmax},
      {"imagelessFramebuffer", bool(v12.imagelessFramebuffer)},
      {"uniformBufferStandardLayout", bool(v12.uniformBufferStandardLayout)},
      {"shaderSubgroupExtendedTypes", bool(v12.shaderSubgroupExtendedTypes)},
      {"separateDepthStencilLayouts", bool(v12.separateDepthStencilLayouts)},
      {"hostQueryReset", bool(v12.hostQueryReset)},
      {"timelineSemaphore", bool(v12.timelineSemaphore)},
      // 1.3.
      {"shaderTerminateInvocation", bool(v13.shaderTerminateInvocation)},
      {"shaderDemoteToHelperInvocation", bool(v13.shaderDemoteToHelperInvocation)},
      {"privateData", bool(v13.privateData)},
      {"pipelineCreationCacheControl", bool(v13.pipelineCreationCacheControl)},
      {"synchronization2", bool(v13.synchronization2)},
      {"shaderZeroInitializeWorkgroupMemory", bool(v13.shaderZeroInitializeWorkgroupMemory)},
      {"robustImageAccess", bool(v13.robustImageAccess)},
      {"subgroupSizeControl", bool(v13.subgroupSizeControl)},
      {"computeFullSubgroups", bool(v13.computeFullSubgroups)},
      {"dynamicRendering", bool(v13.dynamicRendering)},
      {"shaderIntegerDotProduct", bool(v13.shaderIntegerDotProduct)},
      {"maintenance4", bool(v13.maintenance4)},
      {"vulkanMemoryModel", bool(v12.vulkanMemoryModel)},
      {"vulkanMemoryModelDeviceScope", bool(v12.vulkanMemoryModelDeviceScope)},
      {"inlineUniformBlock", bool(v13.inlineUniformBlock)},
      {"bufferDeviceAddress", bool(v12.bufferDeviceAddress)},
      {"descriptorBindingInlineUniformBlockUpdateAfterBind if descriptorIndexing",
       !di || v13.descriptorBindingInlineUniformBlockUpdateAfterBind},
  };
  // The subset that descriptorIndexing brings along.
  const std::pair<const char*, VkBool32> with_di[] = {
      {"shaderSampledImageArrayDynamicIndexing", f.shaderSampledImageArrayDynamicIndexing},
      {"shaderStorageBufferArrayDynamicIndexing", f.shaderStorageBufferArrayDynamicIndexing},
      {"shaderUniformTexelBufferArrayDynamicIndexing", v12.shaderUniformTexelBufferArrayDynamicIndexing},
      {"shaderStorageTexelBufferArrayDynamicIndexing", v12.shaderStorageTexelBufferArrayDynamicIndexing},
      {"shaderSampledImageArrayNonUniformIndexing", v12.shaderSampledImageArrayNonUniformIndexing},
      {"shaderStorageBufferArrayNonUniformIndexing", v12.shaderStorageBufferArrayNonUniformIndexing},
      {"shaderUniformTexelBufferArrayNonUniformIndexing", v12.shaderUniformTexelBufferArrayNonUniformIndexing},
      {"descriptorBindingSampledImageUpdateAfterBind", v12.descriptorBindingSampledImageUpdateAfterBind},
      {"descriptorBindingStorageImageUpdateAfterBind", v12.descriptorBindingStorageImageUpdateAfterBind},
      {"descriptorBindingStorageBufferUpdateAfterBind", v12.descriptorBindingStorageBufferUpdateAfterBind},
      {"descriptorBindingUniformTexelBufferUpdateAfterBind", v12.descriptorBindingUniformTexelBufferUpdateAfterBind},
      {"descriptorBindingStorageTexelBufferUpdateAfterBind", v12.descriptorBindingStorageTexelBufferUpdateAfterBind},
      {"descriptorBindingUpdateUnusedWhilePending", v12.descriptorBindingUpdateUnusedWhilePending},
      {"descriptorBindingPartiallyBound", v12.descriptorBindingPartiallyBound},
      {"runtimeDescriptorArray", v12.runtimeDescriptorArray},
  };
  for (const auto& [name, value] : with_di) r.push_back({std::string(name) + " if descriptorIndexing", !di || value});
  // Promoted extensions that are advertised must have their feature.
  const std::pair<const char*, VkBool32> by_extension[] = {
      {"VK_KHR_dynamic_rendering", v13.dynamicRendering},
      {"VK_KHR_multiview", v11.multiview},
      {"VK_KHR_16bit_storage", v11.storageBuffer16BitAccess},
      {"VK_KHR_imageless_framebuffer", v12.imagelessFramebuffer},
      {"VK_KHR_variable_pointers", v11.variablePointersStorageBuffer},
      {"VK_KHR_sampler_ycbcr_conversion", v11.samplerYcbcrConversion},
      {"VK_KHR_shader_subgroup_extended_types", v12.shaderSubgroupExtendedTypes},
      {"VK_KHR_8bit_storage", v12.storageBuffer8BitAccess},
      {"VK_KHR_shader_atomic_int64", v12.shaderBufferInt64Atomics},
      {"VK_KHR_timeline_semaphore", v12.timelineSemaphore},
      {"VK_KHR_vulkan_memory_model", v12.vulkanMemoryModel},
      {"VK_KHR_shader_terminate_invocation", v13.shaderTerminateInvocation},
      {"VK_KHR_synchronization2", v13.synchronization2},
      {"VK_KHR_maintenance4", v13.maintenance4},
      {"VK_KHR_shader_integer_dot_product", v13.shaderIntegerDotProduct},
      {"VK_KHR_zero_initialize_workgroup_memory", v13.shaderZeroInitializeWorkgroupMemory},
      {"VK_KHR_buffer_device_address", v12.bufferDeviceAddress},
      {"VK_EXT_inline_uniform_block", v13.inlineUniformBlock},
      {"VK_EXT_private_data", v13.privateData},
      {"VK_EXT_image_robustness", v13.robustImageAccess},
      {"VK_EXT_host_query_reset", v12.hostQueryReset},
  };
  for (const auto& [e, value] : by_extension)
    r.push_back({std::string("feature of ") + e + " if advertised", !c.ext(e) || value});
  return r;
}

// Feature requirements Mosaic does not meet yet, and why. Remove a line when
// its feature is implemented, tested and reported.
const std::set<std::string> kKnownMissing = {
    // none at present: add a feature here only with the reason it is missing
};

// A limit and the bound the "Limit Requirements" table gives it.
struct Limit {
  std::string name;
  double value;
  double bound;
  bool is_max;  // the table's bound is a maximum (the reported value must not exceed it)
};

#define LMIN(expr, b) Limit{#expr, double(expr), double(b), false}
#define LMAX(expr, b) Limit{#expr, double(expr), double(b), true}

std::vector<Limit> limit_requirements(const Caps& c) {
  const VkPhysicalDeviceLimits& l = c.p.properties.limits;
  const VkPhysicalDeviceFeatures& f = c.f.features;
  const VkPhysicalDeviceVulkan11Properties& p11 = c.p11;
  const VkPhysicalDeviceVulkan12Properties& p12 = c.p12;
  const VkPhysicalDeviceVulkan13Properties& p13 = c.p13;
  const bool di = c.f12.descriptorIndexing;
  const double ulp_point = f.largePoints ? 64.0 - l.pointSizeGranularity : 1.0;
  const double ulp_line = f.wideLines ? 8.0 - l.lineWidthGranularity : 1.0;
  std::vector<Limit> r = {
      LMIN(l.maxImageDimension1D, 4096), LMIN(l.maxImageDimension2D, 4096), LMIN(l.maxImageDimension3D, 256),
      LMIN(l.maxImageDimensionCube, 4096), LMIN(l.maxImageArrayLayers, 256), LMIN(l.maxTexelBufferElements, 65536),
      LMIN(l.maxUniformBufferRange, 16384), LMIN(l.maxStorageBufferRange, 1u << 27), LMIN(l.maxPushConstantsSize, 128),
      LMIN(l.maxMemoryAllocationCount, 4096), LMIN(l.maxSamplerAllocationCount, 4000),
      LMAX(l.bufferImageGranularity, 131072), LMIN(l.maxBoundDescriptorSets, 4),
      LMIN(l.maxPerStageDescriptorSamplers, 16), LMIN(l.maxPerStageDescriptorUniformBuffers, 12),
      LMIN(l.maxPerStageDescriptorStorageBuffers, 4), LMIN(l.maxPerStageDescriptorSampledImages, 16),
      LMIN(l.maxPerStageDescriptorStorageImages, 4), LMIN(l.maxPerStageDescriptorInputAttachments, 4),
      LMIN(l.maxPerStageResources, 128), LMIN(l.maxDescriptorSetSamplers, 96),
      LMIN(l.maxDescriptorSetUniformBuffers, 72), LMIN(l.maxDescriptorSetUniformBuffersDynamic, 8),
      LMIN(l.maxDescriptorSetStorageBuffers, 24), LMIN(l.maxDescriptorSetStorageBuffersDynamic, 4),
      LMIN(l.maxDescriptorSetSampledImages, 96), LMIN(l.maxDescriptorSetStorageImages, 24),
      LMIN(l.maxDescriptorSetInputAttachments, 4), LMIN(l.maxVertexInputAttributes, 16),
      LMIN(l.maxVertexInputBindings, 16), LMIN(l.maxVertexInputAttributeOffset, 2047),
      LMIN(l.maxVertexInputBindingStride, 2048), LMIN(l.maxVertexOutputComponents, 64),
      LMIN(l.maxFragmentInputComponents, 64), LMIN(l.maxFragmentOutputAttachments, 4),
      // Geometry stage limits: required only with geometryShader.
      LMIN(l.maxGeometryShaderInvocations, f.geometryShader ? 32 : 0),
      LMIN(l.maxGeometryInputComponents, f.geometryShader ? 64 : 0),
      LMIN(l.maxGeometryOutputComponents, f.geometryShader ? 64 : 0),
      LMIN(l.maxGeometryOutputVertices, f.geometryShader ? 256 : 0),
      LMIN(l.maxGeometryTotalOutputComponents, f.geometryShader ? 1024 : 0),
      LMIN(l.maxFragmentDualSrcAttachments, f.dualSrcBlend ? 1 : 0), LMIN(l.maxFragmentCombinedOutputResources, 4),
      LMIN(l.maxComputeSharedMemorySize, 16384), LMIN(l.maxComputeWorkGroupCount[0], 65535),
      LMIN(l.maxComputeWorkGroupCount[1], 65535), LMIN(l.maxComputeWorkGroupCount[2], 65535),
      LMIN(l.maxComputeWorkGroupInvocations, 128), LMIN(l.maxComputeWorkGroupSize[0], 128),
      LMIN(l.maxComputeWorkGroupSize[1], 128), LMIN(l.maxComputeWorkGroupSize[2], 64),
      LMIN(l.subPixelPrecisionBits, 4), LMIN(l.subTexelPrecisionBits, 4), LMIN(l.mipmapPrecisionBits, 4),
      LMIN(l.maxDrawIndexedIndexValue, f.fullDrawIndexUint32 ? 4294967295.0 : 16777215.0),
      LMIN(l.maxDrawIndirectCount, f.multiDrawIndirect ? 65535 : 1), LMIN(l.maxSamplerLodBias, 2),
      LMIN(l.maxSamplerAnisotropy, f.samplerAnisotropy ? 16 : 1), LMIN(l.maxViewports, f.multiViewport ? 16 : 1),
      LMIN(l.maxViewportDimensions[0], 4096), LMIN(l.maxViewportDimensions[1], 4096),
      LMAX(l.viewportBoundsRange[0], -8192), LMIN(l.viewportBoundsRange[1], 8191),
      LMIN(l.minMemoryMapAlignment, 64), LMAX(l.minTexelBufferOffsetAlignment, 256),
      LMAX(l.minUniformBufferOffsetAlignment, 256), LMAX(l.minStorageBufferOffsetAlignment, 256),
      LMAX(l.minTexelOffset, -8), LMIN(l.maxTexelOffset, 7),
      LMAX(l.minTexelGatherOffset, f.shaderImageGatherExtended ? -8 : 0),
      LMIN(l.maxTexelGatherOffset, f.shaderImageGatherExtended ? 7 : 0), LMAX(l.minInterpolationOffset, -0.5),
      LMIN(l.maxInterpolationOffset, 0.5 - std::ldexp(1.0, -int(l.subPixelInterpolationOffsetBits))),
      LMIN(l.subPixelInterpolationOffsetBits, 4), LMIN(l.maxFramebufferWidth, 4096),
      LMIN(l.maxFramebufferHeight, 4096), LMIN(l.maxFramebufferLayers, 256), LMIN(l.maxColorAttachments, 4),
      LMIN(l.maxSampleMaskWords, 1), LMIN(l.maxClipDistances, f.shaderClipDistance ? 8 : 0),
      LMIN(l.maxCullDistances, f.shaderCullDistance ? 8 : 0),
      LMIN(l.maxCombinedClipAndCullDistances, f.shaderCullDistance ? 8 : 0), LMIN(l.discreteQueuePriorities, 2),
      LMAX(l.pointSizeRange[0], 1), LMIN(l.pointSizeRange[1], ulp_point), LMAX(l.lineWidthRange[0], 1),
      LMIN(l.lineWidthRange[1], ulp_line), LMAX(l.pointSizeGranularity, f.largePoints ? 1 : 0),
      LMAX(l.lineWidthGranularity, f.wideLines ? 1 : 0), LMAX(l.nonCoherentAtomSize, 256),
      // Vulkan 1.1.
      LMIN(p11.maxPerSetDescriptors, 1024), LMIN(p11.maxMemoryAllocationSize, 1u << 30),
      LMIN(p11.maxMultiviewViewCount, c.f11.multiview ? 6 : 0),
      LMIN(p11.maxMultiviewInstanceIndex, c.f11.multiview ? (1u << 27) - 1 : 0), LMIN(p11.subgroupSize, 1),
      // Vulkan 1.2.
      LMIN(p12.maxTimelineSemaphoreValueDifference, 2147483647.0),
      LMIN(p12.maxUpdateAfterBindDescriptorsInAllPools, di ? 500000 : 0),
      LMIN(p12.maxPerStageDescriptorUpdateAfterBindSamplers, di ? 500000 : 0),
      LMIN(p12.maxPerStageDescriptorUpdateAfterBindUniformBuffers, di ? 12 : 0),
      LMIN(p12.maxPerStageDescriptorUpdateAfterBindStorageBuffers, di ? 500000 : 0),
      LMIN(p12.maxPerStageDescriptorUpdateAfterBindSampledImages, di ? 500000 : 0),
      LMIN(p12.maxPerStageDescriptorUpdateAfterBindStorageImages, di ? 500000 : 0),
      LMIN(p12.maxPerStageDescriptorUpdateAfterBindInputAttachments, di ? 4 : 0),
      LMIN(p12.maxPerStageUpdateAfterBindResources, di ? 500000 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindSamplers, di ? 500000 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindUniformBuffers, di ? 72 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindUniformBuffersDynamic, di ? 8 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindStorageBuffers, di ? 500000 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindStorageBuffersDynamic, di ? 4 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindSampledImages, di ? 500000 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindStorageImages, di ? 500000 : 0),
      LMIN(p12.maxDescriptorSetUpdateAfterBindInputAttachments, di ? 4 : 0),
      // Vulkan 1.3: inline uniform blocks are required, so are their limits.
      LMIN(p13.maxInlineUniformBlockSize, 256), LMIN(p13.maxPerStageDescriptorInlineUniformBlocks, 4),
      LMIN(p13.maxPerStageDescriptorUpdateAfterBindInlineUniformBlocks, 4),
      LMIN(p13.maxDescriptorSetInlineUniformBlocks, 4),
      LMIN(p13.maxDescriptorSetUpdateAfterBindInlineUniformBlocks, 4), LMIN(p13.maxInlineUniformTotalSize, 256),
      LMIN(p13.maxBufferSize, 1u << 30), LMAX(p13.storageTexelBufferOffsetAlignmentBytes, 256),
      LMAX(p13.uniformTexelBufferOffsetAlignmentBytes, 256), LMIN(p13.minSubgroupSize, 1),
      LMIN(p13.maxSubgroupSize, p13.minSubgroupSize), LMIN(p13.maxComputeWorkgroupSubgroups, 16),
  };
  return r;
}

// Limits Mosaic does not meet yet, and why (the same rules as kKnownMissing).
const std::set<std::string> kKnownMissingLimits = {
    // none at present: add a limit here only with the reason it is not met
};

class Vulkan13Requirements : public VkTest {};

}  // namespace

TEST_F(Vulkan13Requirements, ReportsVersion13) {
  Caps c(physical_);
  EXPECT_GE(c.p.properties.apiVersion, VK_API_VERSION_1_3);
}

TEST_F(Vulkan13Requirements, FeatureRequirements) {
  Caps c(physical_);
  std::set<std::string> seen;
  for (const Requirement& r : feature_requirements(c)) {
    seen.insert(r.name);
    const bool known = kKnownMissing.count(r.name) != 0;
    if (!r.met && !known) ADD_FAILURE() << "required feature not reported: " << r.name;
    if (r.met && known) ADD_FAILURE() << r.name << " is now met: remove it from kKnownMissing";
  }
  for (const std::string& k : kKnownMissing) EXPECT_TRUE(seen.count(k)) << "kKnownMissing names no requirement: " << k;
}

TEST_F(Vulkan13Requirements, LimitRequirements) {
  Caps c(physical_);
  std::set<std::string> seen;
  for (const Limit& l : limit_requirements(c)) {
    std::string name = l.name;
    seen.insert(name);
    const bool met = l.is_max ? l.value <= l.bound : l.value >= l.bound;
    const bool known = kKnownMissingLimits.count(name) != 0;
    if (!met && !known)
      ADD_FAILURE() << name << " = " << l.value << ", the table requires " << (l.is_max ? "at most " : "at least ")
                    << l.bound;
    if (met && known) ADD_FAILURE() << name << " is now met: remove it from kKnownMissingLimits";
  }
  for (const std::string& k : kKnownMissingLimits)
    EXPECT_TRUE(seen.count(k)) << "kKnownMissingLimits names no limit: " << k;
}

// Limits whose value is fixed by the rest of what is reported: the properties
// must agree with each other (and with what the engine implements).
TEST_F(Vulkan13Requirements, ConsistentProperties) {
  Caps c(physical_);
  const VkPhysicalDeviceLimits& l = c.p.properties.limits;
  // subgroupSize is a power of two within [minSubgroupSize, maxSubgroupSize].
  EXPECT_EQ(c.p11.subgroupSize & (c.p11.subgroupSize - 1), 0u);
  EXPECT_GE(c.p11.subgroupSize, c.p13.minSubgroupSize);
  EXPECT_LE(c.p11.subgroupSize, c.p13.maxSubgroupSize);
  EXPECT_TRUE(c.p11.subgroupSupportedStages & VK_SHADER_STAGE_COMPUTE_BIT);
  EXPECT_TRUE(c.p11.subgroupSupportedOperations & VK_SUBGROUP_FEATURE_BASIC_BIT);
  // One viewport without multiViewport, else the engine's count; the bounds
  // range holds viewports of the largest size anywhere within twice it (the
  // limits' table: [-2 x maxViewportDimensions, 2 x maxViewportDimensions - 1]);
  // the attachment counts agree.
  if (!c.f.features.multiViewport) {
    EXPECT_EQ(l.maxViewports, 1u);
  } else {
    EXPECT_EQ(l.maxViewports, mosaic::raster::kMaxViewports);
  }
  const double max_dim = std::max(l.maxViewportDimensions[0], l.maxViewportDimensions[1]);
  EXPECT_LE(l.viewportBoundsRange[0], -2.0 * max_dim);
  EXPECT_GE(l.viewportBoundsRange[1], 2.0 * max_dim - 1.0);
  EXPECT_LE(l.maxColorAttachments, l.maxFragmentOutputAttachments);
  if (!c.f.features.dualSrcBlend) {
    EXPECT_EQ(l.maxFragmentDualSrcAttachments, 0u);
  }
  // Required sample counts (framebuffer*, sampledImage*: 1 and 4; integer: 1).
  const VkSampleCountFlags need = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  for (VkSampleCountFlags s : {l.framebufferColorSampleCounts, l.framebufferDepthSampleCounts,
                               l.framebufferStencilSampleCounts, l.framebufferNoAttachmentsSampleCounts,
                               l.sampledImageColorSampleCounts, l.sampledImageDepthSampleCounts,
                               l.sampledImageStencilSampleCounts})
    EXPECT_EQ(s & need, need);
  EXPECT_TRUE(l.sampledImageIntegerSampleCounts & VK_SAMPLE_COUNT_1_BIT);
  EXPECT_TRUE(l.storageImageSampleCounts & VK_SAMPLE_COUNT_1_BIT);
  EXPECT_TRUE(c.p12.framebufferIntegerColorSampleCounts & VK_SAMPLE_COUNT_1_BIT);
  // Capacities are the engine's own (raster/draw.h, compiler/shader_abi.h).
  EXPECT_LE(l.maxColorAttachments, mosaic::raster::kMaxColorAttachments);
  EXPECT_LE(l.maxVertexInputAttributes, mosaic::raster::kMaxVertexAttributes);
  EXPECT_LE(l.maxVertexInputBindings, mosaic::raster::kMaxVertexBindings);
  EXPECT_LE(l.maxVertexOutputComponents, mosaic::raster::kMaxVaryingComponents);
  EXPECT_LE(l.maxFragmentInputComponents, mosaic::raster::kMaxVaryingComponents);
  EXPECT_LE(l.maxComputeWorkGroupInvocations, mosaic::abi::kMaxWorkgroupInvocations);
  EXPECT_LE(l.maxClipDistances, 8u);  // the clipper's user planes (raster/clip.cpp)
  // The geometry stage's: the compiler's limits (compiler/shader_abi.h) and the interface slots.
  EXPECT_LE(l.maxGeometryOutputVertices, mosaic::abi::kMaxGeometryOutputVertices);
  EXPECT_LE(l.maxGeometryShaderInvocations, mosaic::abi::kMaxGeometryInvocations);
  EXPECT_LE(l.maxGeometryInputComponents, mosaic::raster::kMaxVaryingComponents);
  EXPECT_LE(l.maxGeometryOutputComponents, mosaic::raster::kMaxVaryingComponents);
  // Clip and cull distances are only counted when the features are there.
  if (!c.f.features.shaderClipDistance) {
    EXPECT_EQ(l.maxClipDistances, 0u);
  }
  if (!c.f.features.shaderCullDistance) {
    EXPECT_EQ(l.maxCullDistances, 0u);
  }
  if (!c.f.features.shaderClipDistance && !c.f.features.shaderCullDistance) {
    EXPECT_EQ(l.maxCombinedClipAndCullDistances, 0u);
  }
}
