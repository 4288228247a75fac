// Properties, features, limits, queue families and memory of the Mosaic device.
// Limits state capacities of the implementation; features are switched on only
// once implemented and tested (DESIGN §6). Subgroup and shader-related values
// are the ones the compiler layer is built to.
#include "icd/physical_device.h"

#include "compiler/subgroup.h"

#include "icd/command_buffer.h"
#include "icd/descriptor.h"
#include "icd/dynamic_state.h"
#include "icd/memory.h"
#include "icd/sampler.h"
#include "raster/draw.h"

#include <cstdio>
#include <cstring>
#include <mutex>

using namespace mosaic;

namespace {

void fill_limits(VkPhysicalDeviceLimits& l) {
  l.maxImageDimension1D = 16384;
  l.maxImageDimension2D = 16384;
  l.maxImageDimension3D = 2048;
  l.maxImageDimensionCube = 16384;
  l.maxImageArrayLayers = 2048;
  l.maxTexelBufferElements = kMaxTexelBufferElements;
  l.maxUniformBufferRange = 65536;
  l.maxStorageBufferRange = 1u << 30;
  l.maxPushConstantsSize = 256;
  l.maxMemoryAllocationCount = 1u << 20;
  l.maxSamplerAllocationCount = 1u << 20;
  l.bufferImageGranularity = 64;
  l.sparseAddressSpaceSize = 0;
  l.maxBoundDescriptorSets = 8;
  l.maxPerStageDescriptorSamplers = 1u << 20;
  l.maxPerStageDescriptorUniformBuffers = 1u << 20;
  l.maxPerStageDescriptorStorageBuffers = 1u << 20;
  l.maxPerStageDescriptorSampledImages = 1u << 20;
  l.maxPerStageDescriptorStorageImages = 1u << 20;
  l.maxPerStageDescriptorInputAttachments = 1u << 20;
  l.maxPerStageResources = 1u << 20;
  l.maxDescriptorSetSamplers = 1u << 20;
  l.maxDescriptorSetUniformBuffers = 1u << 20;
  l.maxDescriptorSetUniformBuffersDynamic = 16;
  l.maxDescriptorSetStorageBuffers = 1u << 20;
  l.maxDescriptorSetStorageBuffersDynamic = 16;
  l.maxDescriptorSetSampledImages = 1u << 20;
  l.maxDescriptorSetStorageImages = 1u << 20;
  l.maxDescriptorSetInputAttachments = 1u << 20;
  l.maxVertexInputAttributes = 32;
  l.maxVertexInputBindings = 32;
  l.maxVertexInputAttributeOffset = 2047;
  l.maxVertexInputBindingStride = 2048;
  l.maxVertexOutputComponents = 128;
  // Tessellation (compiler/shader_abi.h, raster/tessellator.h): every vertex of
  // a patch and the patch constants carry all 32 locations (lavapipe: 64, 32,
  // 128, 128, 128, 4096, 128, 128).
  l.maxTessellationGenerationLevel = uint32_t(raster::kMaxTessLevel);
  l.maxTessellationPatchSize = abi::kMaxPatchVertices;
  l.maxTessellationControlPerVertexInputComponents = 128;
  l.maxTessellationControlPerVertexOutputComponents = 128;
  l.maxTessellationControlPerPatchOutputComponents = 128;
  l.maxTessellationControlTotalOutputComponents = 4096;
  l.maxTessellationEvaluationInputComponents = 128;
  l.maxTessellationEvaluationOutputComponents = 128;
  // Geometry stage (compiler/shader_abi.h): OutputVertices and Invocations
  // are the spec's minimums; every output location (32) can be carried.
  l.maxGeometryShaderInvocations = abi::kMaxGeometryInvocations;
  l.maxGeometryInputComponents = 64;
  l.maxGeometryOutputComponents = 128;
  l.maxGeometryOutputVertices = abi::kMaxGeometryOutputVertices;
  l.maxGeometryTotalOutputComponents = abi::kMaxGeometryTotalOutputComponents;
  l.maxFragmentInputComponents = 128;
  l.maxFragmentOutputAttachments = 8;
  l.maxFragmentDualSrcAttachments = 1;  // location 0 Index 1 (abi::kSlotSecondColor)
  l.maxFragmentCombinedOutputResources = 8 + 1024;
  l.maxComputeSharedMemorySize = 32768;
  l.maxComputeWorkGroupCount[0] = l.maxComputeWorkGroupCount[1] = l.maxComputeWorkGroupCount[2] = 65535;
  l.maxComputeWorkGroupInvocations = 1024;
  l.maxComputeWorkGroupSize[0] = l.maxComputeWorkGroupSize[1] = 1024;
  l.maxComputeWorkGroupSize[2] = 64;
  l.subPixelPrecisionBits = 8;
  l.subTexelPrecisionBits = 8;
  l.mipmapPrecisionBits = 8;
  l.maxDrawIndexedIndexValue = UINT32_MAX;
  l.maxDrawIndirectCount = UINT32_MAX;
  l.maxSamplerLodBias = 16.0f;
  l.maxSamplerAnisotropy = raster::kMaxAnisotropy;  // raster/sampler.h: ceil(eta) probes at most
  l.maxViewports = raster::kMaxViewports;  // api_viewport_test (multiViewport)
  l.maxViewportDimensions[0] = l.maxViewportDimensions[1] = 16384;
  l.viewportBoundsRange[0] = -32768.0f;
  l.viewportBoundsRange[1] = 32767.0f;
  l.viewportSubPixelBits = 8;
  l.minMemoryMapAlignment = 64;
  l.minTexelBufferOffsetAlignment = 16;
  l.minUniformBufferOffsetAlignment = 16;
  l.minStorageBufferOffsetAlignment = 16;
  l.minTexelOffset = -32;
  l.maxTexelOffset = 31;
  l.minTexelGatherOffset = -32;
  l.maxTexelGatherOffset = 31;
  l.minInterpolationOffset = -0.5f;
  l.maxInterpolationOffset = 0.4375f;
  l.subPixelInterpolationOffsetBits = 4;
  l.maxFramebufferWidth = 16384;
  l.maxFramebufferHeight = 16384;
  l.maxFramebufferLayers = 2048;
  l.framebufferColorSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.framebufferDepthSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.framebufferStencilSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.framebufferNoAttachmentsSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.maxColorAttachments = 8;
  l.sampledImageColorSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.sampledImageIntegerSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.sampledImageDepthSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.sampledImageStencilSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;
  l.storageImageSampleCounts = VK_SAMPLE_COUNT_1_BIT | VK_SAMPLE_COUNT_4_BIT;  // raster/storage_image.h: per-sample access
  l.maxSampleMaskWords = 1;
  l.timestampComputeAndGraphics = VK_TRUE;
  l.timestampPeriod = 1.0f;  // nanoseconds
  // Clip distances are clip planes in raster/clip.cpp; cull distances discard
  // primitives in raster/front_end.cpp. Each has its own 8 output slots.
  l.maxClipDistances = 8;
  l.maxCullDistances = 8;
  l.maxCombinedClipAndCullDistances = 16;
  l.discreteQueuePriorities = 2;
  // gl_PointSize is clamped to this range (raster/clip.cpp clamp_point_size).
  l.pointSizeRange[0] = raster::kMinPointSize;
  l.pointSizeRange[1] = raster::kMaxPointSize;
  // Line widths are clamped to this range (raster/line_setup.cpp); half
  // widths snap to 1/256 pixel, hence the granularity.
  l.lineWidthRange[0] = raster::kMinLineWidth;
  l.lineWidthRange[1] = raster::kMaxLineWidth;
  // A point's corners snap to 1/256 pixel like any vertex, so every multiple of
  // 1/8 is drawn at its size (to the sub-pixel grid).
  l.pointSizeGranularity = 0.125f;
  l.lineWidthGranularity = raster::kLineWidthGranularity;
  // Default lines are the rectangles of VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT
  // (raster/line_setup.cpp; tests/raster/line_test.cpp, tests/render/line_test.cpp).
  l.strictLines = VK_TRUE;
  l.standardSampleLocations = VK_TRUE;
  l.optimalBufferCopyOffsetAlignment = 16;
  l.optimalBufferCopyRowPitchAlignment = 16;
  l.nonCoherentAtomSize = 64;
}

// A stable UUID derived from a name, so that caches from another build or
// driver are never taken for Mosaic's.
void make_uuid(uint8_t out[VK_UUID_SIZE], const char* name) {
  uint64_t h1 = 1469598103934665603ull, h2 = 1099511628211ull;
  for (const char* c = name; *c; ++c) {
    h1 = (h1 ^ uint8_t(*c)) * 1099511628211ull;
    h2 = (h2 ^ uint8_t(*c)) * 6364136223846793005ull + 1442695040888963407ull;
  }
  std::memcpy(out, &h1, 8);
  std::memcpy(out + 8, &h2, 8);
}

void build_caps(DeviceCaps& c, const PhysicalDevice* pd) {
  c.v11.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES;
  c.v12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
  c.v13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES;
  c.p11.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES;
  c.p12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES;
  c.p13.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_PROPERTIES;
  // Features: implemented and tested ones only.
  c.features.fillModeNonSolid = VK_TRUE;
  c.features.largePoints = VK_TRUE;
  c.features.wideLines = VK_TRUE;  // tests/render/line_test.cpp: widths 1, 2.5, 7 in every mode against lavapipe
  c.features.dualSrcBlend = VK_TRUE;  // raster_ext_test DualSourceBlend (every Src1 factor)  // raster_ext_test PointSizes, PointCoord (point sprites)  // tests/render: polygon mode LINE and POINT against lavapipe
  // tests/api/query_test.cpp: exact sample counts, every statistic, draws in secondaries.
  c.features.occlusionQueryPrecise = VK_TRUE;
  c.features.pipelineStatisticsQuery = VK_TRUE;
  c.features.inheritedQueries = VK_TRUE;
  c.v12.hostQueryReset = VK_TRUE;
  // tests/api/indirect_draw_test.cpp: counts from buffers, several draws, first instance.
  c.features.multiDrawIndirect = VK_TRUE;
  c.features.drawIndirectFirstInstance = VK_TRUE;
  c.v12.drawIndirectCount = VK_TRUE;
  // tests/api/storage_image_test.cpp: every extended storage format round-trips;
  // shaders without a declared format read and write (raster/storage_image.h).
  c.features.shaderStorageImageExtendedFormats = VK_TRUE;
  c.features.shaderStorageImageReadWithoutFormat = VK_TRUE;
  c.features.shaderStorageImageWriteWithoutFormat = VK_TRUE;
  c.features.shaderStorageImageMultisample = VK_TRUE;  // api_storage_image_test Multisampled*
  c.features.independentBlend = VK_TRUE;  // render_fixed_function_test IndependentBlend
  c.features.logicOp = VK_TRUE;  // render_fixed_function_test LogicOps
  c.features.depthClamp = VK_TRUE;  // render_fixed_function_test DepthClamp
  c.features.depthBiasClamp = VK_TRUE;  // render_fixed_function_test DepthBiasSlopeAndClamp
  c.features.depthBounds = VK_TRUE;  // render_fixed_function_test DepthBounds
  c.features.sampleRateShading = VK_TRUE;  // render_fixed_function_test SampleRateShading
  c.features.alphaToOne = VK_TRUE;  // render_fixed_function_test AlphaToOne
  c.features.fullDrawIndexUint32 = VK_TRUE;  // render_fixed_function_test FullDrawIndexUint32
  c.features.imageCubeArray = VK_TRUE;  // render_fixed_function_test CubeArray
  c.features.shaderImageGatherExtended = VK_TRUE;  // compiler_gather_test (Offset and ConstOffsets gathers)
  c.features.textureCompressionBC = VK_TRUE;  // raster_bc_decode_tests, api_bc_image_test, render_bc_texture_test
  c.features.samplerAnisotropy = VK_TRUE;  // raster_sampler_tests SamplerAnisotropy.*, render_anisotropy_test
  c.features.shaderClipDistance = VK_TRUE;  // render_fixed_function_test ClipDistances
  c.features.geometryShader = VK_TRUE;      // geometry_shader_test, layered_test (gl_Layer, gl_PrimitiveID); no streams
  c.features.tessellationShader = VK_TRUE;  // api_tessellation_test, raster_tessellator_tests
  // api_geometry_shader_test PointSizesOfTheGeometryStage, api_tessellation_test PointSizesInPointMode
  c.features.shaderTessellationAndGeometryPointSize = VK_TRUE;
  c.features.shaderCullDistance = VK_TRUE;  // raster_ext_test CullDistance
  c.features.robustBufferAccess = VK_TRUE;  // api_shader_features_test RobustBufferAccess
  c.features.shaderUniformBufferArrayDynamicIndexing = VK_TRUE;  // api_shader_features_test DynamicallyIndexedBufferArrays
  c.features.shaderStorageBufferArrayDynamicIndexing = VK_TRUE;  // api_shader_features_test DynamicallyIndexedBufferArrays
  c.features.shaderSampledImageArrayDynamicIndexing = VK_TRUE;  // api_image_fetch_test
  // Descriptor indexing, all of it (api_descriptor_indexing_test: buffers and
  // sampled images; api_descriptor_indexing_images_test: storage images,
  // texel buffers, input attachments, inline uniform blocks): every lane's own
  // descriptor index (buffer accesses are bounds-checked per lane, image calls
  // grouped per distinct descriptor: compiler/image_call.cpp); sets are read
  // when commands execute, so updates after binding are seen, and a write only
  // overwrites its own element in place, so unused elements may be written
  // while a command buffer is pending; unwritten elements are null.
  c.v12.descriptorIndexing = VK_TRUE;
  c.features.shaderStorageImageArrayDynamicIndexing = VK_TRUE;
  c.v12.shaderInputAttachmentArrayDynamicIndexing = VK_TRUE;
  c.v12.shaderUniformTexelBufferArrayDynamicIndexing = VK_TRUE;
  c.v12.shaderStorageTexelBufferArrayDynamicIndexing = VK_TRUE;
  c.v12.shaderUniformBufferArrayNonUniformIndexing = VK_TRUE;
  c.v12.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
  c.v12.shaderStorageBufferArrayNonUniformIndexing = VK_TRUE;
  c.v12.shaderStorageImageArrayNonUniformIndexing = VK_TRUE;
  c.v12.shaderInputAttachmentArrayNonUniformIndexing = VK_TRUE;
  c.v12.shaderUniformTexelBufferArrayNonUniformIndexing = VK_TRUE;
  c.v12.shaderStorageTexelBufferArrayNonUniformIndexing = VK_TRUE;
  c.v12.descriptorBindingUniformBufferUpdateAfterBind = VK_TRUE;
  c.v12.descriptorBindingSampledImageUpdateAfterBind = VK_TRUE;
  c.v12.descriptorBindingStorageImageUpdateAfterBind = VK_TRUE;
  c.v12.descriptorBindingStorageBufferUpdateAfterBind = VK_TRUE;
  c.v12.descriptorBindingUniformTexelBufferUpdateAfterBind = VK_TRUE;
  c.v12.descriptorBindingStorageTexelBufferUpdateAfterBind = VK_TRUE;
  c.v12.descriptorBindingUpdateUnusedWhilePending = VK_TRUE;
  c.v12.descriptorBindingPartiallyBound = VK_TRUE;
  c.v12.descriptorBindingVariableDescriptorCount = VK_TRUE;
  c.v12.runtimeDescriptorArray = VK_TRUE;
  c.v13.descriptorBindingInlineUniformBlockUpdateAfterBind = VK_TRUE;  // the bytes live in the set
  c.v11.shaderDrawParameters = VK_TRUE;  // render_fixed_function_test DrawParameters
  c.v11.multiview = VK_TRUE;  // api_multiview_test
  c.v11.multiviewGeometryShader = VK_TRUE;      // api_multiview_test GeometryStagePerView
  c.v11.multiviewTessellationShader = VK_TRUE;  // api_multiview_test TessellationStagesPerView
  c.v12.imagelessFramebuffer = VK_TRUE;  // api_imageless_framebuffer_test
  // api_shader_stores_test: per-pixel atomic counts against the coverage, no
  // helper or demoted lane writes, early fragment tests, vertex counts and stores.
  c.features.fragmentStoresAndAtomics = VK_TRUE;
  c.features.vertexPipelineStoresAndAtomics = VK_TRUE;
  c.v12.shaderOutputLayer = VK_TRUE;  // api_layered_test (vertex-stage gl_Layer; geometry-stage gl_Layer too)
  // api_viewport_test: 16 viewports and scissors, gl_ViewportIndex of the
  // vertex, evaluation and geometry stages, read by the fragment stage.
  c.features.multiViewport = VK_TRUE;
  c.v12.shaderOutputViewportIndex = VK_TRUE;
  c.v12.samplerMirrorClampToEdge = VK_TRUE;  // render_fixed_function_test SamplerMirrorClampToEdge
  c.v12.uniformBufferStandardLayout = VK_TRUE;  // api_shader_features_test Std430UniformAndScalarLayouts
  c.v12.scalarBlockLayout = VK_TRUE;  // api_shader_features_test Std430UniformAndScalarLayouts
  c.v12.vulkanMemoryModel = VK_TRUE;  // api_shader_features_test VulkanMemoryModelMessagePassing
  c.v12.vulkanMemoryModelDeviceScope = VK_TRUE;  // (buffer atomics are seq_cst: compiler/interp_memory.cpp)
  c.v13.pipelineCreationCacheControl = VK_TRUE;  // api_pipeline_cache_control_test
  c.v13.shaderDemoteToHelperInvocation = VK_TRUE;  // render_fragment_control_test DemoteToHelperInvocation
  c.v13.shaderTerminateInvocation = VK_TRUE;  // render_fragment_control_test TerminateInvocation
  c.v13.shaderZeroInitializeWorkgroupMemory = VK_TRUE;  // api_shader_features_test ZeroInitializedWorkgroupMemory
  c.v13.shaderIntegerDotProduct = VK_TRUE;  // compiler_dot_test (every form against a 128-bit reference)
  c.v13.robustImageAccess = VK_TRUE;  // api_image_fetch_test (out-of-range texel fetches give zero)
  c.v13.inlineUniformBlock = VK_TRUE;  // api_inline_uniform_block_test
  c.v12.subgroupBroadcastDynamicId = VK_TRUE;  // compiler_subgroup_test (word 70)
  c.v12.shaderSubgroupExtendedTypes = VK_TRUE;  // compiler_subgroup_types_test (8/16/64-bit integers, float16; doubles too)
  c.v13.subgroupSizeControl = VK_TRUE;  // api_subgroup_test RequiredSubgroupSize
  c.v13.computeFullSubgroups = VK_TRUE;  // api_subgroup_test RequiredSubgroupSize
  c.features.shaderInt64 = VK_TRUE;  // compiler_int64_test (arithmetic, conversions), compiler_atomic64_test (atomics)
  c.features.shaderFloat64 = VK_TRUE;  // compiler_float64_test (every op class against C++ double, both backends)
  c.v12.shaderBufferInt64Atomics = VK_TRUE;  // compiler_atomic64_test (4 threads on one buffer)
  c.v12.shaderSharedInt64Atomics = VK_TRUE;  // compiler_atomic64_test (workgroup counter chain)
  // compiler/lower_small_int.cpp, lower_float16.cpp: compiler_small_int_test,
  // compiler_float16_test (both backends); no 16-bit stage inputs/outputs.
  c.features.shaderInt16 = VK_TRUE;
  c.v12.shaderInt8 = VK_TRUE;
  c.v12.shaderFloat16 = VK_TRUE;
  // compiler_storage_small_test: byte- and halfword-exact loads and stores, bounds per access.
  c.v11.storageBuffer16BitAccess = VK_TRUE;
  c.v11.uniformAndStorageBuffer16BitAccess = VK_TRUE;
  c.v11.storagePushConstant16 = VK_TRUE;
  c.v12.storageBuffer8BitAccess = VK_TRUE;
  c.v12.uniformAndStorageBuffer8BitAccess = VK_TRUE;
  c.v12.storagePushConstant8 = VK_TRUE;
  c.v12.bufferDeviceAddress = VK_TRUE;  // api_buffer_device_address_test (capture/replay, multi-device: no)
  c.v12.timelineSemaphore = VK_TRUE;
  c.v12.separateDepthStencilLayouts = VK_TRUE;  // layouts are bookkeeping only on a CPU device
  c.v13.synchronization2 = VK_TRUE;
  c.v13.privateData = VK_TRUE;
  c.v13.maintenance4 = VK_TRUE;
  c.v13.dynamicRendering = VK_TRUE;  // tests/render: scenes drawn with vkCmdBeginRendering

  VkPhysicalDeviceProperties& p = c.properties;
  p.apiVersion = kApiVersion;
  p.driverVersion = VK_MAKE_VERSION(0, 1, 0);
  p.vendorID = 0;  // not a PCI device and no Khronos vendor id of its own
  p.deviceID = 0;
  p.deviceType = VK_PHYSICAL_DEVICE_TYPE_CPU;
  std::snprintf(p.deviceName, sizeof(p.deviceName), "Mosaic (CPU, %u threads, SIMD %u)", pd->thread_count,
                pd->simd_width);
  make_uuid(p.pipelineCacheUUID, "mosaic-pipeline-cache-" __DATE__ " " __TIME__);
  fill_limits(p.limits);
  p.sparseProperties = {};

  make_uuid(c.p11.deviceUUID, "mosaic-device");
  make_uuid(c.p11.driverUUID, "mosaic-driver-0.1");
  c.p11.deviceNodeMask = 0;
  c.p11.deviceLUIDValid = VK_FALSE;
  // compiler/subgroup.h; compiler_subgroup_test (every operation, compute),
  // api_subgroup_test (vertex and fragment stages, size control).
  c.p11.subgroupSize = kSubgroupSize;
  c.p11.subgroupSupportedStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
  c.p11.subgroupSupportedOperations = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_VOTE_BIT |
                                      VK_SUBGROUP_FEATURE_ARITHMETIC_BIT | VK_SUBGROUP_FEATURE_BALLOT_BIT |
                                      VK_SUBGROUP_FEATURE_SHUFFLE_BIT | VK_SUBGROUP_FEATURE_SHUFFLE_RELATIVE_BIT |
                                      VK_SUBGROUP_FEATURE_CLUSTERED_BIT | VK_SUBGROUP_FEATURE_QUAD_BIT;
  c.p11.subgroupQuadOperationsInAllStages = VK_TRUE;  // quads are lanes 4q..4q+3 in every stage
  c.p11.pointClippingBehavior = VK_POINT_CLIPPING_BEHAVIOR_ALL_CLIP_PLANES;
  c.p11.maxMultiviewViewCount = kMaxViews;  // one Renderer pass per view (icd/command_buffer.h)
  c.p11.maxMultiviewInstanceIndex = INT32_MAX;  // instance indices are plain 32-bit counters
  c.p11.protectedNoFault = VK_FALSE;
  c.p11.maxPerSetDescriptors = kMaxPerSetDescriptors;
  c.p11.maxMemoryAllocationSize = pd->heap_size;

  c.p12.driverID = VkDriverId(0);  // no registered driver id
  std::snprintf(c.p12.driverName, sizeof(c.p12.driverName), "Mosaic");
  std::snprintf(c.p12.driverInfo, sizeof(c.p12.driverInfo), "Mosaic 0.1 (software rasterizer)");
  c.p12.conformanceVersion = {0, 0, 0, 0};
  c.p12.denormBehaviorIndependence = VK_SHADER_FLOAT_CONTROLS_INDEPENDENCE_ALL;
  c.p12.roundingModeIndependence = VK_SHADER_FLOAT_CONTROLS_INDEPENDENCE_ALL;
  // Update-after-bind capacities are the ordinary ones: update-after-bind sets
  // are ordinary sets. Buffer descriptors are looked up per lane in one pass
  // (native); image-like ones are handled once per distinct descriptor of a
  // SIMD group (compiler/image_call.cpp), so those are not native.
  c.p12.shaderUniformBufferArrayNonUniformIndexingNative = VK_TRUE;
  c.p12.shaderStorageBufferArrayNonUniformIndexingNative = VK_TRUE;
  // Implicit LOD takes the derivatives from all four lanes of a quad whatever
  // descriptor each uses (raster/sampler.cpp cb_sample), scaled by the
  // lane's own image: api_descriptor_indexing_images_test QuadDivergentImplicitLod.
  c.p12.quadDivergentImplicitLod = VK_TRUE;
  c.p12.robustBufferAccessUpdateAfterBind = VK_TRUE;  // the bounds checks do not depend on how a set was updated
  c.p12.maxUpdateAfterBindDescriptorsInAllPools = 1u << 20;
  c.p12.maxPerStageDescriptorUpdateAfterBindSamplers = p.limits.maxPerStageDescriptorSamplers;
  c.p12.maxPerStageDescriptorUpdateAfterBindUniformBuffers = p.limits.maxPerStageDescriptorUniformBuffers;
  c.p12.maxPerStageDescriptorUpdateAfterBindStorageBuffers = p.limits.maxPerStageDescriptorStorageBuffers;
  c.p12.maxPerStageDescriptorUpdateAfterBindSampledImages = p.limits.maxPerStageDescriptorSampledImages;
  c.p12.maxPerStageDescriptorUpdateAfterBindStorageImages = p.limits.maxPerStageDescriptorStorageImages;
  c.p12.maxPerStageDescriptorUpdateAfterBindInputAttachments = p.limits.maxPerStageDescriptorInputAttachments;
  c.p12.maxPerStageUpdateAfterBindResources = p.limits.maxPerStageResources;
  c.p12.maxDescriptorSetUpdateAfterBindSamplers = p.limits.maxDescriptorSetSamplers;
  c.p12.maxDescriptorSetUpdateAfterBindUniformBuffers = p.limits.maxDescriptorSetUniformBuffers;
  c.p12.maxDescriptorSetUpdateAfterBindUniformBuffersDynamic = p.limits.maxDescriptorSetUniformBuffersDynamic;
  c.p12.maxDescriptorSetUpdateAfterBindStorageBuffers = p.limits.maxDescriptorSetStorageBuffers;
  c.p12.maxDescriptorSetUpdateAfterBindStorageBuffersDynamic = p.limits.maxDescriptorSetStorageBuffersDynamic;
  c.p12.maxDescriptorSetUpdateAfterBindSampledImages = p.limits.maxDescriptorSetSampledImages;
  c.p12.maxDescriptorSetUpdateAfterBindStorageImages = p.limits.maxDescriptorSetStorageImages;
  c.p12.maxDescriptorSetUpdateAfterBindInputAttachments = p.limits.maxDescriptorSetInputAttachments;
  c.p12.supportedDepthResolveModes = VK_RESOLVE_MODE_SAMPLE_ZERO_BIT;
  c.p12.supportedStencilResolveModes = VK_RESOLVE_MODE_SAMPLE_ZERO_BIT;
  c.p12.independentResolveNone = VK_FALSE;
  c.p12.independentResolve = VK_FALSE;
  c.p12.filterMinmaxSingleComponentFormats = VK_FALSE;
  c.p12.filterMinmaxImageComponentMapping = VK_FALSE;
  c.p12.maxTimelineSemaphoreValueDifference = UINT64_MAX;
  c.p12.framebufferIntegerColorSampleCounts = VK_SAMPLE_COUNT_1_BIT;

  c.p13.minSubgroupSize = kSubgroupSize;
  c.p13.maxSubgroupSize = kSubgroupSize;
  c.p13.maxComputeWorkgroupSubgroups = abi::kMaxWorkgroupInvocations / kSubgroupSize;
  c.p13.requiredSubgroupSizeStages = VK_SHADER_STAGE_COMPUTE_BIT;  // icd/pipeline.cpp check_subgroup_size
  // Inline uniform blocks live in the descriptor set's own allocation.
  c.p13.maxInlineUniformBlockSize = 4096;
  c.p13.maxPerStageDescriptorInlineUniformBlocks = 32;
  c.p13.maxPerStageDescriptorUpdateAfterBindInlineUniformBlocks = 32;  // checked like the ordinary limit
  c.p13.maxDescriptorSetInlineUniformBlocks = 32;
  c.p13.maxDescriptorSetUpdateAfterBindInlineUniformBlocks = 32;
  c.p13.maxInlineUniformTotalSize = 32 * 4096;
  c.p13.maxBufferSize = pd->heap_size;
  c.p13.storageTexelBufferOffsetAlignmentBytes = 16;
  c.p13.uniformTexelBufferOffsetAlignmentBytes = 16;
}

}  // namespace

