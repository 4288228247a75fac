// The fused vertex routine (compiler/shader_abi.h, compiler/jit/jit_fused_vertex.cpp,
// raster/vertex_fused.cpp) against the front end's own fetch and shader
// calls, its reference: every scene is rendered through the loader on Mosaic
// with the routine (the default) and with MOSAIC_FUSED=0, at 8 and 16 lanes,
// and the images must be bit-identical; the MOSAIC_STATS counter "vertices
// fused" proves which path ran (the fused one must have shaded every vertex,
// the other none). The scenes cover 32-bit word formats with and without
// their missing components, RGBA8 and BGRA8 UNORM, gl_VertexIndex with a
// vertex offset, gl_InstanceIndex with a first instance, private memory,
// clip distances, several front-end chunks, and fetches past the end of the
// vertex buffer (whole and partial elements: the format's zero, with
// (0, 0, 1) for missing G, B, A). Formats the routine does not take (8-bit
// SNORM, 16-bit float) must keep the front end's path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "tests/render/stats_counter.h"
#include "tools/render/scene_runner.h"
#include "tools/render/scenes.h"
#include "tools/vkutil/driver.h"

using namespace mosaic_tools;

namespace {

StatsFile& stats() {
  static StatsFile f("fused_vertex_test_stats");
  return f;
}
const bool kStatsSet = (stats(), true);  // before the ICD's first submission

std::unique_ptr<SceneRunner> runner_at(const char* width) {
  setenv("MOSAIC_SIMD", width, 1);
  auto r = std::make_unique<SceneRunner>(mosaic_manifest());
  unsetenv("MOSAIC_SIMD");
  return r;
}

struct GridVertex {
  float pos[3];
  uint8_t color[4];
  float offset[2];
  uint32_t bits[2];
  int32_t s;
};
static_assert(sizeof(GridVertex) == 36);

// An indexed grid of n x n cells (two triangles each) drawn by
// fused_vertex.vert, with attributes of every kind the routine fetches.
Scene grid_scene(uint32_t n, VkFormat color_format, VkFormat offset_format = VK_FORMAT_R32G32_SFLOAT) {
  Scene s = color_scene({});
  s.vertex_spirv = spirv("fused_vertex.vert");
  std::vector<GridVertex> v;
  for (uint32_t j = 0; j <= n; ++j)
    for (uint32_t i = 0; i <= n; ++i) {
      GridVertex g{};
      g.pos[0] = -0.95f + 1.8f * float(i) / float(n);
      g.pos[1] = -0.95f + 1.8f * float(j) / float(n);
      g.pos[2] = 0.25f + 0.5f * float((i * 7 + j * 3) % 11) / 11.0f;
      for (uint32_t k = 0; k < 4; ++k) g.color[k] = uint8_t((i * 37 + j * 11 + k * 71) & 255);
      g.offset[0] = std::sin(float(i) * 1.3f);
      g.offset[1] = std::cos(float(j) * 0.7f);
      g.bits[0] = i * j + 3;
      g.bits[1] = 7 + i;
      g.s = int32_t(i) - int32_t(j);
      v.push_back(g);
    }
  s.vertices.resize(v.size() * sizeof(GridVertex));
  std::memcpy(s.vertices.data(), v.data(), s.vertices.size());
  s.stride = sizeof(GridVertex);
  s.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                  {1, 0, color_format, 12},
                  {2, 0, offset_format, 16},
                  {3, 0, VK_FORMAT_R32G32_UINT, 24},
                  {4, 0, VK_FORMAT_R32_SINT, 32}};
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      s.indices.insert(s.indices.end(), {a, b, d, a, d, c});
    }
  s.width = 96;
  s.height = 80;
  s.depth = true;
  s.clear[0] = 0.1f, s.clear[1] = 0.2f, s.clear[2] = 0.3f;
  return s;
}

