// The fixed-function state of each part of a graphics pipeline. The members
// of VkGraphicsPipelineCreateInfo belong to the parts as the spec's "Graphics
// Pipeline Library" section says: vertex input interface (vertex input, input
// assembly), pre-rasterization shaders (viewport, rasterization), fragment
// shader (depth/stencil, sample shading) and fragment output interface (colour
// blend, the other multisample members). Each fill_* here has its copy_* list
// beside it, so a field added to one is seen next to the other.
#include "icd/graphics_state.h"

#include <algorithm>

#include "icd/dynamic_state.h"
#include "icd/object.h"
#include "icd/physical_device.h"

namespace mosaic {

namespace {

VkResult fill_vertex_input(const VkGraphicsPipelineCreateInfo& ci, raster::DrawState& s) {
  if (const VkPipelineVertexInputStateCreateInfo* vi = ci.pVertexInputState) {
    s.binding_count = 0;
    for (uint32_t i = 0; i < vi->vertexBindingDescriptionCount; ++i) {
      const VkVertexInputBindingDescription& b = vi->pVertexBindingDescriptions[i];
      if (b.binding >= raster::kMaxVertexBindings)
        MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: vertex binding %u beyond the limit", b.binding);
      s.bindings[b.binding] = {b.stride, b.inputRate == VK_VERTEX_INPUT_RATE_INSTANCE, 1};
      s.binding_count = std::max(s.binding_count, b.binding + 1);
    }
    if (vi->vertexAttributeDescriptionCount > raster::kMaxVertexAttributes)
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: too many vertex attributes");
    s.attribute_count = vi->vertexAttributeDescriptionCount;
    for (uint32_t i = 0; i < s.attribute_count; ++i) {
      const VkVertexInputAttributeDescription& a = vi->pVertexAttributeDescriptions[i];
      s.attributes[i] = {a.location, a.binding, raster::FormatId(a.format), a.offset};
    }
    // VK_EXT_vertex_attribute_divisor: per-instance bindings advance every
    // `divisor` instances (0: never); raster/vertex_fetch.cpp applies it.
    if (auto* dv = find_in_chain<VkPipelineVertexInputDivisorStateCreateInfoEXT>(
            vi->pNext, VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_DIVISOR_STATE_CREATE_INFO_EXT)) {
      for (uint32_t i = 0; i < dv->vertexBindingDivisorCount; ++i) {
        const VkVertexInputBindingDivisorDescriptionEXT& d = dv->pVertexBindingDivisors[i];
        if (d.binding >= raster::kMaxVertexBindings || !s.bindings[d.binding].per_instance)
          MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: divisor for binding %u, not a per-instance binding",
                      d.binding);
        s.bindings[d.binding].divisor = d.divisor;
      }
    }
  }
  if (const VkPipelineInputAssemblyStateCreateInfo* ia = ci.pInputAssemblyState) {
    // Adjacency topologies feed a geometry stage, patches tessellation stages
    // (checked at link time).
    if (ia->topology > VK_PRIMITIVE_TOPOLOGY_PATCH_LIST)
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: topology %d is not a VkPrimitiveTopology", int(ia->topology));
    s.topology = raster::Topology(ia->topology);
    s.primitive_restart = ia->primitiveRestartEnable;
  }
  return VK_SUCCESS;
}

void copy_vertex_input(const raster::DrawState& f, raster::DrawState& t) {
  t.binding_count = f.binding_count;
  std::copy(std::begin(f.bindings), std::end(f.bindings), t.bindings);
  t.attribute_count = f.attribute_count;
  std::copy(std::begin(f.attributes), std::end(f.attributes), t.attributes);
  t.topology = f.topology;
  t.primitive_restart = f.primitive_restart;
}

// Whether the create info makes `d` dynamic (its static values are then
// ignored and their pointers may be anything).
bool is_dynamic(const VkGraphicsPipelineCreateInfo& ci, VkDynamicState d) {
  if (const VkPipelineDynamicStateCreateInfo* ds = ci.pDynamicState)
    for (uint32_t i = 0; i < ds->dynamicStateCount; ++i)
      if (ds->pDynamicStates[i] == d) return true;
  return false;
}

VkResult fill_pre_rasterization(const VkGraphicsPipelineCreateInfo& ci, const DeviceCaps& caps, raster::DrawState& s) {
  if (const VkPipelineViewportStateCreateInfo* vp = ci.pViewportState) {
    // Counts made dynamic by VIEWPORT_WITH_COUNT / SCISSOR_WITH_COUNT come from vkCmdSet* instead.
    const bool vp_count = !is_dynamic(ci, VK_DYNAMIC_STATE_VIEWPORT_WITH_COUNT);
    const bool sc_count = !is_dynamic(ci, VK_DYNAMIC_STATE_SCISSOR_WITH_COUNT);
    if ((vp_count && vp->viewportCount > raster::kMaxViewports) || (sc_count && vp->scissorCount > raster::kMaxViewports))
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: %u viewports and %u scissors, maxViewports is %u",
                  vp->viewportCount, vp->scissorCount, raster::kMaxViewports);
    if (vp_count) s.viewport_count = vp->viewportCount;
    if (sc_count) s.scissor_count = vp->scissorCount;
    if (vp_count && vp->pViewports && !is_dynamic(ci, VK_DYNAMIC_STATE_VIEWPORT))
      for (uint32_t i = 0; i < s.viewport_count; ++i) {
        const VkViewport& v = vp->pViewports[i];
        s.viewports[i] = {v.x, v.y, v.width, v.height, v.minDepth, v.maxDepth};
      }
    if (sc_count && vp->pScissors && !is_dynamic(ci, VK_DYNAMIC_STATE_SCISSOR))
      for (uint32_t i = 0; i < s.scissor_count; ++i) {
        const VkRect2D& r = vp->pScissors[i];
        s.scissors[i] = {r.offset.x, r.offset.y, r.extent.width, r.extent.height};
      }
  }
  if (const VkPipelineRasterizationStateCreateInfo* rs = ci.pRasterizationState) {
    s.rasterizer_discard = rs->rasterizerDiscardEnable;
    s.depth_clamp = rs->depthClampEnable && caps.features.depthClamp;
    // VK_EXT_depth_clip_enable decouples clipping from clamping; without it
    // depth clipping is on exactly when depth clamping is off.
    auto* dc = find_in_chain<VkPipelineRasterizationDepthClipStateCreateInfoEXT>(
        rs->pNext, VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_DEPTH_CLIP_STATE_CREATE_INFO_EXT);
    s.depth_clip = dc ? bool(dc->depthClipEnable) : !s.depth_clamp;
    s.depth_clip_follows_clamp = !dc;  // a dynamic clamp decides clipping too (vkCmdSetDepthClampEnableEXT)
    s.polygon_mode = raster::PolygonMode(rs->polygonMode);
    s.cull_mode = raster::CullMode(rs->cullMode & 3);
    s.front_face_clockwise = rs->frontFace == VK_FRONT_FACE_CLOCKWISE;
    s.depth_bias_enable = rs->depthBiasEnable;
    s.depth_bias_constant = rs->depthBiasConstantFactor;
    s.depth_bias_clamp = rs->depthBiasClamp;
    s.depth_bias_slope = rs->depthBiasSlopeFactor;
    s.line.width = rs->lineWidth;
    // VK_EXT_line_rasterization: absent means the default (non-strict) lines.
    if (auto* ls = find_in_chain<VkPipelineRasterizationLineStateCreateInfoEXT>(
            rs->pNext, VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_LINE_STATE_CREATE_INFO_EXT)) {
      s.line.mode = line_mode(ls->lineRasterizationMode);
      s.line.stipple_factor = ls->lineStippleFactor;
      s.line.stipple_pattern = ls->lineStipplePattern;
    }
    // VK_EXT_provoking_vertex: absent means the first vertex.
    auto* pv = find_in_chain<VkPipelineRasterizationProvokingVertexStateCreateInfoEXT>(
        rs->pNext, VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_PROVOKING_VERTEX_STATE_CREATE_INFO_EXT);
    s.provoking_vertex_last = pv && pv->provokingVertexMode == VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT;
  }
  // Tessellation: the patch size and the domain origin (the stages' modes are
  // merged at link time). The structure is ignored without tessellation stages.
  bool tess = false;
  for (uint32_t i = 0; i < ci.stageCount && ci.pStages; ++i)
    tess |= ci.pStages[i].stage == VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
  if (const VkPipelineTessellationStateCreateInfo* ts = tess ? ci.pTessellationState : nullptr) {
    s.tessellation.patch_control_points = ts->patchControlPoints;
    auto* o = find_in_chain<VkPipelineTessellationDomainOriginStateCreateInfo>(
        ts->pNext, VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_DOMAIN_ORIGIN_STATE_CREATE_INFO);
    s.tessellation.mode.lower_left_origin = o && o->domainOrigin == VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT;
  }
  return VK_SUCCESS;
}

