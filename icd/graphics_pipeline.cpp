// vkCreateGraphicsPipelines: compiles the vertex and fragment stages, links
// them (unread varyings removed), and turns the fixed-function create info into
// a raster::DrawState.
#include "icd/dynamic_state.h"
#include "icd/physical_device.h"
#include "icd/pipeline.h"

using namespace mosaic;

namespace {

VkResult compile_stage(const VkPipelineShaderStageCreateInfo& s, abi::Stage stage, std::unique_ptr<Shader>& out) {
  const ShaderModule* sm = from_handle<ShaderModule>(s.module);
  if (!sm) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: stage without a shader module");
  CompileOptions opt;
  opt.entry_point = s.pName;
  opt.stage = stage;
  apply_specialization(s.pSpecializationInfo, opt);
  Status st = compile(*sm->module, opt, out);
  if (!st.is_ok())
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: %s: %s", status_code_name(st.code), st.message.c_str());
  return check_subgroup_size(s, out->reflection(), "vkCreateGraphicsPipelines");
}

// The varyings as the rasterizer interpolates them: the fragment stage's
// inputs decide interpolation; every slot the vertex stage writes is carried.
void fill_interface(const Shader& vs, const Shader* fs, raster::ShaderInterface& io) {
  io = raster::ShaderInterface{};
  const Reflection& v = vs.reflection();
  for (const ir::InterfaceVar& o : v.outputs)
    io.varying_count = std::max(io.varying_count, o.location * 4 + o.component + o.slots);
  io.writes_point_size = v.builtin_outputs & 2;
  io.writes_clip_distance = v.builtin_outputs & 8;
  if (!fs) return;
  const Reflection& f = fs->reflection();
  for (const ir::InterfaceVar& in : f.inputs) {
    uint32_t first = in.location * 4 + in.component;
    for (uint32_t k = 0; k < in.slots && first + k < raster::kMaxVaryingComponents; ++k) {
      raster::Varying& var = io.varyings[first + k];
      var.interpolation = in.flat ? raster::Interpolation::Flat
                                  : in.no_perspective ? raster::Interpolation::NoPerspective
                                                      : raster::Interpolation::Smooth;
      var.location = in.sample ? raster::InterpolationLocation::Sample
                               : in.centroid ? raster::InterpolationLocation::Centroid
                                             : raster::InterpolationLocation::Center;
    }
  }
  for (const ir::InterfaceVar& o : f.outputs) io.color_outputs |= 1u << o.location;
  io.fragment_discards = f.discards;
  io.fragment_writes_depth = f.builtin_outputs & 4;
  io.fragment_has_side_effects = f.has_side_effects;
  io.early_fragment_tests = f.early_fragment_tests;
}

raster::StencilFace stencil_face(const VkStencilOpState& s) {
  return {raster::StencilOp(s.failOp), raster::StencilOp(s.passOp), raster::StencilOp(s.depthFailOp),
          raster::CompareOp(s.compareOp), s.compareMask, s.writeMask, s.reference};
}

VkResult fill_state(const VkGraphicsPipelineCreateInfo& ci, const DeviceCaps& caps, Pipeline* p) {
  raster::DrawState& s = p->state;
  if (const VkPipelineDynamicStateCreateInfo* d = ci.pDynamicState)
    for (uint32_t i = 0; i < d->dynamicStateCount; ++i) {
      uint32_t bit = dynamic_bit(d->pDynamicStates[i]);
      if (!bit) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: dynamic state %d not supported",
                            int(d->pDynamicStates[i]));
      p->dynamic_mask |= bit;
    }
  if (const VkPipelineVertexInputStateCreateInfo* vi = ci.pVertexInputState) {
    s.binding_count = 0;
    for (uint32_t i = 0; i < vi->vertexBindingDescriptionCount; ++i) {
      const VkVertexInputBindingDescription& b = vi->pVertexBindingDescriptions[i];
      if (b.binding >= raster::kMaxVertexBindings) return VK_ERROR_UNKNOWN;
      s.bindings[b.binding] = {b.stride, b.inputRate == VK_VERTEX_INPUT_RATE_INSTANCE, 1};
      s.binding_count = std::max(s.binding_count, b.binding + 1);
    }
    s.attribute_count = vi->vertexAttributeDescriptionCount;
    if (s.attribute_count > raster::kMaxVertexAttributes) return VK_ERROR_UNKNOWN;
    for (uint32_t i = 0; i < s.attribute_count; ++i) {
      const VkVertexInputAttributeDescription& a = vi->pVertexAttributeDescriptions[i];
      s.attributes[i] = {a.location, a.binding, raster::FormatId(a.format), a.offset};
    }
  }
  if (const VkPipelineInputAssemblyStateCreateInfo* ia = ci.pInputAssemblyState) {
    if (ia->topology > VK_PRIMITIVE_TOPOLOGY_TRIANGLE_FAN)
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "vkCreateGraphicsPipelines: adjacency and patch topologies are not supported");
    s.topology = raster::Topology(ia->topology);
    s.primitive_restart = ia->primitiveRestartEnable;
  }
  if (const VkPipelineViewportStateCreateInfo* vp = ci.pViewportState) {
    if (vp->pViewports && vp->viewportCount) {
      const VkViewport& v = vp->pViewports[0];
      s.viewport = {v.x, v.y, v.width, v.height, v.minDepth, v.maxDepth};
    }
    if (vp->pScissors && vp->scissorCount) {
      const VkRect2D& r = vp->pScissors[0];
      s.scissor = {r.offset.x, r.offset.y, r.extent.width, r.extent.height};
    }
  }
  if (const VkPipelineRasterizationStateCreateInfo* rs = ci.pRasterizationState) {
    s.rasterizer_discard = rs->rasterizerDiscardEnable;
    s.depth_clamp = rs->depthClampEnable && caps.features.depthClamp;
    s.polygon_mode = raster::PolygonMode(rs->polygonMode);
    s.cull_mode = raster::CullMode(rs->cullMode & 3);
    s.front_face_clockwise = rs->frontFace == VK_FRONT_FACE_CLOCKWISE;
    s.depth_bias_enable = rs->depthBiasEnable;
    s.depth_bias_constant = rs->depthBiasConstantFactor;
    s.depth_bias_clamp = rs->depthBiasClamp;
    s.depth_bias_slope = rs->depthBiasSlopeFactor;
    s.line_width = rs->lineWidth;
  }
  if (const VkPipelineMultisampleStateCreateInfo* ms = ci.pMultisampleState) {
    s.sample_mask = ms->pSampleMask ? ms->pSampleMask[0] : 0xffffffffu;
    s.alpha_to_coverage = ms->alphaToCoverageEnable;
    s.alpha_to_one = ms->alphaToOneEnable;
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
  if (const VkPipelineColorBlendStateCreateInfo* cb = ci.pColorBlendState) {
    s.logic_op_enable = cb->logicOpEnable;
    s.logic_op = raster::LogicOp(cb->logicOp);
    for (uint32_t i = 0; i < cb->attachmentCount && i < raster::kMaxColorAttachments; ++i) {
      const VkPipelineColorBlendAttachmentState& a = cb->pAttachments[i];
      s.blend[i] = {bool(a.blendEnable), raster::BlendFactor(a.srcColorBlendFactor),
                    raster::BlendFactor(a.dstColorBlendFactor), raster::BlendOp(a.colorBlendOp),
                    raster::BlendFactor(a.srcAlphaBlendFactor), raster::BlendFactor(a.dstAlphaBlendFactor),
                    raster::BlendOp(a.alphaBlendOp), uint8_t(a.colorWriteMask)};
    }
    for (int i = 0; i < 4; ++i) s.blend_constants[i] = cb->blendConstants[i];
  }
  return VK_SUCCESS;
}