struct Case {
  std::string name;
  Scene scene;
  bool fused;  // the routine must shade it (else: it must refuse it)
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"grid, RGBA8 colour", grid_scene(6, VK_FORMAT_R8G8B8A8_UNORM), true});
  c.push_back({"grid, BGRA8 colour", grid_scene(6, VK_FORMAT_B8G8R8A8_UNORM), true});
  // 2 x 7200 triangles: several front-end chunks; instances with a first instance.
  Scene big = grid_scene(60, VK_FORMAT_R8G8B8A8_UNORM);
  big.instances = 2;
  big.first_instance = 3;
  c.push_back({"big grid, two instances", big, true});
  // The buffer ends inside the last vertex (its UINT and SINT attributes are
  // past it), indices beyond it, and a vertex offset.
  Scene cut = grid_scene(6, VK_FORMAT_R8G8B8A8_UNORM);
  cut.vertices.resize(cut.vertices.size() - 6);
  cut.vertex_offset = 2;
  cut.indices.insert(cut.indices.end(), {3, 47, 60, 10, 200, 1000, 48, 47, 20});
  c.push_back({"fetches past the buffer", cut, true});
  c.push_back({"non-indexed gradient", gradient_scene("color.frag"), true});
  c.push_back({"lit sphere (uniforms)", lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT), true});
  Scene clipped = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {1, 0, 0, 1.0f}},
                               {{0.9f, -0.7f, 0.5f, 1}, {0, 1, 0, 0.1f}},
                               {{-0.1f, 0.9f, 0.5f, 1}, {0, 0, 1, 0.8f}}});
  clipped.vertex_spirv = spirv("clip_distance.vert");
  c.push_back({"clip distances", clipped, true});
  // The front end's own fetch only.
  c.push_back({"8-bit SNORM colour (not fused)", grid_scene(6, VK_FORMAT_R8G8B8A8_SNORM), false});
  c.push_back({"16-bit float offset (not fused)",
               grid_scene(6, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16_SFLOAT), false});
  return c;
}

}  // namespace

TEST(FusedVertex, BitIdenticalToTheFrontEndsPath) {
  const char* backend = std::getenv("MOSAIC_BACKEND");
  if (backend && std::strcmp(backend, "interp") == 0) GTEST_SKIP() << "the fused routines are the JIT's";
  ASSERT_TRUE(kStatsSet);
  for (const char* width : {"8", "16"}) {
    auto r = runner_at(width);
    ASSERT_TRUE(r->ok()) << r->error();
    for (const Case& c : cases()) {
      const std::string name = c.name + " at SIMD " + width;
      std::streamoff at = stats().size();
      SceneResult fused = r->render(c.scene);
      const long long fused_vertices = stats().counter_since(at, "vertices fused");
      const long long shaded = stats().counter_since(at, "vertices shaded");
      setenv("MOSAIC_FUSED", "0", 1);
      at = stats().size();
      SceneResult reference = r->render(c.scene);
      const long long reference_fused = stats().counter_since(at, "vertices fused");
      const long long reference_shaded = stats().counter_since(at, "vertices shaded");
      unsetenv("MOSAIC_FUSED");
      ASSERT_TRUE(fused.ok && reference.ok) << name << ": " << fused.error << reference.error;
      ASSERT_GE(fused_vertices, 0) << name << ": no MOSAIC_STATS lines";
      EXPECT_GT(shaded, 0) << name;
      EXPECT_EQ(shaded, reference_shaded) << name;
      if (c.fused) EXPECT_EQ(fused_vertices, shaded) << name << ": the fused routine did not shade every vertex";
      else EXPECT_EQ(fused_vertices, 0) << name;
      EXPECT_EQ(reference_fused, 0) << name << ": MOSAIC_FUSED=0 still fused";
      size_t differing = 0, first = 0;
      for (size_t i = 0; i < fused.rgba.size() && i < reference.rgba.size(); ++i)
        if (fused.rgba[i] != reference.rgba[i] && differing++ == 0) first = i / 4;
      EXPECT_EQ(fused.rgba.size(), reference.rgba.size()) << name;
      EXPECT_EQ(differing, 0u) << name << ": first differing pixel (" << first % c.scene.width << ", "
                               << first / c.scene.width << ")";
      size_t drawn = 0;  // pixels other than the clear colour
      for (size_t i = 4; i < fused.rgba.size(); i += 4) drawn += std::memcmp(&fused.rgba[i], &fused.rgba[0], 4) != 0;
      EXPECT_GT(drawn, 0u) << name << ": nothing drawn";
    }
  }
}