void copy_pre_rasterization(const raster::DrawState& f, raster::DrawState& t) {
  std::copy(std::begin(f.viewports), std::end(f.viewports), t.viewports);
  std::copy(std::begin(f.scissors), std::end(f.scissors), t.scissors);
  t.viewport_count = f.viewport_count;
  t.scissor_count = f.scissor_count;
  t.rasterizer_discard = f.rasterizer_discard;
  t.depth_clamp = f.depth_clamp;
  t.depth_clip = f.depth_clip;
  t.depth_clip_follows_clamp = f.depth_clip_follows_clamp;
  t.polygon_mode = f.polygon_mode;
  t.cull_mode = f.cull_mode;
  t.front_face_clockwise = f.front_face_clockwise;
  t.depth_bias_enable = f.depth_bias_enable;
  t.depth_bias_constant = f.depth_bias_constant;
  t.depth_bias_clamp = f.depth_bias_clamp;
  t.depth_bias_slope = f.depth_bias_slope;
  t.line = f.line;
  t.provoking_vertex_last = f.provoking_vertex_last;
  t.tessellation = f.tessellation;
}

raster::StencilFace stencil_face(const VkStencilOpState& s) {
  return {raster::StencilOp(s.failOp), raster::StencilOp(s.passOp), raster::StencilOp(s.depthFailOp),
          raster::CompareOp(s.compareOp), s.compareMask, s.writeMask, s.reference};
}

