// Drawing for the raster extension tests (provoking vertex, uint8 indices,
// vertex attribute divisors, depth clip, point sizes): one draw into a small
// RGBA8 target with a pipeline whose state structures a test chains, read
// back as packed RGBA words. The tests compute the expected pixels themselves.
#pragma once
#include <vector>

#include "api/vk_fixture.h"

namespace mosaic_test {

// A vertex of flat_color.vert: pixel-space position converted to NDC by
// vertex(), and a colour whose red byte identifies it.
struct FlatVertex {
  float pos[4];    // x, y NDC, z, w = x step per instance index
  float color[4];
};
// (x, y) in pixels of a `size` target, red byte `red` (green 255, so drawn
// pixels are never the clear colour).
FlatVertex flat_vertex(float x, float y, uint32_t size, uint32_t red, float z = 0.5f, float step_px = 0);

inline uint32_t rgba(uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
  return uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24;
}
inline uint8_t red_of(uint32_t p) { return uint8_t(p); }

struct PipelineSpec {
  const char* vertex_shader = "flat_color.vert";
  const char* fragment_shader = "flat_color.frag";
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  bool primitive_restart = false;
  // Binding 0: FlatVertex per vertex, attributes 0 (pos) and 1 (colour), unless replaced.
  std::vector<VkVertexInputBindingDescription> bindings{{0, sizeof(FlatVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  std::vector<VkVertexInputAttributeDescription> attributes{{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
                                                            {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
  const void* vertex_input_next = nullptr;   // chained to VkPipelineVertexInputStateCreateInfo
  const void* rasterization_next = nullptr;  // chained to VkPipelineRasterizationStateCreateInfo
  bool depth_clamp = false;
  VkPolygonMode polygon_mode = VK_POLYGON_MODE_FILL;
  // Colour attachment 0's blend state (blending off, all channels written by default).
  VkPipelineColorBlendAttachmentState blend{VK_FALSE, VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ZERO, VK_BLEND_OP_ADD,
                                            VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_ZERO, VK_BLEND_OP_ADD, 0xf};
};

struct DrawSpec {
  std::vector<std::vector<uint8_t>> vertex_data;  // per binding
  uint32_t count = 0;                             // vertices, or indices when `indices` is not empty
  uint32_t instances = 1, first_instance = 0;
  std::vector<uint8_t> indices;                   // raw index buffer bytes
  VkIndexType index_type = VK_INDEX_TYPE_UINT32;
  float clear[4] = {0, 0, 0, 0};                  // colour the target is cleared to
};

template <class T>
std::vector<uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<uint8_t> b(v.size() * sizeof(T));
  if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}

class RasterExtTest : public VkTest {
 protected:
  static constexpr uint32_t kSize = 32;
  RasterExtTest();
  // Renders one draw with a new pipeline; the pixels, rows top to bottom.
  // Empty when pipeline creation failed (with a test failure).
  std::vector<uint32_t> render(const PipelineSpec& p, const DrawSpec& d);
  uint32_t at(const std::vector<uint32_t>& img, int x, int y) const { return img[size_t(y) * kSize + size_t(x)]; }

  // Features the tests enable; a test's constructor chains extension
  // structures to features13_.pNext.
  VkPhysicalDeviceFeatures2 features2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan13Features features13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
};

}  // namespace mosaic_test
