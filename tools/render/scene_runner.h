// Renders a small scene offscreen on one Vulkan driver, chosen by its ICD
// manifest, in this process, and reads the image back as RGBA8. Tests compare
// Mosaic's image with lavapipe's through it; mosaic-bench times it.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mosaic_tools {

// An optional texture: RGBA8_UNORM with mips, uploaded by buffer-to-image copies
// and bound at set 0 binding 1 as a combined image sampler (fragment stage).
struct SceneTexture {
  uint32_t width = 0, height = 0, levels = 1;  // width 0: no texture
  bool cube = false;                            // 6 layers (faces), viewed as a cube
  uint32_t cubes = 1;                           // cube: more than 1 is a cube array (imageCubeArray)
  std::vector<uint8_t> rgba;                    // per level (level 0 first), per layer, tightly packed
  // The texels' format; a BC format's `rgba` holds 4x4 blocks of 8 or 16 bytes
  // (partial blocks at the edges count whole).
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkFilter mag = VK_FILTER_NEAREST, min = VK_FILTER_NEAREST;
  VkSamplerMipmapMode mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  VkSamplerAddressMode address = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  float max_lod = VK_LOD_CLAMP_NONE;
  float max_anisotropy = 0;  // > 1: anisotropyEnable with this maxAnisotropy (samplerAnisotropy)
};

// An optional first pass (two-pass shadow mapping): the scene's vertices and
// indices drawn depth-only with `vertex_spirv` (which sees the scene's
// uniforms) into a D32_SFLOAT map of size x size, then read by the main pass at
// set 0 binding 2 through a compare sampler (LESS_OR_EQUAL, nearest filtering,
// clamp to an opaque white border).
struct SceneShadowMap {
  uint32_t size = 0;  // 0: no shadow pass
  std::vector<uint32_t> vertex_spirv;
  float depth_bias_constant = 0, depth_bias_slope = 0;
};

struct Scene {
  uint32_t width = 64, height = 64;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;  // or B8G8R8A8_UNORM (results are RGBA either way)
  bool depth = false;                 // a depth attachment (depth_format), cleared to clear_depth
  VkFormat depth_format = VK_FORMAT_D32_SFLOAT;  // or D16_UNORM, X8_D24_UNORM_PACK32
  VkCompareOp depth_compare = VK_COMPARE_OP_LESS;
  bool dynamic_rendering = false;     // vkCmdBeginRendering instead of a render pass
  std::vector<uint32_t> vertex_spirv, fragment_spirv;
  std::vector<uint32_t> geometry_spirv;  // empty: no geometry stage
  std::vector<uint8_t> vertices;      // binding 0
  uint32_t stride = 0;
  std::vector<VkVertexInputAttributeDescription> attributes;
  std::vector<uint32_t> indices;      // empty: non-indexed draw of all vertices
  uint32_t instances = 1;
  bool indirect = false;              // vkCmdDraw(Indexed)Indirect with the same parameters
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  bool primitive_restart = false;     // of indexed draws
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  VkPolygonMode polygon_mode = VK_POLYGON_MODE_FILL;
  bool blend = false;                 // src alpha / one minus src alpha
  // Per colour attachment blend states; non-empty: overrides `blend`, and each
  // entry past the first adds an RGBA8 attachment (location i, single-sampled
  // only) read back into SceneResult::extra.
  std::vector<VkPipelineColorBlendAttachmentState> blend_states;
  bool logic_op_enable = false;       // (feature logicOp)
  VkLogicOp logic_op = VK_LOGIC_OP_COPY;
  // Rasterization and depth state behind optional features.
  bool depth_clamp = false;           // depthClamp
  bool depth_bias = false;            // constant, clamp (depthBiasClamp), slope
  float depth_bias_constant = 0, depth_bias_clamp = 0, depth_bias_slope = 0;
  bool depth_bounds = false;          // depthBounds
  float min_depth_bounds = 0, max_depth_bounds = 1;
  bool depth_write = true;
  float clear_depth = 1.0f;
  float min_sample_shading = 0;       // > 0: sample shading on (sampleRateShading)
  bool alpha_to_one = false;          // alphaToOne
  float line_width = 1.0f;            // != 1: wideLines
  bool dynamic_line_width = false;    // VK_DYNAMIC_STATE_LINE_WIDTH, set to line_width before the draw
  // VK_EXT_line_rasterization's mode (VkPipelineRasterizationLineStateCreateInfoEXT); nullopt: none chained.
  std::optional<VkLineRasterizationModeEXT> line_mode;
  int32_t vertex_offset = 0;          // of indexed draws
  uint32_t first_instance = 0;
  std::vector<uint8_t> uniforms;      // set 0 binding 0 uniform buffer, vertex and fragment; empty: none
  SceneTexture texture;
  SceneShadowMap shadow;
  float clear[4] = {0, 0, 0, 1};
  uint32_t frames = 1;                // rendered this many times (for timing); the image is the last
};

struct SceneResult {
  bool ok = false;
  std::string error;
  std::vector<uint8_t> rgba;          // width * height * 4, rows top to bottom
  std::vector<std::vector<uint8_t>> extra;  // further colour attachments, as rgba
  std::vector<double> frame_ms;       // submission to completion, per frame
  double pipeline_ms = 0;             // vkCreateGraphicsPipelines, of every pass
  double median_ms() const;
};

class SceneRunner {
 public:
  explicit SceneRunner(const std::string& icd_manifest, bool validation = false);
  // Validation errors so far (with validation on), cleared by the call.
  std::vector<std::string> take_validation_errors();
  ~SceneRunner();
  SceneRunner(const SceneRunner&) = delete;
  SceneRunner& operator=(const SceneRunner&) = delete;
  bool ok() const;
  const std::string& device_name() const;
  const std::string& error() const;
  SceneResult render(const Scene& scene);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace mosaic_tools