namespace mosaic {

const DeviceCaps& device_caps(const PhysicalDevice* pd) {
  // One physical device per instance, all with the same capabilities except the
  // thread count and SIMD width in the name: built once per process per setting.
  static std::mutex m;
  static DeviceCaps caps;
  static uint64_t built_for = 0;
  std::lock_guard<std::mutex> lock(m);
  const uint64_t key = (uint64_t(pd->thread_count) << 32 | pd->simd_width) + 1;
  if (built_for != key) {
    caps = DeviceCaps{};
    build_caps(caps, pd);
    built_for = key;
  }
  return caps;
}

}  // namespace mosaic

static PhysicalDevice* pdev(VkPhysicalDevice h) { return from_handle<PhysicalDevice>(h); }

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceFeatures(VkPhysicalDevice physicalDevice,
                                                            VkPhysicalDeviceFeatures* pFeatures) {
  *pFeatures = device_caps(pdev(physicalDevice)).features;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceFeatures2(VkPhysicalDevice physicalDevice,
                                                             VkPhysicalDeviceFeatures2* pFeatures) {
  const DeviceCaps& c = device_caps(pdev(physicalDevice));
  pFeatures->features = c.features;
  fill_features_chain(pFeatures->pNext, c.v11, c.v12, c.v13);
  // VK_EXT_conditional_rendering (tests/api/conditional_rendering_test.cpp, secondaries too).
  if (auto* cr = find_in_chain_mut<VkPhysicalDeviceConditionalRenderingFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CONDITIONAL_RENDERING_FEATURES_EXT)) {
    cr->conditionalRendering = VK_TRUE;
    cr->inheritedConditionalRendering = VK_TRUE;
  }
  // VK_EXT_robustness2 (tests/api/robustness2_test.cpp): buffer accesses are
  // checked per 32-bit word against the descriptor's exact range, image and
  // texel buffer reads outside the view give zero_texel, null descriptors read
  // zeros and drop writes (compiler/interp_memory.cpp, raster/storage_image.h).
  if (auto* r2 = find_in_chain_mut<VkPhysicalDeviceRobustness2FeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_FEATURES_EXT)) {
    r2->robustBufferAccess2 = VK_TRUE;
    r2->robustImageAccess2 = VK_TRUE;
    r2->nullDescriptor = VK_TRUE;
  }
  // VK_EXT_custom_border_color (tests/api/custom_border_color_test.cpp): the
  // colour's words are used as given, so no format is needed.
  if (auto* cbc = find_in_chain_mut<VkPhysicalDeviceCustomBorderColorFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT)) {
    cbc->customBorderColors = VK_TRUE;
    cbc->customBorderColorWithoutFormat = VK_TRUE;
  }
  // VK_EXT_graphics_pipeline_library (tests/api/graphics_pipeline_library_test.cpp).
  if (auto* gpl = find_in_chain_mut<VkPhysicalDeviceGraphicsPipelineLibraryFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_FEATURES_EXT))
    gpl->graphicsPipelineLibrary = VK_TRUE;
  // VK_EXT_provoking_vertex (tests/api/raster_ext_test.cpp ProvokingVertex*): no
  // transform feedback, so nothing to preserve there.
  if (auto* pv = find_in_chain_mut<VkPhysicalDeviceProvokingVertexFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT)) {
    pv->provokingVertexLast = VK_TRUE;
    pv->transformFeedbackPreservesProvokingVertex = VK_FALSE;
  }
  // VK_EXT_index_type_uint8 (raster_ext_test IndexTypeUint8*: restart index 0xFF).
  if (auto* u8 = find_in_chain_mut<VkPhysicalDeviceIndexTypeUint8FeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_INDEX_TYPE_UINT8_FEATURES_EXT))
    u8->indexTypeUint8 = VK_TRUE;
  // VK_EXT_vertex_attribute_divisor (raster_ext_test VertexAttributeDivisor: 0, 1, 3).
  if (auto* dv = find_in_chain_mut<VkPhysicalDeviceVertexAttributeDivisorFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VERTEX_ATTRIBUTE_DIVISOR_FEATURES_EXT)) {
    dv->vertexAttributeInstanceRateDivisor = VK_TRUE;
    dv->vertexAttributeInstanceRateZeroDivisor = VK_TRUE;
  }
  // VK_EXT_line_rasterization (tests/render/line_test.cpp, tests/raster/line_test.cpp):
  // rectangular and Bresenham lines; no smooth or stippled lines yet.
  if (auto* lr = find_in_chain_mut<VkPhysicalDeviceLineRasterizationFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_FEATURES_EXT)) {
    lr->rectangularLines = VK_TRUE;
    lr->bresenhamLines = VK_TRUE;
    lr->smoothLines = VK_FALSE;
    lr->stippledRectangularLines = VK_FALSE;
    lr->stippledBresenhamLines = VK_FALSE;
    lr->stippledSmoothLines = VK_FALSE;
  }
  // VK_EXT_depth_clip_enable (raster_ext_test DepthClipEnable: clipping and clamping apart).
  if (auto* dc = find_in_chain_mut<VkPhysicalDeviceDepthClipEnableFeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DEPTH_CLIP_ENABLE_FEATURES_EXT))
    dc->depthClipEnable = VK_TRUE;
  // VK_EXT_extended_dynamic_state3: the states icd/dynamic_state.cpp implements.
  if (auto* e3 = find_in_chain_mut<VkPhysicalDeviceExtendedDynamicState3FeaturesEXT>(
          pFeatures->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_FEATURES_EXT)) {
    void* next = e3->pNext;
    *e3 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_FEATURES_EXT, next};
    extended_dynamic_state3_features(*e3);
  }
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceProperties(VkPhysicalDevice physicalDevice,
                                                              VkPhysicalDeviceProperties* pProperties) {
  *pProperties = device_caps(pdev(physicalDevice)).properties;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceProperties2(VkPhysicalDevice physicalDevice,
                                                               VkPhysicalDeviceProperties2* pProperties) {
  const DeviceCaps& c = device_caps(pdev(physicalDevice));
  pProperties->properties = c.properties;
  fill_properties_chain(pProperties->pNext, c.p11, c.p12, c.p13);
  // Structures whose member names differ from the VulkanNNProperties ones.
  for (auto* s = static_cast<VkBaseOutStructure*>(pProperties->pNext); s; s = s->pNext) {
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES) {
      auto* sp = reinterpret_cast<VkPhysicalDeviceSubgroupProperties*>(s);
      sp->subgroupSize = c.p11.subgroupSize;
      sp->supportedStages = c.p11.subgroupSupportedStages;
      sp->supportedOperations = c.p11.subgroupSupportedOperations;
      sp->quadOperationsInAllStages = c.p11.subgroupQuadOperationsInAllStages;
    }
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ROBUSTNESS_2_PROPERTIES_EXT) {
      auto* rp = reinterpret_cast<VkPhysicalDeviceRobustness2PropertiesEXT*>(s);
      // Every access is one 32-bit word checked as a whole against the exact
      // range (a + 4 <= range): the range is not rounded up, which is alignment 1.
      rp->robustStorageBufferAccessSizeAlignment = 1;
      rp->robustUniformBufferAccessSizeAlignment = 1;
    }
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PUSH_DESCRIPTOR_PROPERTIES_KHR)
      // The spec's minimum; pushed sets live in the command buffer's arena
      // (icd/cmd_push_descriptor.cpp), so any count would fit.
      reinterpret_cast<VkPhysicalDevicePushDescriptorPropertiesKHR*>(s)->maxPushDescriptors = 32;
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_PROPERTIES_EXT)
      reinterpret_cast<VkPhysicalDeviceCustomBorderColorPropertiesEXT*>(s)->maxCustomBorderColorSamplers =
          kMaxCustomBorderColorSamplers;  // icd/sampler.cpp counts them
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_PROPERTIES_EXT) {
      auto* gp = reinterpret_cast<VkPhysicalDeviceGraphicsPipelineLibraryPropertiesEXT*>(s);
      // Linking without LINK_TIME_OPTIMIZATION shares the libraries' compiled
      // shaders; nothing is compiled.
      gp->graphicsPipelineLibraryFastLinking = VK_TRUE;
      // Interpolation is decided by the fragment stage's input decorations
      // alone (fill_interface in icd/graphics_pipeline.cpp), so the vertex
      // stage's Flat / NoPerspective need not match.
      gp->graphicsPipelineLibraryIndependentInterpolationDecoration = VK_TRUE;
    }
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_PROPERTIES_EXT) {
      auto* pv = reinterpret_cast<VkPhysicalDeviceProvokingVertexPropertiesEXT*>(s);
      // The mode is per draw (raster::DrawState), so pipelines of one render
      // pass may differ.
      pv->provokingVertexModePerPipeline = VK_TRUE;
      pv->transformFeedbackPreservesTriangleFanProvokingVertex = VK_FALSE;
    }
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_PROPERTIES_EXT)
      // Line end points snap to 1/256 pixel like every vertex (raster/line_setup.cpp).
      reinterpret_cast<VkPhysicalDeviceLineRasterizationPropertiesEXT*>(s)->lineSubPixelPrecisionBits = 8;
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_PROPERTIES_EXT)
      // The topology is read per draw (raster::Renderer::draw), whatever class
      // the pipeline was created with (ExtendedDynamicState3.TopologyOfAnotherClass).
      reinterpret_cast<VkPhysicalDeviceExtendedDynamicState3PropertiesEXT*>(s)->dynamicPrimitiveTopologyUnrestricted =
          VK_TRUE;
    if (s->sType == VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VERTEX_ATTRIBUTE_DIVISOR_PROPERTIES_EXT)
      // The element index is first_instance + instance / divisor in 64 bits (raster/vertex_fetch.cpp).
      reinterpret_cast<VkPhysicalDeviceVertexAttributeDivisorPropertiesEXT*>(s)->maxVertexAttribDivisor = UINT32_MAX;
  }
}

