// Scenes rendered through the loader on Mosaic and on lavapipe in one process;
// the images must match within each scene's stated tolerance. On a mismatch
// both images and a diff image are written to the test's working directory.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>

#include "tools/compute/compute_runner.h"
#include "tools/imagediff/compare.h"
#include "tools/imagediff/png_io.h"
#include "tools/render/scene_runner.h"
#include "tools/render/scenes.h"
#include "render/render_fixture.h"

using namespace mosaic_tools;
namespace diff = mosaic::imagediff;


TEST_F(Render, FlatTriangle) {
  Scene s = color_scene({{{-0.8f, -0.7f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{0.7f, -0.9f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{0.1f, 0.8f, 0.5f, 1}, {1, 0, 0, 1}}});
  // Same rasterization rules (top-left, 8 sub-pixel bits): identical coverage.
  compare("flat-triangle", s, {0.0, 0.0});
}

TEST_F(Render, GouraudTriangleDynamicRendering) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.2f, 1}, {1, 0, 0, 1}},
                         {{0.9f, -0.6f, 0.4f, 1}, {0, 1, 0, 1}},
                         {{-0.2f, 0.95f, 0.6f, 1}, {0, 0, 1, 1}}});
  s.dynamic_rendering = true;
  // Interpolated colours may round differently by one step in a few pixels.
  compare("gouraud-triangle", s, {0.5, 2.0}, 1);
}

TEST_F(Render, PerspectiveQuadIndexed) {
  // A quad leaning away: w grows with y, so interpolation must be perspective-correct.
  Scene s = color_scene({{{-0.5f, -0.5f, 0.1f, 1}, {1, 0, 0, 1}},
                         {{0.5f, -0.5f, 0.1f, 1}, {0, 1, 0, 1}},
                         {{2.0f, 2.0f, 3.5f, 4}, {0, 0, 1, 1}},
                         {{-2.0f, 2.0f, 3.5f, 4}, {1, 1, 1, 1}}});
  s.indices = {0, 1, 2, 0, 2, 3};
  compare("perspective-quad", s, {0.5, 2.0}, 1);
}

// The scene of the graphics issue's "done when": a lit, depth-tested,
// back-face-culled, 4x multisampled mesh. Sphere winding is clockwise seen from
// outside in this projection, so the back faces are what face the camera away.
TEST_F(Render, LitDepthTestedMultisampledMesh) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT);
  s.cull = VK_CULL_MODE_NONE;  // the depth test alone must hide the far side
  // Shading uses the compiler's own transcendentals (normalize, sin): a step of
  // rounding in some pixels; edges resolve identically.
  compare("lit-msaa-sphere", s, {1.0, 5.0}, 2);
}

TEST_F(Render, LitMeshSingleSample) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);
  s.cull = VK_CULL_MODE_NONE;
  compare("lit-sphere", s, {1.0, 5.0}, 2);
}

// Two passes: a depth-only pass without a fragment shader into a D32 map, then
// a pass averaging four depth-compare taps of it (PCF).
TEST_F(Render, ShadowMapTwoPasses) {
  Scene s = shadow_map_scene(160, 120, 256);
  compare("shadow-map", s, {1.0, 5.0}, 2);
}

TEST_F(Render, IndirectDraws) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);
  s.indirect = true;  // vkCmdDrawIndexedIndirect
  compare("indirect-indexed", s, {1.0, 5.0}, 2);
  Scene t = color_scene({{{-0.8f, -0.7f, 0.5f, 1}, {0, 1, 0, 1}},
                         {{0.7f, -0.9f, 0.5f, 1}, {0, 1, 0, 1}},
                         {{0.1f, 0.8f, 0.5f, 1}, {0, 1, 0, 1}}});
  t.indirect = true;  // vkCmdDrawIndirect
  compare("indirect", t, {0.0, 0.0});
}