VkResult create_graphics_pipeline(VkDevice device, const VkGraphicsPipelineCreateInfo& ci,
                                  const VkAllocationCallbacks* pAllocator, VkPipeline* out) {
  const DeviceCaps& caps = device_caps(from_handle<Device>(device)->physical);
  Pipeline* p;
  if (VkResult r = create_object(device, pAllocator, &p)) return r;
  p->bind_point = VK_PIPELINE_BIND_POINT_GRAPHICS;
  VkResult r = VK_SUCCESS;
  try {
    for (uint32_t i = 0; i < ci.stageCount && r == VK_SUCCESS; ++i) {
      const VkPipelineShaderStageCreateInfo& st = ci.pStages[i];
      if (st.stage == VK_SHADER_STAGE_VERTEX_BIT)
        r = compile_stage(st, abi::Stage::kVertex, p->vertex);
      else if (st.stage == VK_SHADER_STAGE_FRAGMENT_BIT)
        r = compile_stage(st, abi::Stage::kFragment, p->fragment);
      else
        r = VK_ERROR_UNKNOWN;  // geometry and tessellation stages are not reported
    }
    if (r == VK_SUCCESS && !p->vertex) r = VK_ERROR_UNKNOWN;
    if (r == VK_SUCCESS && p->fragment) {
      Status st = eliminate_unread_outputs(*p->vertex, *p->fragment);
      if (!st.is_ok()) r = VK_ERROR_UNKNOWN;
    }
    if (r == VK_SUCCESS) r = fill_state(ci, caps, p);
  } catch (const std::bad_alloc&) {
    r = VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  if (r != VK_SUCCESS) {
    destroy_object(p, pAllocator);
    return r;
  }
  p->state.vertex = p->vertex->entry();
  if (p->fragment) p->state.fragment = p->fragment->entry();
  fill_interface(*p->vertex, p->fragment.get(), p->state.interface);
  *out = to_handle<VkPipeline>(p);
  return VK_SUCCESS;
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateGraphicsPipelines(VkDevice device, VkPipelineCache, uint32_t count,
                                                              const VkGraphicsPipelineCreateInfo* pCreateInfos,
                                                              const VkAllocationCallbacks* pAllocator,
                                                              VkPipeline* pPipelines) {
  return create_pipelines(count, pCreateInfos, pPipelines, [&](const auto& ci, VkPipeline* out) {
    return create_graphics_pipeline(device, ci, pAllocator, out);
  });
}