static const VkQueueFamilyProperties kQueueFamily = {
    VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT | VK_QUEUE_TRANSFER_BIT,
    2,      // queues, each with its own worker thread
    64,     // timestampValidBits
    {1, 1, 1},
};

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceQueueFamilyProperties(VkPhysicalDevice, uint32_t* pCount,
                                                                         VkQueueFamilyProperties* pProps) {
  fill_array(pCount, pProps, &kQueueFamily, 1);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceQueueFamilyProperties2(VkPhysicalDevice, uint32_t* pCount,
                                                                          VkQueueFamilyProperties2* pProps) {
  if (!pProps) {
    *pCount = 1;
    return;
  }
  if (*pCount == 0) return;
  pProps[0].queueFamilyProperties = kQueueFamily;
  *pCount = 1;
}

static void memory_properties(const PhysicalDevice* pd, VkPhysicalDeviceMemoryProperties* m) {
  *m = {};
  m->memoryHeapCount = 1;
  m->memoryHeaps[0].size = pd->heap_size;
  m->memoryHeaps[0].flags = VK_MEMORY_HEAP_DEVICE_LOCAL_BIT;
  m->memoryTypeCount = kMemoryTypeCount;
  m->memoryTypes[0].heapIndex = 0;
  m->memoryTypes[0].propertyFlags = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                    VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceMemoryProperties(VkPhysicalDevice physicalDevice,
                                                                    VkPhysicalDeviceMemoryProperties* pProps) {
  memory_properties(pdev(physicalDevice), pProps);
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceMemoryProperties2(VkPhysicalDevice physicalDevice,
                                                                     VkPhysicalDeviceMemoryProperties2* pProps) {
  memory_properties(pdev(physicalDevice), &pProps->memoryProperties);
  // VK_EXT_memory_budget (api_memory_budget_test).
  if (auto* b = find_in_chain_mut<VkPhysicalDeviceMemoryBudgetPropertiesEXT>(
          pProps->pNext, VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MEMORY_BUDGET_PROPERTIES_EXT))
    fill_memory_budget(pdev(physicalDevice), b);
}

// No external memory, fence or semaphore handle types are supported: report none.
VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceExternalBufferProperties(
    VkPhysicalDevice, const VkPhysicalDeviceExternalBufferInfo*, VkExternalBufferProperties* pProps) {
  pProps->externalMemoryProperties = {};
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceExternalFenceProperties(
    VkPhysicalDevice, const VkPhysicalDeviceExternalFenceInfo*, VkExternalFenceProperties* pProps) {
  pProps->exportFromImportedHandleTypes = 0;
  pProps->compatibleHandleTypes = 0;
  pProps->externalFenceFeatures = 0;
}

VKAPI_ATTR void VKAPI_CALL mosaic_GetPhysicalDeviceExternalSemaphoreProperties(
    VkPhysicalDevice, const VkPhysicalDeviceExternalSemaphoreInfo*, VkExternalSemaphoreProperties* pProps) {
  pProps->exportFromImportedHandleTypes = 0;
  pProps->compatibleHandleTypes = 0;
  pProps->externalSemaphoreFeatures = 0;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceToolProperties(VkPhysicalDevice, uint32_t* pCount,
                                                                      VkPhysicalDeviceToolProperties*) {
  *pCount = 0;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumerateDeviceExtensionProperties(VkPhysicalDevice, const char* pLayerName,
                                                                          uint32_t* pCount,
                                                                          VkExtensionProperties* pProps) {
  if (pLayerName) return VK_ERROR_LAYER_NOT_PRESENT;
  return fill_array(pCount, pProps, kDeviceExtensions, kDeviceExtensionCount);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_EnumerateDeviceLayerProperties(VkPhysicalDevice, uint32_t* pCount,
                                                                      VkLayerProperties*) {
  *pCount = 0;
  return VK_SUCCESS;
}