TEST_F(Render, DepthTestOrdersInterpenetratingTriangles) {
  // Two triangles crossing in depth, drawn far-first then near-first halves.
  Scene s = color_scene({{{-0.9f, -0.8f, 0.2f, 1}, {1, 0, 0, 1}},
                         {{0.9f, -0.8f, 0.8f, 1}, {1, 0, 0, 1}},
                         {{0.0f, 0.9f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{-0.9f, 0.8f, 0.8f, 1}, {0, 1, 0, 1}},
                         {{0.9f, 0.8f, 0.2f, 1}, {0, 1, 0, 1}},
                         {{0.0f, -0.9f, 0.5f, 1}, {0, 1, 0, 1}}});
  s.depth = true;
  compare("depth-crossing", s, {0.0, 0.0});
}

TEST_F(Render, AlphaBlending) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {1, 0, 0, 0.5f}},
                         {{0.5f, -0.9f, 0.5f, 1}, {1, 0, 0, 0.5f}},
                         {{-0.2f, 0.6f, 0.5f, 1}, {1, 0, 0, 0.5f}},
                         {{-0.5f, -0.6f, 0.5f, 1}, {0, 0, 1, 0.25f}},
                         {{0.9f, -0.3f, 0.5f, 1}, {0, 0, 1, 0.75f}},
                         {{0.3f, 0.9f, 0.5f, 1}, {0, 0, 1, 0.5f}}});
  s.blend = true;
  s.clear[0] = s.clear[1] = s.clear[2] = 1.0f;
  compare("alpha-blend", s, {0.5, 2.0}, 1);
}

TEST_F(Render, PolygonModesLineAndPoint) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);
  s.polygon_mode = VK_POLYGON_MODE_LINE;
  // Edges shared by two triangles are drawn by both; the non-strict line rule
  // leaves room at line ends, as for line lists.
  compare("polygon-line", s, {std::nullopt, 3.0}, 2);
  s.polygon_mode = VK_POLYGON_MODE_POINT;
  compare("polygon-point", s, {std::nullopt, 1.0}, 2);
}

TEST_F(Render, LinesAndPoints) {
  std::vector<Vertex> v;
  for (int i = 0; i < 16; ++i) {
    float a = float(i) * 0.39f;
    v.push_back({{0.1f * std::cos(a), 0.1f * std::sin(a), 0.5f, 1}, {1, 1, 0, 1}});
    v.push_back({{0.9f * std::cos(a), 0.85f * std::sin(a), 0.5f, 1}, {0, 1, 1, 1}});
  }
  Scene lines = color_scene(v);
  lines.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  // Non-strict line rasterization leaves implementations room at line ends and
  // diagonals; the tolerance says how much room is taken.
  compare("lines", lines, {std::nullopt, 3.0}, 2);
  Scene points = color_scene(v);
  points.vertex_spirv = spirv("points.vert");
  points.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  compare("points", points, {0.0, 0.0});
}

// VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP_WITH_ADJACENCY through a geometry
// stage that draws each triangle with corner colours mixed with those of its
// adjacent vertices: three indexed strips (12, 7 and 9 vertices: the first,
// middle, last and only rows of the spec's table) between primitive restarts.
TEST_F(Render, TriangleStripWithAdjacency) {
  std::vector<Vertex> v;
  std::vector<uint32_t> idx;
  const uint32_t lengths[3] = {12, 7, 9};
  for (uint32_t s = 0; s < 3; ++s) {
    if (s) idx.push_back(0xffffffffu);
    const float base = -0.6f + 0.6f * float(s);
    for (uint32_t k = 0; k < lengths[s]; ++k) {
      const uint32_t j = k / 2, n = uint32_t(v.size());
      const float x = -0.9f + 0.35f * float(j) + (k % 2 ? 0.1f : 0.0f);
      const float y = base + (j % 2 ? 0.22f : -0.22f) + (k % 2 ? 0.05f : 0.0f);
      v.push_back({{x, y, 0.5f, 1}, {float(n * 37 % 11) / 10.0f, float(n * 53 % 7) / 6.0f, float(n * 19 % 5) / 4.0f, 1}});
      idx.push_back(n);
    }
  }
  Scene strips = color_scene(v);
  strips.geometry_spirv = spirv("strip_adjacency.geom");
  strips.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP_WITH_ADJACENCY;
  strips.indices = idx;
  strips.primitive_restart = true;
  // Interpolated colours may round differently by one step in a few pixels.
  compare("triangle-strip-adjacency", strips, {0.5, 2.0}, 1);
}

