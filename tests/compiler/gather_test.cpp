// textureGather through both backends with raster's real sampler, against a
// reference written here from the spec's formulas: the footprint
// i0 = floor(u - 0.5) (+ offset), the address-mode formulas of "Wrapping
// Operation", the result order (i0j1, i1j1, i1j0, i0j0), component selection
// after the swizzle, per-texel depth comparison, and seamless cube edges found
// by brute force (the texel whose centre direction is nearest to the point
// half a texel past the edge; corners: the average of the three texels there).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harness.h"
#include "raster/format_ids.h"
#include "raster/sampler.h"
#include "raster/test_image.h"

namespace mosaic::test {
namespace {

using raster::AddressMode;
using raster::test::TestImage;

constexpr int kW = 5, kH = 4, kLayers = 2, kCube = 3;

// 2D texel value, component k: distinct everywhere, exact in float.
float tex_value(int x, int y, int layer, int k) { return float(64 * layer + 8 * y + x) + 0.25f * float(k); }
int32_t itex_value(int x, int y, int k) { return (x - 2) * 100 + y * 7 + k; }
float depth_value(int x, int y) { return float(x + kW * y) / 32.0f; }
float cube_value(int cube, int face, int x, int y, int k) {
  return float(1000 * cube + 100 * face + 10 * y + x) + 0.5f * float(k);
}

// "Wrapping Operation": -1 stands for a border texel.
int wrap_ref(int i, int size, AddressMode m) {
  auto mirror = [](int a) { return a >= 0 ? a : -(1 + a); };
  auto mod = [](int a, int b) { return ((a % b) + b) % b; };
  switch (m) {
    case AddressMode::kRepeat: return mod(i, size);
    case AddressMode::kMirroredRepeat: return (size - 1) - mirror(mod(i, 2 * size) - size);
    case AddressMode::kClampToEdge: return std::clamp(i, 0, size - 1);
    case AddressMode::kClampToBorder: return i < 0 || i >= size ? -1 : i;
    case AddressMode::kMirrorClampToEdge: return std::clamp(mirror(i), 0, size - 1);
  }
  return 0;
}

struct Case {
  AddressMode mode;
  raster::BorderColor border;
  bool swizzle;
};

// Texel (x, y) of the 2D textures as the sampler returns it (border and
// swizzle applied), component k after the swizzle.
struct Ref {
  Case c;
  float border(int k) const {
    using B = raster::BorderColor;
    const bool white = c.border == B::kFloatOpaqueWhite || c.border == B::kIntOpaqueWhite;
    const bool opaque = white || c.border == B::kFloatOpaqueBlack || c.border == B::kIntOpaqueBlack;
    return k == 3 ? (opaque ? 1.0f : 0.0f) : (white ? 1.0f : 0.0f);
  }
  // The view's swizzle in the swizzle case: (B, R, 1, 0).
  float color(int x, int y, int layer, int k) const {
    auto raw = [&](int kk) {
      int wx = wrap_ref(x, kW, c.mode), wy = wrap_ref(y, kH, c.mode);
      return wx < 0 || wy < 0 ? border(kk) : tex_value(wx, wy, layer, kk);
    };
    if (!c.swizzle) return raw(k);
    const int src[4] = {2, 0, -1, -2};
    return src[k] >= 0 ? raw(src[k]) : src[k] == -1 ? 1.0f : 0.0f;
  }
  float depth_cmp(int x, int y, float ref) const {
    int wx = wrap_ref(x, kW, c.mode), wy = wrap_ref(y, kH, c.mode);
    float d = wx < 0 || wy < 0 ? border(0) : depth_value(wx, wy);
    return ref < d ? 1.0f : 0.0f;  // VK_COMPARE_OP_LESS
  }
  float icolor(int x, int y, int k) const {
    int wx = wrap_ref(x, kW, c.mode), wy = wrap_ref(y, kH, c.mode);
    return wx < 0 || wy < 0 ? border(k) : float(itex_value(wx, wy, k));
  }
};

// i0 of the footprint along one axis.
int foot(float s, int size, int offset) { return int(std::floor(double(s) * size + offset - 0.5)); }

// The direction of the point (sc, tc) on cube face f (inverse of the spec's
// face selection table).
void face_dir(int f, double sc, double tc, double out[3]) {
  const double d[6][3] = {{1, -tc, -sc}, {-1, -tc, sc}, {sc, 1, tc}, {sc, -1, -tc}, {sc, -tc, 1}, {-sc, -tc, -1}};
  for (int k = 0; k < 3; ++k) out[k] = d[f][k];
}
double centre(int i) { return (2.0 * i + 1.0) / kCube - 1.0; }

struct CubeRef {
  int cube;
  // Texel (i, j) of face f, one step outside at most.
  float texel(int f, int i, int j, int k) const {
    const bool oi = i < 0 || i >= kCube, oj = j < 0 || j >= kCube;
    if (!oi && !oj) return cube_value(cube, f, i, j, k);
    if (oi && oj) {
      int ci = std::clamp(i, 0, kCube - 1), cj = std::clamp(j, 0, kCube - 1);
      return (cube_value(cube, f, ci, cj, k) + texel(f, i, cj, k) + texel(f, ci, j, k)) / 3.0f;
    }
    double p[3];
    face_dir(f, centre(i), centre(j), p);
    double best = -2;
    float v = 0;
    for (int g = 0; g < 6; ++g)
      for (int b = 0; b < kCube; ++b)
        for (int a = 0; a < kCube; ++a) {
          double q[3];
          face_dir(g, centre(a), centre(b), q);
          double dot = p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
          double cosine = dot / std::sqrt((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) * (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]));
          if (g != f && cosine > best) {
            best = cosine;
            v = cube_value(cube, g, a, b, k);
          }
        }
    return v;
  }
};

class Gather : public testing::TestWithParam<Config> {};

TEST_P(Gather, AllFormsAgainstSpecFormulas) {
  // Textures: a 5x4 RGBA32F array of 2 layers (the 2D view is layer 0), a
  // D32 depth image, an RGBA32I image, 3x3 cubes (two of them for the array).
  TestImage color(raster::fmt::R32G32B32A32_SFLOAT, kW, kH, 1, kLayers);
  TestImage depth(raster::fmt::D32_SFLOAT, kW, kH);
  TestImage itex(raster::fmt::R32G32B32A32_SINT, kW, kH);
  TestImage cubes(raster::fmt::R32G32B32A32_SFLOAT, kCube, kCube, 1, 12);
  for (int l = 0; l < kLayers; ++l)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        float v[4];
        int32_t iv[4];
        for (int k = 0; k < 4; ++k) {
          v[k] = tex_value(x, y, l, k);
          iv[k] = itex_value(x, y, k);
        }
        std::memcpy(color.at(x, y, 0, l), v, 16);
        if (l == 0) {
          float d = depth_value(x, y);
          std::memcpy(depth.at(x, y), &d, 4);
          std::memcpy(itex.at(x, y), iv, 16);
        }
      }
  for (int layer = 0; layer < 12; ++layer)
    for (int y = 0; y < kCube; ++y)
      for (int x = 0; x < kCube; ++x) {
        float v[4];
        for (int k = 0; k < 4; ++k) v[k] = cube_value(layer / 6, layer % 6, x, y, k);
        std::memcpy(cubes.at(x, y, 0, layer), v, 16);
      }
  auto view = [](TestImage& t, raster::ViewType vt, uint32_t layers) {
    raster::SampledImage img;
    img.format = t.f;
    img.view_type = vt;
    img.layers = layers;
    img.level[0] = t.s;
    return img;
  };
  raster::SampledImage tex2 = view(color, raster::ViewType::k2D, 1), arr = view(color, raster::ViewType::k2DArray, 2),
                       cube = view(cubes, raster::ViewType::kCube, 6), cube_arr = view(cubes, raster::ViewType::kCubeArray, 12),
                       shadow = view(depth, raster::ViewType::k2D, 1), itex2 = view(itex, raster::ViewType::k2D, 1);
  shadow.depth = true;

