// DESIGN §2: images and results are identical at every SIMD width. Each scene
// and compute kernel runs on Mosaic with MOSAIC_SIMD=8 and with MOSAIC_SIMD=16
// (read at vkCreateInstance, shown in the device name) and the two outputs
// must be bit-identical. The kernels' outputs are also checked against their
// double-precision references, so both runs are right, not only equal.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "tools/compute/kernels.h"
#include "tools/render/scenes.h"
#include "tools/vkutil/driver.h"

using namespace mosaic_tools;

namespace {

// A runner of each kind per width, created with the setting in the environment.
template <class Runner>
std::unique_ptr<Runner> runner_at(const char* width) {
  setenv("MOSAIC_SIMD", width, 1);
  auto r = std::make_unique<Runner>(mosaic_manifest());
  unsetenv("MOSAIC_SIMD");
  return r;
}

Scene blend_scene() {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {1, 0, 0, 0.5f}},
                         {{0.5f, -0.9f, 0.5f, 1}, {1, 0, 0, 0.5f}},
                         {{-0.2f, 0.6f, 0.5f, 1}, {1, 0, 0, 0.5f}},
                         {{-0.5f, -0.6f, 0.5f, 1}, {0, 0, 1, 0.25f}},
                         {{0.9f, -0.3f, 0.5f, 1}, {0, 0, 1, 0.75f}},
                         {{0.3f, 0.9f, 0.5f, 1}, {0, 0, 1, 0.5f}}});
  s.blend = true;
  s.clear[0] = s.clear[1] = s.clear[2] = 1.0f;
  return s;
}

}  // namespace

TEST(SimdWidth, ScenesAreBitIdenticalAt8And16Lanes) {
  auto w8 = runner_at<SceneRunner>("8");
  auto w16 = runner_at<SceneRunner>("16");
  ASSERT_TRUE(w8->ok()) << w8->error();
  ASSERT_TRUE(w16->ok()) << w16->error();
  ASSERT_NE(w8->device_name().find("SIMD 8)"), std::string::npos) << w8->device_name();
  ASSERT_NE(w16->device_name().find("SIMD 16)"), std::string::npos) << w16->device_name();
  struct Case {
    const char* name;
    Scene scene;
  };
  Scene msaa_shading = lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT);
  msaa_shading.min_sample_shading = 1.0f;
  const Case cases[] = {
      {"interpolation and depth (lit sphere)", lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT)},
      {"4x MSAA", lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT)},
      {"4x MSAA, sample shading", msaa_shading},
      {"derivatives and trilinear mipmapping", ground_plane_scene()},
      {"bias, gradients, explicit LOD, offsets", texture_ops_scene()},
      {"alpha blending", blend_scene()},
      {"demote (discard) with derivatives", gradient_scene("demote.frag")},
      {"terminate invocation", gradient_scene("terminate.frag")},
      {"two-pass shadow map", shadow_map_scene(160, 120, 256)},
      {"cube map", cube_map_scene()},
  };
  for (const Case& c : cases) {
    SceneResult a = w8->render(c.scene), b = w16->render(c.scene);
    ASSERT_TRUE(a.ok) << c.name << " at 8: " << a.error;
    ASSERT_TRUE(b.ok) << c.name << " at 16: " << b.error;
    ASSERT_EQ(a.rgba.size(), size_t(c.scene.width) * c.scene.height * 4) << c.name;
    size_t differing = 0, first = 0;
    for (size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
      if (a.rgba[i] != b.rgba[i] && differing++ == 0) first = i / 4;
    EXPECT_EQ(differing, 0u) << c.name << ": first differing pixel (" << first % c.scene.width << ", "
                             << first / c.scene.width << ")";
    // Something was drawn: the image is not only the clear colour.
    bool any = false;
    for (size_t i = 4; i < a.rgba.size(); i += 4) any |= a.rgba[i] != a.rgba[0] || a.rgba[i + 1] != a.rgba[1];
    EXPECT_TRUE(any) << c.name << ": nothing drawn";
  }
}

TEST(SimdWidth, ComputeBuffersAreBitIdenticalAt8And16Lanes) {
  auto w8 = runner_at<ComputeRunner>("8");
  auto w16 = runner_at<ComputeRunner>("16");
  ASSERT_TRUE(w8->ok()) << w8->error();
  ASSERT_TRUE(w16->ok()) << w16->error();
  ASSERT_NE(w16->device_name().find("SIMD 16)"), std::string::npos) << w16->device_name();
  // saxpy: one SIMD group per 8 or 16 invocations; reduce and matmul: shared
  // memory and barriers; mathheavy: transcendental functions.
  const Kernel kernels[] = {saxpy(1u << 14), reduce(1u << 12), matmul(32), mathheavy(1024)};
  for (const Kernel& k : kernels) {
    Measured a = measure(*w8, k, 1, MOSAIC_BENCH_SHADER_DIR);
    Measured b = measure(*w16, k, 1, MOSAIC_BENCH_SHADER_DIR);
    ASSERT_TRUE(a.ok && b.ok) << k.name;
    EXPECT_TRUE(a.output == b.output) << k.name << ": buffers differ between 8 and 16 lanes";
    EXPECT_LT(a.err.max_rel, 1e-5) << k.name;
  }
}

// Subgroups stay 8 lanes at either width (a 16-lane group holds two): the
// built-ins and an arithmetic operation over 24 invocations, computed here.
TEST(SimdWidth, SubgroupsAreEightLanesAtBothWidths) {
  for (const char* width : {"8", "16"}) {
    auto r = runner_at<ComputeRunner>(width);
    ASSERT_TRUE(r->ok()) << r->error();
    std::vector<std::vector<uint8_t>> bufs{std::vector<uint8_t>(24 * 16, 0xff)};
    ComputeJob job;
    job.spirv = load_spirv_file(std::string(MOSAIC_API_SHADER_DIR) + "/subgroup_full.spv");
    job.buffers = &bufs;
    ComputeResult res = r->run(job);
    ASSERT_TRUE(res.ok) << res.error;
    const auto* o = reinterpret_cast<const uint32_t*>(bufs[0].data());
    for (uint32_t i = 0; i < 24; ++i) {
      EXPECT_EQ(o[i * 4 + 0], 8u) << "gl_SubgroupSize, invocation " << i << ", SIMD " << width;
      EXPECT_EQ(o[i * 4 + 1], 8u) << "subgroupAdd(1), invocation " << i << ", SIMD " << width;
      EXPECT_EQ(o[i * 4 + 2], i / 8 * 100 + i % 8) << "subgroup id/invocation, invocation " << i << ", SIMD " << width;
      EXPECT_EQ(o[i * 4 + 3], 3u) << "gl_NumSubgroups, invocation " << i << ", SIMD " << width;
    }
  }
}
