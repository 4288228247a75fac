// The scenes of the rendering tests and of the benchmark.
#include "tools/render/scenes.h"

#include <array>
#include <cmath>
#include <cstring>

#include "tools/compute/compute_runner.h"

namespace mosaic_tools {

std::vector<uint32_t> spirv(const char* name) {
  return load_spirv_file(std::string(MOSAIC_SCENE_SHADER_DIR) + "/" + name + ".spv");
}

Scene color_scene(const std::vector<Vertex>& verts) {
  Scene s;
  s.vertex_spirv = spirv("color.vert");
  s.fragment_spirv = spirv("color.frag");
  s.vertices.resize(verts.size() * sizeof(Vertex));
  if (!verts.empty()) std::memcpy(s.vertices.data(), verts.data(), s.vertices.size());  // memcpy of null is undefined
  s.stride = sizeof(Vertex);
  s.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
  return s;
}

Scene gradient_scene(const char* fragment) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {0, 0, 0, 1}},
                         {{0.9f, -0.8f, 0.5f, 1}, {1, 0.2f, 0.5f, 1}},
                         {{-0.2f, 0.9f, 0.5f, 1}, {0.3f, 1, 1, 1}}});
  s.fragment_spirv = spirv(fragment);
  s.clear[0] = 0.1f, s.clear[1] = 0.2f, s.clear[2] = 0.3f;
  return s;
}

namespace {

// A UV sphere of `rings` x `segments`, positions and normals, indexed.
void sphere(uint32_t rings, uint32_t segments, std::vector<float>& verts, std::vector<uint32_t>& idx) {
  const double pi = 3.14159265358979323846;
  for (uint32_t r = 0; r <= rings; ++r)
    for (uint32_t s = 0; s <= segments; ++s) {
      double th = pi * r / rings, ph = 2 * pi * s / segments;
      float n[3] = {float(std::sin(th) * std::cos(ph)), float(std::cos(th)), float(std::sin(th) * std::sin(ph))};
      for (float c : n) verts.push_back(c);
      for (float c : n) verts.push_back(c);
    }
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      idx.insert(idx.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
}

// Column-major 4x4 helpers for the uniform block (no GL conventions: Vulkan clip space).
using Mat = std::array<float, 16>;
Mat mul(const Mat& a, const Mat& b) {
  Mat r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr)
      for (int k = 0; k < 4; ++k) r[c * 4 + rr] += a[k * 4 + rr] * b[c * 4 + k];
  return r;
}
Mat perspective(float fovy, float aspect, float n, float f) {
  float t = 1.0f / std::tan(fovy / 2);
  Mat m{};
  m[0] = t / aspect;
  m[5] = -t;  // Vulkan's y points down
  m[10] = f / (n - f);
  m[11] = -1;
  m[14] = n * f / (n - f);
  return m;
}
Mat rotate_translate(float angle, float tz) {
  Mat m{};
  float c = std::cos(angle), s = std::sin(angle);
  m[0] = c, m[2] = -s, m[5] = 1, m[8] = s, m[10] = c, m[14] = tz, m[15] = 1;
  return m;
}
Mat look_at(const float eye[3], const float at[3], const float up[3]) {
  auto norm = [](float v[3]) {
    float l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; ++i) v[i] /= l;
  };
  auto cross = [](const float a[3], const float b[3], float r[3]) {
    r[0] = a[1] * b[2] - a[2] * b[1], r[1] = a[2] * b[0] - a[0] * b[2], r[2] = a[0] * b[1] - a[1] * b[0];
  };
  float f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]}, s[3], u[3];
  norm(f);
  cross(f, up, s);
  norm(s);
  cross(s, f, u);
  Mat m{};
  for (int i = 0; i < 3; ++i) m[i * 4 + 0] = s[i], m[i * 4 + 1] = u[i], m[i * 4 + 2] = -f[i];
  for (int r = 0; r < 3; ++r) {
    const float* axis = r == 0 ? s : r == 1 ? u : f;
    float d = axis[0] * eye[0] + axis[1] * eye[1] + axis[2] * eye[2];
    m[12 + r] = r == 2 ? d : -d;
  }
  m[15] = 1;
  return m;
}
// Orthographic projection of the view-space box |x|, |y| <= half, depth n..f to Vulkan's 0..1.
Mat ortho(float half, float n, float f) {
  Mat m{};
  m[0] = 1 / half, m[5] = -1 / half, m[10] = -1 / (f - n), m[14] = -n / (f - n), m[15] = 1;
  return m;
}

// Appends an axis-aligned box (positions and outward normals, two triangles per face).
void box(const float lo[3], const float hi[3], std::vector<float>& verts, std::vector<uint32_t>& idx) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const uint32_t base = uint32_t(verts.size() / 6);
      for (int k = 0; k < 4; ++k) {
        float p[3], n[3] = {0, 0, 0};
        p[axis] = side ? hi[axis] : lo[axis];
        p[a] = (k == 1 || k == 2) ? hi[a] : lo[a];
        p[b] = k >= 2 ? hi[b] : lo[b];
        n[axis] = side ? 1.0f : -1.0f;
        verts.insert(verts.end(), {p[0], p[1], p[2], n[0], n[1], n[2]});
      }
      idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
}

}  // namespace

