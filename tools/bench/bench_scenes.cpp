#include "tools/bench/bench_scenes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "tools/render/scenes.h"

namespace mosaic_tools {
namespace {

Vertex V(float x, float y, float z, float r, float g, float b, float a = 1) { return {{x, y, z, 1}, {r, g, b, a}}; }

void quad(std::vector<Vertex>& v, float z, const float c[4]) {
  for (auto [x, y] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}})
    v.push_back(V(x, y, z, c[0], c[1], c[2], c[3]));
}

// Exact image of a single colour-interpolated triangle (w = 1) on a cleared
// target: coverage by the edge functions of the vertices snapped to 1/256
// pixel with the top-left rule, colours interpolated in double at the pixel
// centre and rounded to nearest.
std::vector<uint8_t> gouraud_reference(const Scene& s) {
  Vertex v[3];
  std::memcpy(v, s.vertices.data(), sizeof(v));
  const double W = s.width, H = s.height;
  int64_t X[3], Y[3];
  double fx[3], fy[3];
  for (int i = 0; i < 3; ++i) {
    fx[i] = (v[i].pos[0] + 1.0) * 0.5 * W;
    fy[i] = (v[i].pos[1] + 1.0) * 0.5 * H;
    X[i] = std::llround(fx[i] * 256);
    Y[i] = std::llround(fy[i] * 256);
  }
  int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  int o[3] = {0, 1, 2};
  if (area < 0) std::swap(o[1], o[2]), area = -area;
  std::vector<uint8_t> img(size_t(s.width) * s.height * 4);
  for (uint32_t y = 0; y < s.height; ++y)
    for (uint32_t x = 0; x < s.width; ++x) {
      const int64_t px = int64_t(x) * 256 + 128, py = int64_t(y) * 256 + 128;
      bool inside = area != 0;
      for (int e = 0; e < 3 && inside; ++e) {
        const int a = o[e], b = o[(e + 1) % 3];
        const int64_t ev = (X[b] - X[a]) * (py - Y[a]) - (Y[b] - Y[a]) * (px - X[a]);
        const int64_t gx = -(Y[b] - Y[a]), gy = X[b] - X[a];
        inside = ev > 0 || (ev == 0 && (gx > 0 || (gx == 0 && gy > 0)));
      }
      uint8_t* p = &img[(size_t(y) * s.width + x) * 4];
      double c[4] = {s.clear[0], s.clear[1], s.clear[2], s.clear[3]};
      if (inside) {
        const double cx = x + 0.5, cy = y + 0.5;
        const double d = (fx[1] - fx[0]) * (fy[2] - fy[0]) - (fy[1] - fy[0]) * (fx[2] - fx[0]);
        const double l1 = ((cx - fx[0]) * (fy[2] - fy[0]) - (cy - fy[0]) * (fx[2] - fx[0])) / d;
        const double l2 = ((fx[1] - fx[0]) * (cy - fy[0]) - (fy[1] - fy[0]) * (cx - fx[0])) / d;
        for (int k = 0; k < 4; ++k)
          c[k] = (1 - l1 - l2) * v[0].color[k] + l1 * v[1].color[k] + l2 * v[2].color[k];
      }
      for (int k = 0; k < 4; ++k) p[k] = uint8_t(std::lround(std::clamp(c[k], 0.0, 1.0) * 255));
    }
  return img;
}

// A grid of n x n cells, two triangles each, covering the viewport.
Scene mesh_scene(uint32_t n, uint32_t size) {
  std::vector<Vertex> v;
  for (uint32_t j = 0; j <= n; ++j)
    for (uint32_t i = 0; i <= n; ++i) {
      const float x = -1 + 2.0f * i / n, y = -1 + 2.0f * j / n;
      v.push_back(V(x, y, 0.5f, 0.5f + 0.5f * std::sin(x * 7), 0.5f + 0.5f * std::cos(y * 5), 0.5f));
    }
  Scene s = color_scene(v);
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      s.indices.insert(s.indices.end(), {a, b, d, a, d, c});
    }
  s.width = s.height = size;
  return s;
}

}  // namespace

