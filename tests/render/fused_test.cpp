// The fused fragment routine (compiler/shader_abi.h, compiler/jit/jit_fused.cpp,
// raster/fragment_fused.cpp) against the rasterizer's own per-group path, its
// reference: every scene is rendered through the loader on Mosaic with the
// routine (the default) and with MOSAIC_FUSED=0, at 8 and 16 lanes, and the
// images must be bit-identical; the MOSAIC_STATS counters prove which path
// drew (the fused one must have shaded quads, the other none). The scenes
// cover every interpolation kind, gl_FragCoord, gl_FrontFacing, derivatives,
// private memory, discard and demote, textures, depth tests, RGBA8 and BGRA8
// and two attachments under many blend equations.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "tools/render/scene_runner.h"
#include "tools/render/scenes.h"
#include "tools/vkutil/driver.h"

using namespace mosaic_tools;

namespace {

// The ICD reads MOSAIC_STATS at its first submission: set before anything runs.
const std::string kStatsFile = [] {
  std::string path = std::string(MOSAIC_BINARY_DIR) + "/tests/render/fused_test_stats_" + std::to_string(getpid()) + ".txt";
  std::remove(path.c_str());
  setenv("MOSAIC_STATS", path.c_str(), 1);
  return path;
}();

std::streamoff stats_size() {
  std::ifstream f(kStatsFile, std::ios::ate);
  return f ? std::streamoff(f.tellg()) : 0;
}

// The fused quads of the submissions since byte `from` (-1: no stats lines).
long long fused_quads_since(std::streamoff from) {
  std::ifstream f(kStatsFile);
  f.seekg(from);
  std::string line;
  long long n = -1;
  while (std::getline(f, line)) {
    const char* p = std::strstr(line.c_str(), "quads fused ");
    unsigned long long v = 0;
    if (!p || std::sscanf(p, "quads fused %llu", &v) != 1) continue;
    n = (n < 0 ? 0 : n) + (long long)v;
  }
  return n;
}

std::unique_ptr<SceneRunner> runner_at(const char* width) {
  setenv("MOSAIC_SIMD", width, 1);
  auto r = std::make_unique<SceneRunner>(mosaic_manifest());
  unsetenv("MOSAIC_SIMD");
  return r;
}

// Triangles with different w (perspective), overlapping, both windings,
// partly outside the viewport, some a few pixels small.
std::vector<Vertex> mixed_triangles() {
  std::vector<Vertex> v;
  auto tri = [&](float x0, float y0, float w0, float x1, float y1, float w1, float x2, float y2, float w2, float r,
                 float g, float b, float a) {
    v.push_back({{x0 * w0, y0 * w0, 0.3f * w0, w0}, {r, g, b, a}});
    v.push_back({{x1 * w1, y1 * w1, 0.6f * w1, w1}, {g, b, r, a * 0.8f}});
    v.push_back({{x2 * w2, y2 * w2, 0.9f * w2, w2}, {b, r, g, 1.0f - a * 0.5f}});
  };
  tri(-0.95f, -0.9f, 1.0f, 0.9f, -0.7f, 3.0f, -0.1f, 0.95f, 0.5f, 0.9f, 0.2f, 0.4f, 0.7f);
  tri(0.8f, 0.9f, 2.0f, -0.7f, 0.2f, 1.0f, 0.6f, -0.8f, 0.7f, 0.1f, 0.8f, 0.6f, 0.5f);  // other winding
  tri(-1.4f, -0.2f, 1.0f, 0.3f, -1.3f, 1.5f, 0.2f, 0.4f, 1.0f, 0.5f, 0.5f, 0.9f, 0.3f);
  for (int i = 0; i < 24; ++i) {  // small ones along a diagonal
    const float x = -0.9f + 0.075f * float(i), y = 0.8f - 0.07f * float(i), s = 0.02f + 0.004f * float(i % 5);
    tri(x, y, 1.0f, x + s, y, 1.2f, x, y + s * (i % 2 ? 1.0f : -1.0f), 0.9f, 0.05f * float(i % 20), 0.3f, 0.7f, 0.6f);
  }
  return v;
}

Scene mix_scene(VkFormat format) {
  Scene s = color_scene(mixed_triangles());
  s.vertex_spirv = spirv("fused_mix.vert");
  s.fragment_spirv = spirv("fused_mix.frag");
  s.width = 96;
  s.height = 80;
  s.color_format = format;
  s.clear[0] = 0.25f, s.clear[1] = 0.5f, s.clear[2] = 0.75f, s.clear[3] = 0.5f;
  VkPipelineColorBlendAttachmentState plain{};
  plain.colorWriteMask = 0xf;
  s.blend_states = {plain, plain};
  return s;
}

// Triangles over many tiles of a target whose width is not a multiple of the
// tile (the rasterizer hands the routine up to 256 quads per call, the
// routine evaluates the edges relative to each tile's origin): one with
// perspective over most of it, one reaching far into the guard band (large
// edge values at the tile origins), and one beyond 2^52 there (the routine
// refuses it per tile and the rasterizer's own path shades it).
Scene big_triangles_scene(bool depth, bool blend, VkFormat format) {
  std::vector<Vertex> v;
  auto tri = [&](float x0, float y0, float w0, float x1, float y1, float w1, float x2, float y2, float w2, float a) {
    v.push_back({{x0 * w0, y0 * w0, 0.2f * w0, w0}, {0.9f, 0.1f, 0.3f, a}});
    v.push_back({{x1 * w1, y1 * w1, 0.7f * w1, w1}, {0.2f, 0.8f, 0.1f, 1.0f - a}});
    v.push_back({{x2 * w2, y2 * w2, 0.4f * w2, w2}, {0.1f, 0.3f, 0.95f, 0.5f}});
  };
  tri(-0.97f, -0.95f, 1.0f, 0.99f, -0.55f, 2.5f, -0.3f, 0.98f, 0.6f, 0.7f);
  tri(-60.0f, -45.0f, 1.0f, 75.0f, -20.0f, 1.0f, 3.0f, 80.0f, 1.0f, 0.35f);
  tri(-2900.0f, -1.0f, 1.0f, 3100.0f, -0.5f, 1.0f, 0.1f, 2500.0f, 1.0f, 0.6f);
  Scene s = color_scene(v);
  s.fragment_spirv = spirv("color.frag");
  s.width = 600;
  s.height = 330;
  s.color_format = format;
  s.clear[0] = 0.3f, s.clear[1] = 0.6f, s.clear[2] = 0.2f, s.clear[3] = 0.8f;
  s.depth = depth;
  s.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  s.blend = blend;
  return s;
}

struct Case {
  std::string name;
  Scene scene;
  bool fused;  // the routine must draw it (else: its conditions refuse it, or nothing passes)
  bool draws = true;  // some pixel differs from the clear colour
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"gradient", gradient_scene("color.frag"), true});
  Scene bgra = gradient_scene("color.frag");
  bgra.color_format = VK_FORMAT_B8G8R8A8_UNORM;
  c.push_back({"gradient BGRA8", bgra, true});
  c.push_back({"interpolation kinds, frag coord, discard, two outputs", mix_scene(VK_FORMAT_R8G8B8A8_UNORM), true});
  c.push_back({"... into BGRA8", mix_scene(VK_FORMAT_B8G8R8A8_UNORM), true});
  // Blend equations: every factor (without a second source) and every op, in
  // both attachments, over the clear colour and overlapping triangles.
  for (uint32_t k = 0; k < 8; ++k) {
    Scene s = mix_scene(k % 3 == 2 ? VK_FORMAT_B8G8R8A8_UNORM : VK_FORMAT_R8G8B8A8_UNORM);
    for (uint32_t a = 0; a < 2; ++a) {
      VkPipelineColorBlendAttachmentState& b = s.blend_states[a];
      const uint32_t i = k * 2 + a;
      b.blendEnable = VK_TRUE;
      b.srcColorBlendFactor = VkBlendFactor(i % 15);
      b.dstColorBlendFactor = VkBlendFactor((i * 7 + 3) % 15);
      b.srcAlphaBlendFactor = VkBlendFactor((i * 11 + 5) % 15);
      b.dstAlphaBlendFactor = VkBlendFactor((i * 4 + 1) % 15);
      b.colorBlendOp = VkBlendOp(i % 5);
      b.alphaBlendOp = VkBlendOp((i + 2) % 5);
    }
    c.push_back({"blend equations " + std::to_string(k), s, true});
  }
  Scene alpha = mix_scene(VK_FORMAT_R8G8B8A8_UNORM);
  alpha.blend_states.resize(1);
  alpha.blend_states[0].blendEnable = VK_TRUE;
  alpha.blend_states[0].srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
  alpha.blend_states[0].dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  alpha.blend_states[0].srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
  alpha.blend_states[0].dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  c.push_back({"alpha blending, one attachment", alpha, true});
  c.push_back({"demote with derivatives", gradient_scene("demote.frag"), true});
  c.push_back({"terminate invocation", gradient_scene("terminate.frag"), true});
  c.push_back({"depth-tested lit sphere", lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT), true});
  // The depth test inside the routine: every format and compare op, with and
  // without writes, over overlapping triangles of varying depth, interpolated colours.
  const VkFormat depth_formats[3] = {VK_FORMAT_D16_UNORM, VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D32_SFLOAT};
  const uint32_t op_format[][2] = {{0, 1}, {1, 0}, {1, 2}, {2, 0}, {2, 2}, {3, 1}, {3, 2}, {4, 0},
                                   {4, 1}, {5, 2}, {5, 0}, {6, 1}, {6, 2}, {7, 0}, {7, 1}};
  for (const auto& [op, f] : op_format) {
    // Each triangle three times: again at the same depth in other colours
    // (LESS and LESS_OR_EQUAL differ there), then every other one nearer in others.
    std::vector<Vertex> tris = mixed_triangles(), same = tris, nearer;
    for (Vertex& v : same) v.color[0] = 1.0f - v.color[0], v.color[2] = 0.5f * v.color[2];
    for (size_t i = 3; i < tris.size(); i += 6)  // every other triangle
      for (size_t k = 0; k < 3; ++k) {
        Vertex v = tris[i + k];
        v.pos[2] *= 0.7f, v.color[1] = 1.0f - v.color[1];
        nearer.push_back(v);
      }
    tris.insert(tris.end(), same.begin(), same.end());
    tris.insert(tris.end(), nearer.begin(), nearer.end());
    Scene s = color_scene(tris);  // no discard (the mix shader's would make the tests late)
    s.width = 96;
    s.height = 80;
    s.depth = true;
    s.depth_format = depth_formats[f];
    s.depth_compare = VkCompareOp(op);
    s.depth_write = (op + f) % 3 != 2;
    s.clear_depth = op == 4 || op == 6 ? 0.0f : 0.75f;
    // NEVER draws nothing; EQUAL against the cleared 0.75 passes in a thin band at most.
    const bool some = op != 0 && op != 2;
    c.push_back({"depth test op " + std::to_string(op) + " format " + std::to_string(f) +
                     (s.depth_write ? " writing" : ""), s, some, some});
  }
  c.push_back({"big triangles", big_triangles_scene(false, false, VK_FORMAT_R8G8B8A8_UNORM), true});
  c.push_back({"big triangles, alpha blending, BGRA8", big_triangles_scene(false, true, VK_FORMAT_B8G8R8A8_UNORM), true});
  c.push_back({"big triangles, depth test", big_triangles_scene(true, false, VK_FORMAT_R8G8B8A8_UNORM), true});
  c.push_back({"trilinear ground plane", ground_plane_scene(), true});
  c.push_back({"texture operations", texture_ops_scene(), true});
  // Taken by the rasterizer's own path only.
  c.push_back({"4x MSAA (not fused)", lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT), false});
  Scene logic = gradient_scene("color.frag");
  logic.logic_op_enable = true;
  logic.logic_op = VK_LOGIC_OP_XOR;
  c.push_back({"logic op (not fused)", logic, false});
  return c;
}

}  // namespace