Scene lit_sphere_scene(VkSampleCountFlagBits samples) {
  Scene s;
  s.width = 128;
  s.height = 96;
  s.samples = samples;
  s.depth = true;
  s.vertex_spirv = spirv("lit.vert");
  s.fragment_spirv = spirv("lit.frag");
  std::vector<float> v;
  sphere(24, 32, v, s.indices);
  s.vertices.resize(v.size() * 4);
  std::memcpy(s.vertices.data(), v.data(), s.vertices.size());
  s.stride = 24;
  s.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  s.cull = VK_CULL_MODE_BACK_BIT;
  Mat model = rotate_translate(0.6f, -3.0f), proj = perspective(0.9f, 128.0f / 96.0f, 0.5f, 10.0f);
  Mat mvp = mul(proj, model);
  float light[4] = {0.5f, -0.7f, 0.6f, 0};
  s.uniforms.resize(16 * 4 * 2 + 16);
  std::memcpy(s.uniforms.data(), mvp.data(), 64);
  std::memcpy(s.uniforms.data() + 64, model.data(), 64);
  std::memcpy(s.uniforms.data() + 128, light, 16);
  s.clear[0] = 0.1f, s.clear[1] = 0.1f, s.clear[2] = 0.15f;
  return s;
}

Scene shadow_map_scene(uint32_t width, uint32_t height, uint32_t map_size) {
  Scene s;
  s.width = width;
  s.height = height;
  s.depth = true;
  s.vertex_spirv = spirv("shadowed.vert");
  s.fragment_spirv = spirv("shadowed.frag");
  s.shadow.size = map_size;
  s.shadow.vertex_spirv = spirv("shadow_depth.vert");
  s.shadow.depth_bias_constant = 2.0f;
  s.shadow.depth_bias_slope = 2.0f;
  // A ground plane, nine boxes of varied height and a sphere above the middle one.
  std::vector<float> v = {-5, 0, -5, 0, 1, 0, 5, 0, -5, 0, 1, 0, 5, 0, 5, 0, 1, 0, -5, 0, 5, 0, 1, 0};
  s.indices = {0, 2, 1, 0, 3, 2};
  for (int i = 0; i < 9; ++i) {
    const float x = -2.2f + 2.2f * (i % 3), z = -2.2f + 2.2f * (i / 3), h = 0.4f + 0.25f * ((i * 5) % 7);
    const float lo[3] = {x - 0.45f, 0, z - 0.45f}, hi[3] = {x + 0.45f, h, z + 0.45f};
    box(lo, hi, v, s.indices);
  }
  std::vector<float> ball;
  std::vector<uint32_t> ball_idx;
  sphere(16, 24, ball, ball_idx);
  const uint32_t base = uint32_t(v.size() / 6);
  for (size_t i = 0; i < ball.size(); i += 6)
    v.insert(v.end(), {ball[i] * 0.7f + 0.4f, ball[i + 1] * 0.7f + 2.6f, ball[i + 2] * 0.7f - 0.3f, ball[i + 3],
                       ball[i + 4], ball[i + 5]});
  for (uint32_t i : ball_idx) s.indices.push_back(base + i);
  s.vertices.resize(v.size() * 4);
  std::memcpy(s.vertices.data(), v.data(), s.vertices.size());
  s.stride = 24;
  s.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12}};
  const float eye[3] = {3.5f, 6.5f, 9.0f}, at[3] = {0, 0.5f, 0}, up[3] = {0, 1, 0};
  const float light[4] = {0.45f, 1.0f, 0.3f, 0};
  const float light_eye[3] = {light[0] * 10, light[1] * 10, light[2] * 10}, origin[3] = {0, 0, 0};
  Mat model{};
  model[0] = model[5] = model[10] = model[15] = 1;
  Mat mvp = mul(perspective(0.8f, float(width) / float(height), 1.0f, 30.0f), look_at(eye, at, up));
  Mat light_vp = mul(ortho(6.5f, 2.0f, 20.0f), look_at(light_eye, origin, up));
  s.uniforms.resize(64 * 3 + 16);
  std::memcpy(s.uniforms.data(), mvp.data(), 64);
  std::memcpy(s.uniforms.data() + 64, model.data(), 64);
  std::memcpy(s.uniforms.data() + 128, light, 16);
  std::memcpy(s.uniforms.data() + 144, light_vp.data(), 64);
  s.clear[0] = 0.55f, s.clear[1] = 0.7f, s.clear[2] = 0.85f;
  return s;
}