std::vector<BenchScene> bench_scenes(bool quick) {
  std::vector<BenchScene> out;
  auto add = [&](std::string name, Scene s) {
    BenchScene b;
    b.name = std::move(name);
    b.scene = std::move(s);
    out.push_back(std::move(b));
  };
  const uint32_t big = quick ? 256 : 512;
  const std::string bs = std::to_string(big);

  Scene clear = color_scene({V(2, 2, 0.5f, 1, 0, 0), V(3, 2, 0.5f, 1, 0, 0), V(2, 3, 0.5f, 1, 0, 0)});
  clear.width = clear.height = big;
  add("clear only " + bs, clear);

  std::vector<Vertex> layers;
  for (int i = 0; i < 16; ++i) {
    const float c[4] = {0.05f * i, 0.3f, 1 - 0.05f * i, 1};
    quad(layers, 0.5f, c);
  }
  Scene fill = color_scene(layers);
  fill.width = fill.height = big;
  add("fill rate: 16 opaque layers " + bs, fill);

  Scene g = color_scene({V(-0.9f, -0.9f, 0.2f, 1, 0, 0), V(0.9f, -0.6f, 0.4f, 0, 1, 0), V(-0.2f, 0.95f, 0.6f, 0, 0, 1)});
  g.width = g.height = big;
  add("gouraud triangle " + bs, g);
  out.back().reference = [s = g] { return gouraud_reference(s); };

  const uint32_t cells = quick ? 224 : 708;  // 100k or 1M triangles
  add(std::to_string(2 * cells * cells / 1000) + "k-triangle mesh " + bs, mesh_scene(cells, big));

  Scene lit = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);
  lit.fragment_spirv = spirv("lit_textured.frag");
  lit.texture = checker_texture(64, 4, true);
  lit.texture.mag = lit.texture.min = VK_FILTER_LINEAR;
  lit.texture.mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  lit.width = quick ? 320 : 640;
  lit.height = quick ? 240 : 480;
  add("lit textured sphere " + std::to_string(lit.width) + "x" + std::to_string(lit.height), lit);

  // Texturing at a grazing angle, trilinear and with anisotropy 16 (the same
  // plane, so the difference is the anisotropic probes' cost).
  for (float aniso : {0.0f, 16.0f}) {
    Scene plane = anisotropic_ground_plane_scene(aniso);
    plane.width = quick ? 320 : 640;
    plane.height = quick ? 240 : 480;
    add(std::string(aniso > 0 ? "anisotropic 16x" : "trilinear") + " ground plane " + std::to_string(plane.width) +
            "x" + std::to_string(plane.height),
        plane);
  }

  // Bilinear magnification of a 256x256 texture over the whole target: RGBA8,
  // then the same footprint from BC1 and BC7 blocks (decoded at sampling).
  for (VkFormat f : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_BC1_RGB_UNORM_BLOCK, VK_FORMAT_BC7_UNORM_BLOCK}) {
    Scene t = color_scene({V(-1, -1, 0.5f, 0, 0, 0), V(1, -1, 0.5f, 1, 0, 0), V(-1, 1, 0.5f, 0, 1, 0),
                           V(1, -1, 0.5f, 1, 0, 0), V(1, 1, 0.5f, 1, 1, 0), V(-1, 1, 0.5f, 0, 1, 0)});
    t.width = t.height = big;
    t.fragment_spirv = spirv("textured.frag");
    t.texture.width = t.texture.height = 256;
    t.texture.format = f;
    t.texture.mag = t.texture.min = VK_FILTER_LINEAR;
    const bool bc = f != VK_FORMAT_R8G8B8A8_UNORM, bc7 = f == VK_FORMAT_BC7_UNORM_BLOCK;
    const uint32_t blocks = 64 * 64, bytes = bc ? (bc7 ? 16 : 8) * blocks : 256 * 256 * 4;
    std::mt19937 rng(5);
    t.texture.rgba.resize(bytes);
    for (uint8_t& b : t.texture.rgba) b = uint8_t(rng());
    for (uint32_t i = 0; bc7 && i < blocks; ++i) {  // BC7 block i in mode i % 8 (none reserved)
      uint8_t& first = t.texture.rgba[size_t(i) * 16];
      first = uint8_t((first & ~((2u << (i % 8)) - 1u)) | (1u << (i % 8)));
    }
    add(std::string(f == VK_FORMAT_R8G8B8A8_UNORM ? "bilinear RGBA8" : bc7 ? "bilinear BC7" : "bilinear BC1") +
            " texture 256 on " + bs,
        t);
  }

  std::vector<Vertex> full;
  const float white[4] = {0.2f, 0.6f, 0.9f, 1};
  quad(full, 0.5f, white);
  for (size_t i = 0; i < full.size(); ++i) full[i].color[0] = full[i].pos[0] * 0.5f + 0.5f;
  Scene heavy = color_scene(full);
  heavy.fragment_spirv = spirv("heavy.frag");
  heavy.width = heavy.height = quick ? 128 : 256;
  add("heavy fragment shader " + std::to_string(heavy.width), heavy);

  std::vector<Vertex> blended;
  for (int i = 0; i < 8; ++i) {
    const float c[4] = {0.1f + 0.1f * i, 0.2f, 0.9f - 0.1f * i, 0.3f};
    quad(blended, 0.5f, c);
  }
  Scene blend = color_scene(blended);
  blend.width = blend.height = big;
  blend.blend = true;
  add("alpha blending: 8 layers " + bs, blend);

  // Deep overdraw: 32 full-screen layers in a shuffled depth order, depth test LESS.
  std::vector<int> order(32);
  for (int i = 0; i < 32; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  std::vector<Vertex> deep;
  for (int i : order) {
    const float c[4] = {i / 31.0f, 1 - i / 31.0f, 0.5f, 1};
    quad(deep, 0.02f + 0.03f * i, c);
  }
  Scene over = color_scene(deep);
  over.width = over.height = big;
  over.depth = true;
  add("overdraw: 32 depth-tested layers " + bs, over);

  Scene msaa = lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT);
  msaa.width = quick ? 320 : 640;
  msaa.height = quick ? 240 : 480;
  add("4x MSAA lit sphere " + std::to_string(msaa.width) + "x" + std::to_string(msaa.height), msaa);

  Scene shadow = shadow_map_scene(quick ? 320 : 640, quick ? 240 : 480, quick ? 512 : 1024);
  add("shadow map: 2 passes " + std::to_string(shadow.width) + "x" + std::to_string(shadow.height) + ", map " +
          std::to_string(shadow.shadow.size),
      shadow);

  BenchScene k;
  k.is_compute = true;
  k.kernel = matmul(quick ? 128 : 256);
  k.name = "compute: " + k.kernel.name;
  out.push_back(std::move(k));
  return out;
}

}  // namespace mosaic_tools