TEST(FusedFragment, BitIdenticalToTheRasterizersPath) {
  const char* backend = std::getenv("MOSAIC_BACKEND");
  if (backend && std::strcmp(backend, "interp") == 0) GTEST_SKIP() << "the fused routines are the JIT's";
  for (const char* width : {"8", "16"}) {
    auto r = runner_at(width);
    ASSERT_TRUE(r->ok()) << r->error();
    for (const Case& c : cases()) {
      const std::string name = c.name + " at SIMD " + width;
      std::streamoff at = stats_size();
      SceneResult fused = r->render(c.scene);
      const long long fused_quads = fused_quads_since(at);
      setenv("MOSAIC_FUSED", "0", 1);
      at = stats_size();
      SceneResult reference = r->render(c.scene);
      const long long reference_fused = fused_quads_since(at);
      unsetenv("MOSAIC_FUSED");
      ASSERT_TRUE(fused.ok && reference.ok) << name << ": " << fused.error << reference.error;
      ASSERT_GE(fused_quads, 0) << name << ": no MOSAIC_STATS lines";
      if (c.fused) {
        EXPECT_GT(fused_quads, 0) << name << ": the fused routine did not draw";
      } else if (c.draws) {
        EXPECT_EQ(fused_quads, 0) << name;
      }
      EXPECT_EQ(reference_fused, 0) << name << ": MOSAIC_FUSED=0 still fused";
      size_t differing = 0, first = 0;
      for (size_t i = 0; i < fused.rgba.size() && i < reference.rgba.size(); ++i)
        if (fused.rgba[i] != reference.rgba[i] && differing++ == 0) first = i / 4;
      EXPECT_EQ(fused.rgba.size(), reference.rgba.size()) << name;
      EXPECT_EQ(differing, 0u) << name << ": first differing pixel (" << first % c.scene.width << ", "
                               << first / c.scene.width << ")";
      ASSERT_EQ(fused.extra.size(), reference.extra.size()) << name;
      for (size_t e = 0; e < fused.extra.size(); ++e) EXPECT_TRUE(fused.extra[e] == reference.extra[e]) << name << ": attachment " << e + 1;
      bool drawn = false;  // some attachment holds more than the clear colour
      for (const std::vector<uint8_t>* img : {&fused.rgba, fused.extra.empty() ? &fused.rgba : &fused.extra[0]})
        for (size_t i = 4; i < img->size(); i += 4) drawn |= std::memcmp(&(*img)[i], &(*img)[0], 4) != 0;
      if (c.draws) {
        EXPECT_TRUE(drawn) << name << ": nothing drawn";
      }
    }
  }
  std::remove(kStatsFile.c_str());
}