// The adjacency topologies without a geometry stage: only the main lines
// (v1 v2 of each four) and triangles (v0 v2 v4 of each six, and the strip's
// triangles in the spec's table) are drawn, with their provoking vertices.
TEST_F(Render, AdjacencyWithoutGeometryStage) {
  std::vector<Vertex> v;
  for (uint32_t k = 0; k < 18; ++k) {
    const uint32_t j = k / 2;
    const float x = -0.9f + 0.2f * float(j) + (k % 2 ? 0.07f : 0.0f);
    const float y = (j % 2 ? 0.3f : -0.3f) + (k % 2 ? 0.1f : 0.0f);
    v.push_back({{x, y, 0.5f, 1}, {float(k * 37 % 11) / 10.0f, float(k * 53 % 7) / 6.0f, float(k * 19 % 5) / 4.0f, 1}});
  }
  const VkPrimitiveTopology topologies[4] = {
      VK_PRIMITIVE_TOPOLOGY_LINE_LIST_WITH_ADJACENCY, VK_PRIMITIVE_TOPOLOGY_LINE_STRIP_WITH_ADJACENCY,
      VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST_WITH_ADJACENCY, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP_WITH_ADJACENCY};
  const char* names[4] = {"line-list-adjacency", "line-strip-adjacency", "triangle-list-adjacency",
                          "triangle-strip-adjacency-no-gs"};
  for (int t = 0; t < 4; ++t) {
    Scene sc = color_scene(v);
    sc.topology = topologies[t];
    compare(names[t], sc, {0.5, 2.0}, 1);
  }
}

// Texturing (raster/sampler.cpp) against lavapipe. Measured (Debian 12's
// lavapipe): nearest identical; linear RMSE 0.36, max 1 step per channel;
// trilinear ground plane RMSE 0.43, max 4 steps. Tolerances leave a little room:
// nearest may flip a texel where a boundary is within an ulp of a pixel centre;
// linear weights are quantised to 1/256 on both but rounded differently; the
// LOD agrees only within the spec's precision (lavapipe approximates log2).
TEST_F(Render, TexturedQuadNearest) {
  compare("textured_nearest", textured_quad_scene(VK_FILTER_NEAREST), {std::nullopt, 0.5});
}
TEST_F(Render, TexturedQuadLinear) {
  compare("textured_linear", textured_quad_scene(VK_FILTER_LINEAR), {1.0, 0.0}, 1);
}
TEST_F(Render, TrilinearGroundPlane) {
  compare("ground_plane", ground_plane_scene(), {1.0, 1.0}, 4);
}
// Bias and gradients match like the trilinear plane (max 4 steps). Explicit
// LOD 2.25 and the offset quarter differ by up to 7 steps on ~2% of the pixels
// at checker edges of the small mips (measured: RMSE 0.78, 1.5% of pixels over
// 4 steps): lavapipe appears to carry sub-texel bits from level 0's scale, so
// small levels get fewer than 8; Mosaic stays within 8 bits of the double
// reference (raster_sampler_tests).
TEST_F(Render, TextureBiasGradLodOffset) {
  compare("texture_ops", texture_ops_scene(), {1.5, 3.0}, 4);
}

// Cube maps, nearest: face selection and face orientation per the spec's table.
// Up to 1% of pixels may pick a neighbouring texel (boundaries within an ulp).
TEST_F(Render, CubeMapFaces) {
  compare("cube_map", cube_map_scene(), {std::nullopt, 1.0});
}

// DESIGN §2: tiles have one owner and primitives are applied in API order, so
// the image is bit-identical for any number of worker threads.
TEST(RenderDeterminism, SameImageForOneTwoAndSevenThreads) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT);
  s.width = 200;  // several tiles in each direction
  s.height = 150;
  std::vector<uint8_t> first;
  for (const char* threads : {"1", "2", "7"}) {
    setenv("MOSAIC_THREADS", threads, 1);  // read when the instance is created
    SceneRunner r(mosaic_manifest());
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_NE(r.device_name().find(std::string(threads) + " thread"), std::string::npos) << r.device_name();
    SceneResult res = r.render(s);
    ASSERT_TRUE(res.ok) << res.error;
    if (first.empty())
      first = res.rgba;
    else
      EXPECT_TRUE(first == res.rgba) << "image differs with MOSAIC_THREADS=" << threads;
  }
  unsetenv("MOSAIC_THREADS");
}
