// Drawing through the loader for the API tests: a 64x64 RGBA8 target with a
// D32 depth attachment (1 or 4 samples), dynamic rendering, one pipeline with
// dynamic depth state, and axis-aligned rectangles on the pixel grid, whose
// covered samples a test can count exactly (every sample of the pixels inside,
// none outside: the edges lie on pixel boundaries).
#pragma once
#include <vector>

#include "api/vk_fixture.h"

namespace mosaic_test {

std::vector<uint32_t> load_spirv(const char* name);  // MOSAIC_API_SHADER_DIR/<name>.spv

struct PixelRect {
  int x0, y0, x1, y1;  // exclusive ends
  int area() const { return x1 > x0 && y1 > y0 ? (x1 - x0) * (y1 - y0) : 0; }
};
int overlap_area(const PixelRect& a, const PixelRect& b);

// A pipeline without vertex input (shaders make their vertices from the vertex
// index): triangle lists, a size x size viewport and scissor, one colour
// attachment with every channel written. For `subpass` of `pass`, or for
// dynamic rendering (`rendering` chained) when `pass` is null. `middle`:
// stages between the vertex and fragment stages; with a tessellation control
// stage among them the triangles are patches of 3 control points.
VkPipeline make_vertexless_pipeline(VkDevice device, VkShaderModule vs, VkShaderModule fs, VkPipelineLayout layout,
                                    uint32_t size, VkRenderPass pass, uint32_t subpass,
                                    const VkPipelineRenderingCreateInfo* rendering = nullptr,
                                    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT,
                                    const VkSampleMask* sample_mask = nullptr,
                                    const std::vector<VkPipelineShaderStageCreateInfo>& middle = {});

// Moves `image` (one colour layer, contents undefined) to the attachment layout
// and begins dynamic rendering into `view` over size x size, cleared to `clear`
// and stored.
void begin_color_rendering(VkCommandBuffer cb, VkImage image, VkImageView view, uint32_t size,
                           const VkClearColorValue& clear = {});
// Ends that rendering and moves `image` to TRANSFER_SRC for a read-back copy.
void end_color_rendering(VkCommandBuffer cb, VkImage image);

class GraphicsTest : public VkTest {
 protected:
  static constexpr uint32_t kSize = 64;
  GraphicsTest();
  void SetUp() override;
  void TearDown() override;

  struct Target {
    TestImage color, depth;
    VkImageView color_view = VK_NULL_HANDLE, depth_view = VK_NULL_HANDLE;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipeline depth_only = VK_NULL_HANDLE;  // the same with colour writes masked off
  };
  Target& make_target(VkSampleCountFlagBits samples);
  // The pipeline of the targets (query.vert/frag, dynamic viewport, scissor and
  // depth state): for dynamic rendering when `pass` is null, else for its `subpass`.
  VkPipeline make_pipeline(VkSampleCountFlagBits samples, uint32_t color_mask, VkRenderPass pass = VK_NULL_HANDLE,
                           uint32_t subpass = 0);
  // Transitions the target's images to attachment layouts (once per command buffer that first uses them).
  void prepare(VkCommandBuffer cb, Target& t);
  // Begins rendering (clear colour 0, depth 1 unless load) and binds the pipeline, viewport and scissor.
  void begin_rendering(VkCommandBuffer cb, Target& t, bool load = false);
  void set_depth(VkCommandBuffer cb, bool test, bool write, VkCompareOp op = VK_COMPARE_OP_LESS);
  // Two triangles covering the rectangle at depth z (vertices appended to a shared buffer).
  void draw_rect(VkCommandBuffer cb, const PixelRect& r, float z, uint32_t instances = 1);
  // The six vertices of the rectangle at `first` in the shared vertex buffer (bound at offset 0).
  uint32_t add_rect_vertices(const PixelRect& r, float z);
  void bind_vertices(VkCommandBuffer cb);
  // Reads a single-sampled target's colour back: R of each pixel, rows top to bottom.
  std::vector<uint8_t> read_red(Target& t);

  // invocations.comp (4 x 2 invocations per workgroup, each adding 1 to
  // counter_), its pipeline and descriptor set; bind_counter binds them.
  void make_counter_pipeline();
  void bind_counter(VkCommandBuffer cb);
  uint32_t counter_value() const;

  // Features the tests enable (set in the constructor; a test may add to them).
  VkPhysicalDeviceFeatures2 features2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features features12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features features13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};

  VkShaderModule vs_ = VK_NULL_HANDLE, fs_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  TestBuffer vertices_;
  uint32_t vertex_count_ = 0;
  std::vector<Target*> targets_;
  VkShaderModule cs_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout cdsl_ = VK_NULL_HANDLE;
  VkPipelineLayout cpl_ = VK_NULL_HANDLE;
  VkPipeline cpipe_ = VK_NULL_HANDLE;
  VkDescriptorPool cdp_ = VK_NULL_HANDLE;
  VkDescriptorSet cset_ = VK_NULL_HANDLE;
  TestBuffer counter_;
};

}  // namespace mosaic_test
