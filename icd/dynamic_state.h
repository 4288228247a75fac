// Dynamic state (Vulkan 1.3 core, extended dynamic state 1 and 2 included, and
// the states of VK_EXT_extended_dynamic_state3 the rasterizer has).
// A pipeline lists which groups of raster::DrawState are dynamic; binding it
// overwrites only the static ones, and vkCmdSet* writes the dynamic ones.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>

#include "raster/draw.h"

namespace mosaic {

enum DynamicBit : uint64_t {
  kDynViewport = 1u << 0,
  kDynScissor = 1u << 1,
  kDynLineWidth = 1u << 2,
  kDynDepthBias = 1u << 3,
  kDynBlendConstants = 1u << 4,
  kDynDepthBounds = 1u << 5,
  kDynStencilCompareMask = 1u << 6,
  kDynStencilWriteMask = 1u << 7,
  kDynStencilReference = 1u << 8,
  kDynCullMode = 1u << 9,
  kDynFrontFace = 1u << 10,
  kDynTopology = 1u << 11,
  kDynVertexStride = 1u << 12,
  kDynDepthTestEnable = 1u << 13,
  kDynDepthWriteEnable = 1u << 14,
  kDynDepthCompareOp = 1u << 15,
  kDynDepthBoundsTestEnable = 1u << 16,
  kDynStencilTestEnable = 1u << 17,
  kDynStencilOp = 1u << 18,
  kDynRasterizerDiscard = 1u << 19,
  kDynDepthBiasEnable = 1u << 20,
  kDynPrimitiveRestart = 1u << 21,
  // VK_EXT_extended_dynamic_state3.
  kDynTessellationDomainOrigin = 1u << 22,
  kDynDepthClampEnable = 1u << 23,
  kDynPolygonMode = 1u << 24,
  kDynRasterizationSamples = 1u << 25,
  kDynSampleMask = 1u << 26,
  kDynAlphaToCoverageEnable = 1u << 27,
  kDynAlphaToOneEnable = 1u << 28,
  kDynLogicOpEnable = 1u << 29,
  kDynColorBlendEnable = 1u << 30,
  kDynColorBlendEquation = 1u << 31,
  kDynColorWriteMask = 1ull << 32,
  kDynDepthClipEnable = 1ull << 33,
  kDynProvokingVertexMode = 1ull << 34,
  // VK_EXT_line_rasterization.
  kDynLineStipple = 1ull << 35,
  kDynViewportCount = 1ull << 36,  // VIEWPORT_WITH_COUNT: the count besides the viewports (kDynViewport)
  kDynScissorCount = 1ull << 37,
  kDynLineRasterizationMode = 1ull << 38,  // VK_EXT_extended_dynamic_state3 with VK_EXT_line_rasterization  // SCISSOR_WITH_COUNT: the count besides the scissors (kDynScissor)
};
inline constexpr uint64_t kDynLast = kDynLineRasterizationMode;

// VkPhysicalDeviceExtendedDynamicState3FeaturesEXT with the states above on.
void extended_dynamic_state3_features(VkPhysicalDeviceExtendedDynamicState3FeaturesEXT& f);

// The rasterizer's line mode of a VkLineRasterizationModeEXT (smooth lines,
// which are not reported, as the default ones).
raster::LineMode line_mode(VkLineRasterizationModeEXT m);

// The bits of a VkDynamicState, or 0 for one Mosaic does not support.
uint64_t dynamic_bit(VkDynamicState s);

// The groups that belong to the given parts of a graphics pipeline
// (VkGraphicsPipelineLibraryFlagsEXT), as the spec's "Graphics Pipeline
// Library" section assigns each dynamic state to one part: a library's
// dynamic states apply only to the parts it holds.
uint64_t dynamic_part_mask(VkGraphicsPipelineLibraryFlagsEXT parts);

// Copies the groups named in `mask` from `from` into `to`.
void copy_dynamic(uint64_t mask, const raster::DrawState& from, raster::DrawState& to);

}  // namespace mosaic
