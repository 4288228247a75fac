// vkCmdSet* for every dynamic state of Vulkan 1.3 core and the implemented ones
// of VK_EXT_extended_dynamic_state3, and the mapping of dynamic states to
// DrawState groups.
#include "icd/dynamic_state.h"

#include <algorithm>
#include <array>
#include <bit>

#include "icd/command_buffer.h"

using namespace mosaic;

namespace mosaic {

uint64_t dynamic_bit(VkDynamicState s) {
  switch (s) {
    case VK_DYNAMIC_STATE_VIEWPORT: return kDynViewport;
    case VK_DYNAMIC_STATE_VIEWPORT_WITH_COUNT: return kDynViewport | kDynViewportCount;
    case VK_DYNAMIC_STATE_SCISSOR: return kDynScissor;
    case VK_DYNAMIC_STATE_SCISSOR_WITH_COUNT: return kDynScissor | kDynScissorCount;
    case VK_DYNAMIC_STATE_LINE_WIDTH: return kDynLineWidth;
    case VK_DYNAMIC_STATE_DEPTH_BIAS: return kDynDepthBias;
    case VK_DYNAMIC_STATE_BLEND_CONSTANTS: return kDynBlendConstants;
    case VK_DYNAMIC_STATE_DEPTH_BOUNDS: return kDynDepthBounds;
    case VK_DYNAMIC_STATE_STENCIL_COMPARE_MASK: return kDynStencilCompareMask;
    case VK_DYNAMIC_STATE_STENCIL_WRITE_MASK: return kDynStencilWriteMask;
    case VK_DYNAMIC_STATE_STENCIL_REFERENCE: return kDynStencilReference;
    case VK_DYNAMIC_STATE_CULL_MODE: return kDynCullMode;
    case VK_DYNAMIC_STATE_FRONT_FACE: return kDynFrontFace;
    case VK_DYNAMIC_STATE_PRIMITIVE_TOPOLOGY: return kDynTopology;
    case VK_DYNAMIC_STATE_VERTEX_INPUT_BINDING_STRIDE: return kDynVertexStride;
    case VK_DYNAMIC_STATE_DEPTH_TEST_ENABLE: return kDynDepthTestEnable;
    case VK_DYNAMIC_STATE_DEPTH_WRITE_ENABLE: return kDynDepthWriteEnable;
    case VK_DYNAMIC_STATE_DEPTH_COMPARE_OP: return kDynDepthCompareOp;
    case VK_DYNAMIC_STATE_DEPTH_BOUNDS_TEST_ENABLE: return kDynDepthBoundsTestEnable;
    case VK_DYNAMIC_STATE_STENCIL_TEST_ENABLE: return kDynStencilTestEnable;
    case VK_DYNAMIC_STATE_STENCIL_OP: return kDynStencilOp;
    case VK_DYNAMIC_STATE_RASTERIZER_DISCARD_ENABLE: return kDynRasterizerDiscard;
    case VK_DYNAMIC_STATE_DEPTH_BIAS_ENABLE: return kDynDepthBiasEnable;
    case VK_DYNAMIC_STATE_PRIMITIVE_RESTART_ENABLE: return kDynPrimitiveRestart;
    case VK_DYNAMIC_STATE_LINE_STIPPLE_EXT: return kDynLineStipple;
    case VK_DYNAMIC_STATE_TESSELLATION_DOMAIN_ORIGIN_EXT: return kDynTessellationDomainOrigin;
    case VK_DYNAMIC_STATE_DEPTH_CLAMP_ENABLE_EXT: return kDynDepthClampEnable;
    case VK_DYNAMIC_STATE_POLYGON_MODE_EXT: return kDynPolygonMode;
    case VK_DYNAMIC_STATE_RASTERIZATION_SAMPLES_EXT: return kDynRasterizationSamples;
    case VK_DYNAMIC_STATE_SAMPLE_MASK_EXT: return kDynSampleMask;
    case VK_DYNAMIC_STATE_ALPHA_TO_COVERAGE_ENABLE_EXT: return kDynAlphaToCoverageEnable;
    case VK_DYNAMIC_STATE_ALPHA_TO_ONE_ENABLE_EXT: return kDynAlphaToOneEnable;
    case VK_DYNAMIC_STATE_LOGIC_OP_ENABLE_EXT: return kDynLogicOpEnable;
    case VK_DYNAMIC_STATE_COLOR_BLEND_ENABLE_EXT: return kDynColorBlendEnable;
    case VK_DYNAMIC_STATE_COLOR_BLEND_EQUATION_EXT: return kDynColorBlendEquation;
    case VK_DYNAMIC_STATE_COLOR_WRITE_MASK_EXT: return kDynColorWriteMask;
    case VK_DYNAMIC_STATE_DEPTH_CLIP_ENABLE_EXT: return kDynDepthClipEnable;
    case VK_DYNAMIC_STATE_PROVOKING_VERTEX_MODE_EXT: return kDynProvokingVertexMode;
    case VK_DYNAMIC_STATE_LINE_RASTERIZATION_MODE_EXT: return kDynLineRasterizationMode;
    default: return 0;
  }
}

uint64_t dynamic_part_mask(VkGraphicsPipelineLibraryFlagsEXT parts) {
  constexpr uint64_t kVertexInput = kDynTopology | kDynVertexStride | kDynPrimitiveRestart;
  constexpr uint64_t kPreRasterization = kDynViewport | kDynScissor | kDynLineWidth | kDynDepthBias | kDynCullMode |
                                         kDynFrontFace | kDynRasterizerDiscard | kDynDepthBiasEnable |
                                         kDynTessellationDomainOrigin | kDynDepthClampEnable | kDynPolygonMode |
                                         kDynDepthClipEnable | kDynProvokingVertexMode | kDynLineStipple |
                                         kDynViewportCount | kDynScissorCount | kDynLineRasterizationMode;
  constexpr uint64_t kFragmentShader = kDynDepthBounds | kDynStencilCompareMask | kDynStencilWriteMask |
                                       kDynStencilReference | kDynDepthTestEnable | kDynDepthWriteEnable |
                                       kDynDepthCompareOp | kDynDepthBoundsTestEnable | kDynStencilTestEnable |
                                       kDynStencilOp;
  // The multisample state's members are Mosaic's fragment output fields
  // (icd/graphics_state.cpp), so their dynamic states are placed there too.
  constexpr uint64_t kFragmentOutput = kDynBlendConstants | kDynRasterizationSamples | kDynSampleMask |
                                       kDynAlphaToCoverageEnable | kDynAlphaToOneEnable | kDynLogicOpEnable |
                                       kDynColorBlendEnable | kDynColorBlendEquation | kDynColorWriteMask;
  // Every group in exactly one part: a new DynamicBit must be placed here.
  constexpr uint64_t kAll = kVertexInput | kPreRasterization | kFragmentShader | kFragmentOutput;
  static_assert(kAll == (kDynLast << 1) - 1 &&
                std::popcount(kAll) == std::popcount(kVertexInput) + std::popcount(kPreRasterization) +
                                           std::popcount(kFragmentShader) + std::popcount(kFragmentOutput));
  uint64_t m = 0;
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT) m |= kVertexInput;
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT) m |= kPreRasterization;
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT) m |= kFragmentShader;
  if (parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT) m |= kFragmentOutput;
  return m;
}