SceneTexture checker_texture(uint32_t size, uint32_t cell, bool mips) {
  SceneTexture t;
  t.width = t.height = size;
  t.levels = 1;
  std::vector<uint8_t> level(size_t(size) * size * 4);
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      uint32_t cx = x / cell, cy = y / cell;
      bool on = ((cx + cy) & 1) != 0;
      uint8_t* p = &level[(size_t(y) * size + x) * 4];
      p[0] = uint8_t(on ? 230 : 20 + (cx * 37) % 80);
      p[1] = uint8_t(on ? 40 + (cy * 53) % 200 : 30);
      p[2] = uint8_t(on ? 60 : 200 - (cx * cy * 11) % 120);
      p[3] = 255;
    }
  t.rgba = level;
  uint32_t w = size;
  while (mips && w > 1) {  // 2x2 box filter, rounded
    uint32_t n = w / 2;
    std::vector<uint8_t> next(size_t(n) * n * 4);
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x)
        for (uint32_t c = 0; c < 4; ++c) {
          uint32_t sum = 0;
          for (uint32_t k = 0; k < 4; ++k) sum += level[((size_t(2 * y + k / 2)) * w + 2 * x + k % 2) * 4 + c];
          next[(size_t(y) * n + x) * 4 + c] = uint8_t((sum + 2) / 4);
        }
    t.rgba.insert(t.rgba.end(), next.begin(), next.end());
    level = std::move(next);
    w = n;
    ++t.levels;
  }
  return t;
}

Scene textured_quad_scene(VkFilter filter) {
  // Texture coordinates ride in the colour attribute: (u, v, 0, 1).
  const float u = 1.3f;
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {0, 0, 0, 1}},
                         {{0.9f, -0.9f, 0.5f, 1}, {u, 0, 0, 1}},
                         {{-0.9f, 0.9f, 0.5f, 1}, {0, u, 0, 1}},
                         {{0.9f, -0.9f, 0.5f, 1}, {u, 0, 0, 1}},
                         {{0.9f, 0.9f, 0.5f, 1}, {u, u, 0, 1}},
                         {{-0.9f, 0.9f, 0.5f, 1}, {0, u, 0, 1}}});
  s.fragment_spirv = spirv("textured.frag");
  s.texture = checker_texture(16, 1, false);
  s.texture.mag = s.texture.min = filter;
  return s;
}

Scene ground_plane_scene() {
  // Near edge at the bottom (w = 1), far edge (w = 12) near the horizon; z/w = 0.5.
  const float nw = 1.0f, fw = 12.0f;
  // Vulkan's +y is down: the near edge is the bottom row.
  Vertex a{{-1.2f * nw, 1.0f * nw, 0.5f * nw, nw}, {0, 0, 0, 1}};
  Vertex b{{1.2f * nw, 1.0f * nw, 0.5f * nw, nw}, {1.5f, 0, 0, 1}};
  Vertex c{{-1.2f * fw, -0.6f * fw, 0.5f * fw, fw}, {0, 18, 0, 1}};
  Vertex d{{1.2f * fw, -0.6f * fw, 0.5f * fw, fw}, {1.5f, 18, 0, 1}};
  Scene s = color_scene({a, b, c, b, d, c});
  s.width = 96;
  s.height = 64;
  s.fragment_spirv = spirv("textured.frag");
  s.texture = checker_texture(64, 4, true);
  s.texture.mag = s.texture.min = VK_FILTER_LINEAR;
  s.texture.mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  return s;
}

Scene anisotropic_ground_plane_scene(float max_anisotropy) {
  Scene s = ground_plane_scene();
  s.width = 192;
  s.height = 128;
  s.texture = checker_texture(256, 16, true);
  s.texture.mag = s.texture.min = VK_FILTER_LINEAR;
  s.texture.mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  s.texture.max_anisotropy = max_anisotropy;
  return s;
}

Scene texture_ops_scene() {
  Scene s = ground_plane_scene();
  s.fragment_spirv = spirv("textured_ops.frag");
  return s;
}

Scene cube_map_scene(uint32_t cubes) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.5f, 1}, {-2.1f, -1.9f, 1, 1}},
                         {{0.9f, -0.9f, 0.5f, 1}, {2.1f, -1.9f, 1, 1}},
                         {{-0.9f, 0.9f, 0.5f, 1}, {-2.1f, 1.9f, 1, 1}},
                         {{0.9f, -0.9f, 0.5f, 1}, {2.1f, -1.9f, 1, 1}},
                         {{0.9f, 0.9f, 0.5f, 1}, {2.1f, 1.9f, 1, 1}},
                         {{-0.9f, 0.9f, 0.5f, 1}, {-2.1f, 1.9f, 1, 1}}});
  s.fragment_spirv = spirv(cubes > 1 ? "cube_array.frag" : "cube.frag");
  SceneTexture& t = s.texture;
  t.width = t.height = 8;
  t.cube = true;
  t.cubes = cubes;
  for (uint32_t face = 0; face < 6 * cubes; ++face)
    for (uint32_t y = 0; y < 8; ++y)
      for (uint32_t x = 0; x < 8; ++x) {
        bool on = ((x + y) & 1) != 0;
        const uint8_t texel[4] = {uint8_t(40 * face + (on ? 30 : 0)), uint8_t(on ? 200 : 60 + 8 * x),
                                  uint8_t(250 - 40 * face + 2 * y), 255};
        t.rgba.insert(t.rgba.end(), texel, texel + 4);
      }
  return s;
}

}  // namespace mosaic_tools