void fill_fragment_shader(const VkGraphicsPipelineCreateInfo& ci, raster::DrawState& s) {
  if (const VkPipelineMultisampleStateCreateInfo* ms = ci.pMultisampleState) {
    s.sample_shading_enable = ms->sampleShadingEnable;
    s.min_sample_shading = ms->minSampleShading;
  }
  if (const VkPipelineDepthStencilStateCreateInfo* ds = ci.pDepthStencilState) {
    s.depth_test = ds->depthTestEnable;
    s.depth_write = ds->depthWriteEnable;
    s.depth_compare = raster::CompareOp(ds->depthCompareOp);
    s.depth_bounds_test = ds->depthBoundsTestEnable;
    s.min_depth_bounds = ds->minDepthBounds;
    s.max_depth_bounds = ds->maxDepthBounds;
    s.stencil_test = ds->stencilTestEnable;
    s.front = stencil_face(ds->front);
    s.back = stencil_face(ds->back);
  }
}

void copy_fragment_shader(const raster::DrawState& f, raster::DrawState& t) {
  t.sample_shading_enable = f.sample_shading_enable;
  t.min_sample_shading = f.min_sample_shading;
  t.depth_test = f.depth_test;
  t.depth_write = f.depth_write;
  t.depth_compare = f.depth_compare;
  t.depth_bounds_test = f.depth_bounds_test;
  t.min_depth_bounds = f.min_depth_bounds;
  t.max_depth_bounds = f.max_depth_bounds;
  t.stencil_test = f.stencil_test;
  t.front = f.front;
  t.back = f.back;
}

void fill_fragment_output(const VkGraphicsPipelineCreateInfo& ci, raster::DrawState& s) {
  if (const VkPipelineMultisampleStateCreateInfo* ms = ci.pMultisampleState) {
    s.rasterization_samples = uint32_t(ms->rasterizationSamples);
    s.sample_mask = ms->pSampleMask ? ms->pSampleMask[0] : 0xffffffffu;
    s.alpha_to_coverage = ms->alphaToCoverageEnable;
    s.alpha_to_one = ms->alphaToOneEnable;
  }
  if (const VkPipelineColorBlendStateCreateInfo* cb = ci.pColorBlendState) {
    s.logic_op_enable = cb->logicOpEnable;
    s.logic_op = raster::LogicOp(cb->logicOp);
    // pAttachments may be null when its members are all dynamic (VK_EXT_extended_dynamic_state3).
    for (uint32_t i = 0; cb->pAttachments && i < cb->attachmentCount && i < raster::kMaxColorAttachments; ++i) {
      const VkPipelineColorBlendAttachmentState& a = cb->pAttachments[i];
      s.blend[i] = {bool(a.blendEnable), raster::BlendFactor(a.srcColorBlendFactor),
                    raster::BlendFactor(a.dstColorBlendFactor), raster::BlendOp(a.colorBlendOp),
                    raster::BlendFactor(a.srcAlphaBlendFactor), raster::BlendFactor(a.dstAlphaBlendFactor),
                    raster::BlendOp(a.alphaBlendOp), uint8_t(a.colorWriteMask)};
    }
    for (int i = 0; i < 4; ++i) s.blend_constants[i] = cb->blendConstants[i];
  }
}

void copy_fragment_output(const raster::DrawState& f, raster::DrawState& t) {
  t.rasterization_samples = f.rasterization_samples;
  t.sample_mask = f.sample_mask;
  t.alpha_to_coverage = f.alpha_to_coverage;
  t.alpha_to_one = f.alpha_to_one;
  t.logic_op_enable = f.logic_op_enable;
  t.logic_op = f.logic_op;
  std::copy(std::begin(f.blend), std::end(f.blend), t.blend);
  std::copy(std::begin(f.blend_constants), std::end(f.blend_constants), t.blend_constants);
}

}  // namespace

VkResult fill_part_state(VkGraphicsPipelineLibraryFlagsEXT parts, const VkGraphicsPipelineCreateInfo& ci,
                         const DeviceCaps& caps, raster::DrawState& s) {
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT)
    if (VkResult r = fill_vertex_input(ci, s)) return r;
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT)
    if (VkResult r = fill_pre_rasterization(ci, caps, s)) return r;
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT) fill_fragment_shader(ci, s);
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT) fill_fragment_output(ci, s);
  return VK_SUCCESS;
}

void copy_part_state(VkGraphicsPipelineLibraryFlagsEXT parts, const raster::DrawState& from, raster::DrawState& to) {
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT) copy_vertex_input(from, to);
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT) copy_pre_rasterization(from, to);
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT) copy_fragment_shader(from, to);
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT) copy_fragment_output(from, to);
}

}  // namespace mosaic