void copy_dynamic(uint64_t m, const raster::DrawState& f, raster::DrawState& t) {
  if (m & kDynViewport) std::copy(std::begin(f.viewports), std::end(f.viewports), t.viewports);
  if (m & kDynScissor) std::copy(std::begin(f.scissors), std::end(f.scissors), t.scissors);
  if (m & kDynViewportCount) t.viewport_count = f.viewport_count;
  if (m & kDynScissorCount) t.scissor_count = f.scissor_count;
  if (m & kDynLineWidth) t.line.width = f.line.width;
  if (m & kDynLineRasterizationMode) t.line.mode = f.line.mode;
  if (m & kDynLineStipple) {
    t.line.stipple_factor = f.line.stipple_factor;
    t.line.stipple_pattern = f.line.stipple_pattern;
  }
  if (m & kDynDepthBias) {
    t.depth_bias_constant = f.depth_bias_constant;
    t.depth_bias_clamp = f.depth_bias_clamp;
    t.depth_bias_slope = f.depth_bias_slope;
  }
  if (m & kDynBlendConstants)
    for (int i = 0; i < 4; ++i) t.blend_constants[i] = f.blend_constants[i];
  if (m & kDynDepthBounds) {
    t.min_depth_bounds = f.min_depth_bounds;
    t.max_depth_bounds = f.max_depth_bounds;
  }
  if (m & kDynStencilCompareMask) t.front.compare_mask = f.front.compare_mask, t.back.compare_mask = f.back.compare_mask;
  if (m & kDynStencilWriteMask) t.front.write_mask = f.front.write_mask, t.back.write_mask = f.back.write_mask;
  if (m & kDynStencilReference) t.front.reference = f.front.reference, t.back.reference = f.back.reference;
  if (m & kDynCullMode) t.cull_mode = f.cull_mode;
  if (m & kDynFrontFace) t.front_face_clockwise = f.front_face_clockwise;
  if (m & kDynTopology) t.topology = f.topology;
  if (m & kDynVertexStride)
    for (uint32_t i = 0; i < raster::kMaxVertexBindings; ++i) t.bindings[i].stride = f.bindings[i].stride;
  if (m & kDynDepthTestEnable) t.depth_test = f.depth_test;
  if (m & kDynDepthWriteEnable) t.depth_write = f.depth_write;
  if (m & kDynDepthCompareOp) t.depth_compare = f.depth_compare;
  if (m & kDynDepthBoundsTestEnable) t.depth_bounds_test = f.depth_bounds_test;
  if (m & kDynStencilTestEnable) t.stencil_test = f.stencil_test;
  if (m & kDynStencilOp) {
    auto ops = [](const raster::StencilFace& from, raster::StencilFace& to) {
      to.fail = from.fail, to.pass = from.pass, to.depth_fail = from.depth_fail, to.compare = from.compare;
    };
    ops(f.front, t.front);
    ops(f.back, t.back);
  }
  if (m & kDynRasterizerDiscard) t.rasterizer_discard = f.rasterizer_discard;
  if (m & kDynDepthBiasEnable) t.depth_bias_enable = f.depth_bias_enable;
  if (m & kDynPrimitiveRestart) t.primitive_restart = f.primitive_restart;
  if (m & kDynTessellationDomainOrigin) t.tessellation.mode.lower_left_origin = f.tessellation.mode.lower_left_origin;
  if (m & kDynDepthClampEnable) t.depth_clamp = f.depth_clamp;
  if (m & kDynPolygonMode) t.polygon_mode = f.polygon_mode;
  if (m & kDynRasterizationSamples) t.rasterization_samples = f.rasterization_samples;
  if (m & kDynSampleMask) t.sample_mask = f.sample_mask;
  if (m & kDynAlphaToCoverageEnable) t.alpha_to_coverage = f.alpha_to_coverage;
  if (m & kDynAlphaToOneEnable) t.alpha_to_one = f.alpha_to_one;
  if (m & kDynLogicOpEnable) t.logic_op_enable = f.logic_op_enable;
  for (uint32_t a = 0; a < raster::kMaxColorAttachments; ++a) {
    const raster::BlendAttachment& fb = f.blend[a];
    raster::BlendAttachment& tb = t.blend[a];
    if (m & kDynColorBlendEnable) tb.enable = fb.enable;
    if (m & kDynColorBlendEquation) {
      tb.src_color = fb.src_color, tb.dst_color = fb.dst_color, tb.color_op = fb.color_op;
      tb.src_alpha = fb.src_alpha, tb.dst_alpha = fb.dst_alpha, tb.alpha_op = fb.alpha_op;
    }
    if (m & kDynColorWriteMask) tb.write_mask = fb.write_mask;
  }
  if (m & kDynDepthClipEnable) {
    t.depth_clip = f.depth_clip;
    t.depth_clip_follows_clamp = false;  // set by the command buffer, not derived from the clamp
  }
  if (m & kDynProvokingVertexMode) t.provoking_vertex_last = f.provoking_vertex_last;
}