  // Lane inputs: 2D coordinates away from texel-centre boundaries, from 3
  // texels outside to 3 past the far edge; cube directions from (face, s, t)
  // that hit face interiors, edges and corners.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> frac(0.1f, 0.9f), u01(0.0f, 1.0f);
  std::vector<float> in(128);
  for (int i = 0; i < 16; ++i) {
    float s = (float(int(rng() % 11) - 3) + 0.5f + frac(rng)) / kW;
    float t = (float(int(rng() % 10) - 3) + 0.5f + frac(rng)) / kH;
    in[i * 4 + 0] = s;
    in[i * 4 + 1] = t;
    in[i * 4 + 2] = float(i % 2);
    in[i * 4 + 3] = u01(rng);
    const float st[] = {0.05f, 0.3f, 0.45f, 0.7f, 0.95f};
    double d[3];
    face_dir(i % 6, 2.0 * st[rng() % 5] - 1.0, 2.0 * st[(rng() + i) % 5] - 1.0, d);
    for (int k = 0; k < 3; ++k) in[64 + i * 4 + k] = float(d[k] * (0.5 + i * 0.1));
    in[64 + i * 4 + 3] = float(i % 2);
  }

  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("gather", GetParam(), sh));
  using B = raster::BorderColor;
  const Case cases[] = {{AddressMode::kRepeat, B::kFloatTransparentBlack, false},
                        {AddressMode::kMirroredRepeat, B::kFloatTransparentBlack, false},
                        {AddressMode::kClampToEdge, B::kFloatTransparentBlack, true},
                        {AddressMode::kClampToBorder, B::kFloatTransparentBlack, false},
                        {AddressMode::kClampToBorder, B::kFloatOpaqueWhite, true},
                        {AddressMode::kClampToBorder, B::kIntOpaqueBlack, false},
                        {AddressMode::kMirrorClampToEdge, B::kFloatTransparentBlack, false}};
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << "address mode " << int(c.mode) << " border " << int(c.border) << " swizzle "
                                    << c.swizzle);
    raster::SamplerState smp;  // nearest: gathers ignore the filter
    smp.address[0] = smp.address[1] = smp.address[2] = c.mode;
    smp.border = c.border;
    raster::SamplerState cmp = smp;
    cmp.compare_enable = true;
    cmp.compare_op = raster::DepthCompareOp::kLess;
    raster::SampledImage t2 = tex2, ta = arr;
    if (c.swizzle) {
      using S = raster::Swizzle;
      for (raster::SampledImage* img : {&t2, &ta}) {
        img->swizzle[0] = S::kB;
        img->swizzle[1] = S::kR;
        img->swizzle[2] = S::kOne;
        img->swizzle[3] = S::kZero;
      }
    }
    std::vector<float> out(208 * 4, -7.0f);
    abi::Descriptor d[8];
    d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
    d[1].buffer = {reinterpret_cast<uint8_t*>(in.data()), in.size() * 4};
    d[2].image = {&t2, &smp};
    d[3].image = {&ta, &smp};
    d[4].image = {&cube, &smp};
    d[5].image = {&cube_arr, &smp};
    d[6].image = {&shadow, &cmp};
    d[7].image = {&itex2, &smp};
    abi::DescriptorBinding b[8];
    for (int k = 0; k < 8; ++k) b[k] = {&d[k], 1};
    abi::DescriptorSet set{b, 8};
    abi::Resources res;
    res.sets = &set;
    res.set_count = 1;
    res.images = &raster::image_callbacks();
    const uint32_t groups[3] = {1, 1, 1};
    ASSERT_OK(dispatch(*sh, res, groups));

    const Ref ref{c};
    for (int i = 0; i < 16; ++i) {
      SCOPED_TRACE(testing::Message() << "lane " << i);
      const float s = in[i * 4], t = in[i * 4 + 1], dref = in[i * 4 + 3];
      auto got = [&](int block, int m) { return out[(block * 16 + i) * 4 + m]; };
      // Footprint texel m (0: i0j1, 1: i1j1, 2: i1j0, 3: i0j0) at an offset.
      auto at = [&](int m, int ox, int oy, int& x, int& y) {
        x = foot(s, kW, ox) + (m == 1 || m == 2 ? 1 : 0);
        y = foot(t, kH, oy) + (m <= 1 ? 1 : 0);
      };
      for (int m = 0; m < 4; ++m) {
        int x, y;
        at(m, 0, 0, x, y);
        for (int k = 0; k < 4; ++k) EXPECT_EQ(got(k, m), ref.color(x, y, 0, k)) << "component " << k << " texel " << m;
        EXPECT_EQ(got(7, m), ref.color(x, y, i % 2, 2)) << "array, texel " << m;
        EXPECT_EQ(got(10, m), ref.depth_cmp(x, y, dref)) << "depth compare, texel " << m;
        EXPECT_EQ(got(12, m), ref.icolor(x, y, 2)) << "integer, texel " << m;
        at(m, -1, 2, x, y);
        EXPECT_EQ(got(4, m), ref.color(x, y, 0, 0)) << "ConstOffset, texel " << m;
        at(m, i % 3 - 1, -32 + (i % 2) * 63, x, y);
        EXPECT_EQ(got(5, m), ref.color(x, y, 0, 1)) << "dynamic offset, texel " << m;
        at(m, 1, 0, x, y);
        EXPECT_EQ(got(11, m), ref.depth_cmp(x, y, dref)) << "depth compare with offset, texel " << m;
        // textureGatherOffsets: texel m is i0j0 of the footprint at offsets[m].
        const int offs[4][2] = {{0, 0}, {1, -1}, {-2, 3}, {31, -32}};
        at(3, offs[m][0], offs[m][1], x, y);
        EXPECT_EQ(got(6, m), ref.color(x, y, 0, 3)) << "ConstOffsets, texel " << m;
      }
      // Cubes: the face and face coordinates of the direction, then the footprint.
      const float* dir = &in[64 + i * 4];
      double a[3] = {std::fabs(dir[0]), std::fabs(dir[1]), std::fabs(dir[2])};
      int axis = a[0] >= a[1] && a[0] >= a[2] ? 0 : a[1] >= a[2] ? 1 : 2;
      int f = 2 * axis + (dir[axis] < 0 ? 1 : 0);
      // sc, tc from the inverse map: solve face_dir(f, sc, tc) * |ma| = dir.
      double p0[3], ps[3], pt[3];
      face_dir(f, 0, 0, p0);
      face_dir(f, 1, 0, ps);
      face_dir(f, 0, 1, pt);
      double sc = 0, tc = 0;
      for (int k = 0; k < 3; ++k) {
        sc += (ps[k] - p0[k]) * dir[k] / a[axis];
        tc += (pt[k] - p0[k]) * dir[k] / a[axis];
      }
      const int ci = int(std::floor((0.5 * sc + 0.5) * kCube - 0.5)), cj = int(std::floor((0.5 * tc + 0.5) * kCube - 0.5));
      for (int m = 0; m < 4; ++m) {
        const int x = ci + (m == 1 || m == 2 ? 1 : 0), y = cj + (m <= 1 ? 1 : 0);
        EXPECT_NEAR(got(8, m), CubeRef{0}.texel(f, x, y, 0), 1e-3) << "cube face " << f << " texel " << m;
        EXPECT_NEAR(got(9, m), CubeRef{i % 2}.texel(f, x, y, 1), 1e-3) << "cube array face " << f << " texel " << m;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, Gather, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
