// The fixed-function state of a graphics pipeline, part by part
// (VK_EXT_graphics_pipeline_library): which create-info members fill which
// raster::DrawState fields, and the copy of a library's parts into the
// pipeline linked from it. A monolithic pipeline is all four parts at once.
#pragma once
#include <vulkan/vulkan.h>

#include "raster/draw.h"

namespace mosaic {

struct DeviceCaps;

inline constexpr VkGraphicsPipelineLibraryFlagsEXT kAllGraphicsParts =
    VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT |
    VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT |
    VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT | VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT;

// Fills the fields of `parts` from the create info's state structures; the
// fields of other parts stay as they are.
VkResult fill_part_state(VkGraphicsPipelineLibraryFlagsEXT parts, const VkGraphicsPipelineCreateInfo& ci,
                         const DeviceCaps& caps, raster::DrawState& s);

// Copies the fields of `parts` from a library's state into a linked pipeline's.
void copy_part_state(VkGraphicsPipelineLibraryFlagsEXT parts, const raster::DrawState& from, raster::DrawState& to);

}  // namespace mosaic