void extended_dynamic_state3_features(VkPhysicalDeviceExtendedDynamicState3FeaturesEXT& f) {
  // Each is a DrawState field the engine reads per draw (tests/api/dynamic_state3_test.cpp).
  f.extendedDynamicState3TessellationDomainOrigin = VK_TRUE;
  f.extendedDynamicState3DepthClampEnable = VK_TRUE;
  f.extendedDynamicState3PolygonMode = VK_TRUE;
  f.extendedDynamicState3RasterizationSamples = VK_TRUE;
  f.extendedDynamicState3SampleMask = VK_TRUE;
  f.extendedDynamicState3AlphaToCoverageEnable = VK_TRUE;
  f.extendedDynamicState3AlphaToOneEnable = VK_TRUE;
  f.extendedDynamicState3LogicOpEnable = VK_TRUE;
  f.extendedDynamicState3ColorBlendEnable = VK_TRUE;
  f.extendedDynamicState3ColorBlendEquation = VK_TRUE;
  f.extendedDynamicState3ColorWriteMask = VK_TRUE;
  f.extendedDynamicState3DepthClipEnable = VK_TRUE;
  f.extendedDynamicState3ProvokingVertexMode = VK_TRUE;
  f.extendedDynamicState3LineRasterizationMode = VK_TRUE;
}

