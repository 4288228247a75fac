// The VK_EXT_extended_dynamic_state3 tests' fixture: a device with the
// extension, every reported state's feature and the features they need;
// pipelines from a Spec (static and dynamic state, tessellation, libraries),
// and rendering into a 32x32 RGBA8 target of 1 or 4 samples read back
// resolved. The tests compute the expected pixels themselves.
#pragma once
#include <functional>
#include <vector>

#include "api/raster_ext_util.h"

namespace mosaic_test::eds3 {

constexpr uint32_t kSize = 32;
constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;

struct Spec {
  std::vector<VkDynamicState> dynamic;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkSampleMask sample_mask = ~0u;
  bool alpha_to_coverage = false, alpha_to_one = false;
  bool depth_clamp = false;
  const void* rasterization_next = nullptr;
  VkPolygonMode polygon_mode = VK_POLYGON_MODE_FILL;
  bool logic_op_enable = false;
  VkLogicOp logic_op = VK_LOGIC_OP_COPY;
  VkPipelineColorBlendAttachmentState blend{VK_FALSE,
                                            VK_BLEND_FACTOR_ONE,
                                            VK_BLEND_FACTOR_ZERO,
                                            VK_BLEND_OP_ADD,
                                            VK_BLEND_FACTOR_ONE,
                                            VK_BLEND_FACTOR_ZERO,
                                            VK_BLEND_OP_ADD,
                                            0xf};
  // Tessellation (tess.vert, tess_tri.tesc, tess_tri_ccw.tese, geom.frag): patches of 3.
  bool tessellation = false;
  bool lower_left = false;  // VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT chained
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  // Non-zero: a graphics pipeline library of these parts (VkGraphicsPipelineLibraryFlagsEXT).
  VkGraphicsPipelineLibraryFlagsEXT library_parts = 0;
  VkResult expect = VK_SUCCESS;  // of vkCreateGraphicsPipelines
};

// A vertex of point_size.vert at pixel (x, y), gl_PointSize 1, colour (red, 255, 0, alpha).
inline FlatVertex vert(float x, float y, uint32_t red, float z = 0.5f, float alpha = 1.0f) {
  FlatVertex f = flat_vertex(x, y, kSize, red, z);
  f.pos[3] = 1.0f;
  f.color[3] = alpha;
  return f;
}

// Two triangles covering pixels [x0, x1) x [y0, y1) (edges on pixel boundaries).
inline std::vector<FlatVertex> rect(int x0, int y0, int x1, int y1, uint32_t red, float z = 0.5f, float alpha = 1.0f) {
  auto v = [&](int x, int y) { return vert(float(x), float(y), red, z, alpha); };
  return {v(x0, y0), v(x1, y0), v(x0, y1), v(x1, y0), v(x1, y1), v(x0, y1)};
}

inline uint8_t channel(uint32_t p, int c) { return uint8_t(p >> (8 * c)); }
inline bool inside(int x, int y, int x0, int y0, int x1, int y1) { return x >= x0 && x < x1 && y >= y0 && y < y1; }

// The extension's commands the tests call (members of the fixture, loaded in SetUp).
#define MOSAIC_EDS3_COMMANDS(X)                                                                                \
  X(CmdSetTessellationDomainOriginEXT)                                                                         \
  X(CmdSetDepthClampEnableEXT) X(CmdSetPolygonModeEXT) X(CmdSetRasterizationSamplesEXT) X(CmdSetSampleMaskEXT) \
      X(CmdSetAlphaToCoverageEnableEXT) X(CmdSetAlphaToOneEnableEXT) X(CmdSetLogicOpEnableEXT)                 \
          X(CmdSetColorBlendEnableEXT) X(CmdSetColorBlendEquationEXT) X(CmdSetColorWriteMaskEXT)               \
              X(CmdSetDepthClipEnableEXT) X(CmdSetProvokingVertexModeEXT) X(CmdSetLineRasterizationModeEXT)

class ExtendedDynamicState3 : public VkTest {
 protected:
  ExtendedDynamicState3();
  void SetUp() override;
  void TearDown() override;

  // A pipeline (or library) of `p`, destroyed in TearDown; null when creation failed.
  VkPipeline pipeline(const Spec& p);

  // A pipeline linked from libraries.
  VkPipeline link(const std::vector<VkPipeline>& libs);

  // A colour view of the whole image, destroyed in TearDown.
  VkImageView view_of(VkImage image);

  // Renders into a kSize x kSize RGBA8 target of `samples` samples (resolved
  // into a single-sampled image) cleared to `clear`; `record` binds and draws.
  // The (resolved) pixels, rows top to bottom.
  std::vector<uint32_t> render(VkSampleCountFlagBits samples, const VkClearColorValue& clear,
                               const std::function<void(VkCommandBuffer)>& record);

  // Binds a new vertex buffer holding `v` and draws it.
  void draw(VkCommandBuffer cb, const std::vector<FlatVertex>& v);

  // Draws `v` with the static pipeline `ps` and, after `set`, with the dynamic
  // one `pd`; the images must be equal. Returns the dynamic one.
  std::vector<uint32_t> same_as_static(VkPipeline ps, VkPipeline pd, VkSampleCountFlagBits samples,
                                       const VkClearColorValue& clear, const std::vector<FlatVertex>& v,
                                       const std::function<void(VkCommandBuffer)>& set);

  // Every pixel against want(x, y); reports the first few that differ.
  void expect_pixels(const std::vector<uint32_t>& img, const std::function<uint32_t(int, int)>& want, const char* what);

  VkPhysicalDeviceFeatures2 features2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan13Features features13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceExtendedDynamicState3FeaturesEXT eds3_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTENDED_DYNAMIC_STATE_3_FEATURES_EXT};
  VkPhysicalDeviceDepthClipEnableFeaturesEXT depth_clip_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DEPTH_CLIP_ENABLE_FEATURES_EXT};
  VkPhysicalDeviceProvokingVertexFeaturesEXT provoking_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
  VkPhysicalDeviceGraphicsPipelineLibraryFeaturesEXT gpl_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_FEATURES_EXT};
  VkPhysicalDeviceLineRasterizationFeaturesEXT lines_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_LINE_RASTERIZATION_FEATURES_EXT};
#define MOSAIC_MEMBER(name) PFN_vk##name name = nullptr;
  MOSAIC_EDS3_COMMANDS(MOSAIC_MEMBER)
#undef MOSAIC_MEMBER
  VkShaderModule modules_[6] = {};
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines_;
  std::vector<VkImageView> views_;
};

// The clear colour of most tests, and its RGBA8 pixel.
inline const VkClearColorValue kClear = {{10 / 255.0f, 20 / 255.0f, 30 / 255.0f, 40 / 255.0f}};
constexpr uint32_t kClearRgba = 10 | 20 << 8 | 30 << 16 | 40u << 24;

}  // namespace mosaic_test::eds3