raster::LineMode line_mode(VkLineRasterizationModeEXT m) {
  switch (m) {
    case VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT: return raster::LineMode::Rectangular;
    case VK_LINE_RASTERIZATION_MODE_BRESENHAM_EXT: return raster::LineMode::Bresenham;
    default: return raster::LineMode::Default;
  }
}

}  // namespace mosaic

namespace {

// Each vkCmdSet* records a small command that edits the current draw state.
template <class F>
struct CmdSetState : Cmd {
  F edit;
  explicit CmdSetState(F f) : edit(f) {}
  void run(ExecContext& ctx) const { edit(ctx.draw_state); }
};

template <class F>
void record_set(VkCommandBuffer commandBuffer, F edit) {
  record<CmdSetState<F>>(cmd_buffer(commandBuffer), edit);
}

// Viewports (or scissors) first .. first + count - 1, and with `with_count`
// the count too; those past maxViewports (invalid usage) are dropped.
template <class T, class V, class Convert>
void set_range(VkCommandBuffer cb, uint32_t first, uint32_t count, const V* v, bool with_count, Convert convert,
               T (raster::DrawState::*array)[raster::kMaxViewports], uint32_t raster::DrawState::*count_member) {
  first = std::min(first, raster::kMaxViewports);
  count = std::min(count, raster::kMaxViewports - first);
  std::array<T, raster::kMaxViewports> values{};
  for (uint32_t i = 0; i < count; ++i) values[i] = convert(v[i]);
  record_set(cb, [=](raster::DrawState& s) {
    for (uint32_t i = 0; i < count; ++i) (s.*array)[first + i] = values[i];
    if (with_count) s.*count_member = count;
  });
}

raster::Viewport to_viewport(const VkViewport& v) { return {v.x, v.y, v.width, v.height, v.minDepth, v.maxDepth}; }
raster::Rect to_rect(const VkRect2D& r) { return {r.offset.x, r.offset.y, r.extent.width, r.extent.height}; }

raster::StencilFace* faces(raster::DrawState& s, VkStencilFaceFlags f, int i) {
  if (i == 0) return (f & VK_STENCIL_FACE_FRONT_BIT) ? &s.front : nullptr;
  return (f & VK_STENCIL_FACE_BACK_BIT) ? &s.back : nullptr;
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetViewport(VkCommandBuffer cb, uint32_t first, uint32_t count,
                                                 const VkViewport* v) {
  set_range(cb, first, count, v, false, to_viewport, &raster::DrawState::viewports, &raster::DrawState::viewport_count);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetViewportWithCount(VkCommandBuffer cb, uint32_t count, const VkViewport* v) {
  set_range(cb, 0, count, v, true, to_viewport, &raster::DrawState::viewports, &raster::DrawState::viewport_count);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetScissor(VkCommandBuffer cb, uint32_t first, uint32_t count, const VkRect2D* r) {
  set_range(cb, first, count, r, false, to_rect, &raster::DrawState::scissors, &raster::DrawState::scissor_count);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetScissorWithCount(VkCommandBuffer cb, uint32_t count, const VkRect2D* r) {
  set_range(cb, 0, count, r, true, to_rect, &raster::DrawState::scissors, &raster::DrawState::scissor_count);
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetLineWidth(VkCommandBuffer cb, float w) {
  record_set(cb, [w](raster::DrawState& s) { s.line.width = w; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetLineStippleEXT(VkCommandBuffer cb, uint32_t factor, uint16_t pattern) {
  record_set(cb, [=](raster::DrawState& s) {
    s.line.stipple_factor = factor;
    s.line.stipple_pattern = pattern;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthBias(VkCommandBuffer cb, float constant, float clamp, float slope) {
  record_set(cb, [=](raster::DrawState& s) {
    s.depth_bias_constant = constant, s.depth_bias_clamp = clamp, s.depth_bias_slope = slope;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetBlendConstants(VkCommandBuffer cb, const float c[4]) {
  float k[4] = {c[0], c[1], c[2], c[3]};
  record_set(cb, [k0 = k[0], k1 = k[1], k2 = k[2], k3 = k[3]](raster::DrawState& s) {
    s.blend_constants[0] = k0, s.blend_constants[1] = k1, s.blend_constants[2] = k2, s.blend_constants[3] = k3;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthBounds(VkCommandBuffer cb, float lo, float hi) {
  record_set(cb, [=](raster::DrawState& s) { s.min_depth_bounds = lo, s.max_depth_bounds = hi; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetStencilCompareMask(VkCommandBuffer cb, VkStencilFaceFlags f, uint32_t v) {
  record_set(cb, [=](raster::DrawState& s) {
    for (int i = 0; i < 2; ++i)
      if (auto* face = faces(s, f, i)) face->compare_mask = v;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetStencilWriteMask(VkCommandBuffer cb, VkStencilFaceFlags f, uint32_t v) {
  record_set(cb, [=](raster::DrawState& s) {
    for (int i = 0; i < 2; ++i)
      if (auto* face = faces(s, f, i)) face->write_mask = v;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetStencilReference(VkCommandBuffer cb, VkStencilFaceFlags f, uint32_t v) {
  record_set(cb, [=](raster::DrawState& s) {
    for (int i = 0; i < 2; ++i)
      if (auto* face = faces(s, f, i)) face->reference = v;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetCullMode(VkCommandBuffer cb, VkCullModeFlags m) {
  record_set(cb, [m](raster::DrawState& s) { s.cull_mode = raster::CullMode(m & 3); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetFrontFace(VkCommandBuffer cb, VkFrontFace f) {
  record_set(cb, [f](raster::DrawState& s) { s.front_face_clockwise = f == VK_FRONT_FACE_CLOCKWISE; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetPrimitiveTopology(VkCommandBuffer cb, VkPrimitiveTopology t) {
  record_set(cb, [t](raster::DrawState& s) { s.topology = raster::Topology(t); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthTestEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.depth_test = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthWriteEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.depth_write = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthCompareOp(VkCommandBuffer cb, VkCompareOp op) {
  record_set(cb, [op](raster::DrawState& s) { s.depth_compare = raster::CompareOp(op); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthBoundsTestEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.depth_bounds_test = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetStencilTestEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.stencil_test = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetStencilOp(VkCommandBuffer cb, VkStencilFaceFlags f, VkStencilOp fail,
                                                  VkStencilOp pass, VkStencilOp depth_fail, VkCompareOp op) {
  record_set(cb, [=](raster::DrawState& s) {
    for (int i = 0; i < 2; ++i)
      if (auto* face = faces(s, f, i)) {
        face->fail = raster::StencilOp(fail);
        face->pass = raster::StencilOp(pass);
        face->depth_fail = raster::StencilOp(depth_fail);
        face->compare = raster::CompareOp(op);
      }
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetRasterizerDiscardEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.rasterizer_discard = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthBiasEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.depth_bias_enable = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetPrimitiveRestartEnable(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.primitive_restart = e; });
}

// VK_EXT_extended_dynamic_state3.
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetTessellationDomainOriginEXT(VkCommandBuffer cb, VkTessellationDomainOrigin o) {
  record_set(cb, [o](raster::DrawState& s) {
    s.tessellation.mode.lower_left_origin = o == VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT;
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthClampEnableEXT(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.depth_clamp = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetPolygonModeEXT(VkCommandBuffer cb, VkPolygonMode m) {
  if (m > VK_POLYGON_MODE_POINT) return;  // FILL_RECTANGLE_NV is not supported
  record_set(cb, [m](raster::DrawState& s) { s.polygon_mode = raster::PolygonMode(m); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetLineRasterizationModeEXT(VkCommandBuffer cb, VkLineRasterizationModeEXT m) {
  record_set(cb, [m](raster::DrawState& s) { s.line.mode = line_mode(m); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetRasterizationSamplesEXT(VkCommandBuffer cb, VkSampleCountFlagBits n) {
  record_set(cb, [n](raster::DrawState& s) { s.rasterization_samples = uint32_t(n); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetSampleMaskEXT(VkCommandBuffer cb, VkSampleCountFlagBits, const VkSampleMask* m) {
  if (!m) return;
  const uint32_t mask = m[0];  // at most 4 samples: the first word holds them all
  record_set(cb, [mask](raster::DrawState& s) { s.sample_mask = mask; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetAlphaToCoverageEnableEXT(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.alpha_to_coverage = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetAlphaToOneEnableEXT(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.alpha_to_one = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetLogicOpEnableEXT(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.logic_op_enable = e; });
}

namespace {

// The per-attachment blend commands: values for attachments first .. first +
// count - 1, copied into the command (the caller's array need not outlive it).
template <class T, class Apply>
void record_per_attachment(VkCommandBuffer commandBuffer, uint32_t first, uint32_t count, const T* values, Apply apply) {
  if (!values || first >= raster::kMaxColorAttachments) return;
  count = std::min(count, raster::kMaxColorAttachments - first);
  struct Values {
    T v[raster::kMaxColorAttachments];
  } copy{};
  std::copy(values, values + count, copy.v);
  record_set(commandBuffer, [first, count, copy, apply](raster::DrawState& s) {
    for (uint32_t i = 0; i < count; ++i) apply(s.blend[first + i], copy.v[i]);
  });
}

}  // namespace

VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetColorBlendEnableEXT(VkCommandBuffer cb, uint32_t first, uint32_t count,
                                                           const VkBool32* enables) {
  record_per_attachment(cb, first, count, enables, [](raster::BlendAttachment& b, VkBool32 e) { b.enable = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetColorBlendEquationEXT(VkCommandBuffer cb, uint32_t first, uint32_t count,
                                                             const VkColorBlendEquationEXT* eq) {
  record_per_attachment(cb, first, count, eq, [](raster::BlendAttachment& b, const VkColorBlendEquationEXT& e) {
    b.src_color = raster::BlendFactor(e.srcColorBlendFactor), b.dst_color = raster::BlendFactor(e.dstColorBlendFactor);
    b.color_op = raster::BlendOp(e.colorBlendOp);
    b.src_alpha = raster::BlendFactor(e.srcAlphaBlendFactor), b.dst_alpha = raster::BlendFactor(e.dstAlphaBlendFactor);
    b.alpha_op = raster::BlendOp(e.alphaBlendOp);
  });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetColorWriteMaskEXT(VkCommandBuffer cb, uint32_t first, uint32_t count,
                                                         const VkColorComponentFlags* masks) {
  record_per_attachment(cb, first, count, masks,
                        [](raster::BlendAttachment& b, VkColorComponentFlags m) { b.write_mask = uint8_t(m & 0xf); });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetDepthClipEnableEXT(VkCommandBuffer cb, VkBool32 e) {
  record_set(cb, [e](raster::DrawState& s) { s.depth_clip = e; });
}
VKAPI_ATTR void VKAPI_CALL mosaic_CmdSetProvokingVertexModeEXT(VkCommandBuffer cb, VkProvokingVertexModeEXT m) {
  record_set(cb, [m](raster::DrawState& s) { s.provoking_vertex_last = m == VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT; });
}
