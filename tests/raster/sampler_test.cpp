// raster/sampler.cpp against a reference sampler written here independently in
// double precision (unquantised weights, libm log2), within the precision the
// device reports: subTexelPrecisionBits = 8 and mipmapPrecisionBits = 8.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "raster/bc_decode.h"
#include "raster/format_ids.h"
#include "raster/sampler.h"
#include "raster/test_image.h"

using namespace mosaic;
using namespace mosaic::raster;
using mosaic::raster::test::TestImage;

namespace {

float f32(uint32_t u) { float f; std::memcpy(&f, &u, 4); return f; }

// A mip chain of RGBA32F levels with random values in [0, 1].
struct Texture {
  std::vector<std::unique_ptr<TestImage>> levels;
  SampledImage img;
  Texture(ViewType vt, uint32_t w, uint32_t h, uint32_t layers, uint32_t nlevels, uint32_t seed,
          FormatId fmt = fmt::R32G32B32A32_SFLOAT, uint32_t d = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    img.format = format_info(fmt);
    img.view_type = vt;
    img.levels = nlevels;
    img.layers = layers;
    for (uint32_t l = 0; l < nlevels; ++l) {
      uint32_t lw = std::max(w >> l, 1u), lh = std::max(h >> l, 1u), ld = std::max(d >> l, 1u);
      levels.push_back(std::make_unique<TestImage>(fmt, lw, lh, ld, layers));
      TestImage& t = *levels.back();
      if (fmt == fmt::R32G32B32A32_SFLOAT) {
        for (uint32_t a = 0; a < layers; ++a)
          for (uint32_t z = 0; z < ld; ++z)
            for (uint32_t y = 0; y < lh; ++y)
              for (uint32_t x = 0; x < lw; ++x) {
                float v[4] = {u01(rng), u01(rng), u01(rng), u01(rng)};
                std::memcpy(t.at(x, y, z, a), v, 16);
              }
      } else {
        t.randomize(rng);
      }
      img.level[l] = t.s;
    }
  }
  const float* texel(uint32_t level, int x, int y, int z = 0, uint32_t layer = 0) const {
    return reinterpret_cast<const float*>(levels[level]->at(uint32_t(x), uint32_t(y), uint32_t(z), layer));
  }
};

// ---- the reference ------------------------------------------------------------

// Spec "Wrapping Operation"; -1 is a border texel.
int ref_wrap(int i, int size, AddressMode m) {
  auto mirror = [](int a) { return a >= 0 ? a : -(1 + a); };
  switch (m) {
    case AddressMode::kRepeat: return int(i - size * std::floor(double(i) / size));
    case AddressMode::kMirroredRepeat: {
      int t = int(i - 2 * size * std::floor(double(i) / (2 * size)));
      return (size - 1) - mirror(t - size);
    }
    case AddressMode::kClampToEdge: return std::min(std::max(i, 0), size - 1);
    case AddressMode::kClampToBorder: return (i < 0 || i >= size) ? -1 : i;
    case AddressMode::kMirrorClampToEdge: return std::min(mirror(i), size - 1);
  }
  return 0;
}

struct Ref {
  double v[4];
};

Ref ref_border(BorderColor b) {
  switch (b) {
    case BorderColor::kFloatOpaqueBlack: case BorderColor::kIntOpaqueBlack: return {{0, 0, 0, 1}};
    case BorderColor::kFloatOpaqueWhite: case BorderColor::kIntOpaqueWhite: return {{1, 1, 1, 1}};
    default: return {{0, 0, 0, 0}};
  }
}

// 2D filtering of one level of an RGBA32F texture, exact weights.
Ref ref_level(const Texture& t, const SamplerState& s, double su, double tv, uint32_t level, FilterMode f,
              uint32_t layer = 0) {
  const Surface& sf = t.img.level[level];
  const int w = int(sf.width), h = int(sf.height);
  double u = su * w, v = tv * h;
  auto fetch = [&](int x, int y) {
    int wx = ref_wrap(x, w, s.address[0]), wy = ref_wrap(y, h, s.address[1]);
    if (wx < 0 || wy < 0) return ref_border(s.border);
    const float* p = t.texel(level, wx, wy, 0, layer);
    return Ref{{p[0], p[1], p[2], p[3]}};
  };
  if (f == FilterMode::kNearest) return fetch(int(std::floor(u)), int(std::floor(v)));
  int i0 = int(std::floor(u - 0.5)), j0 = int(std::floor(v - 0.5));
  double a = (u - 0.5) - i0, b = (v - 0.5) - j0;
  Ref t00 = fetch(i0, j0), t10 = fetch(i0 + 1, j0), t01 = fetch(i0, j0 + 1), t11 = fetch(i0 + 1, j0 + 1), r;
  for (int k = 0; k < 4; ++k)
    r.v[k] = (1 - a) * (1 - b) * t00.v[k] + a * (1 - b) * t10.v[k] + (1 - a) * b * t01.v[k] + a * b * t11.v[k];
  return r;
}

// Full 2D sample at lambda (already biased and clamped).
Ref ref_sample(const Texture& t, const SamplerState& s, double su, double tv, double lambda) {
  FilterMode f = lambda > 0 ? s.min_filter : s.mag_filter;
  double q = t.img.levels - 1;
  double d = std::min(std::max(lambda, 0.0), q);
  if (s.mipmap_mode == MipmapMode::kNearest) {
    uint32_t level = uint32_t(std::min(std::max(std::ceil(d + 0.5) - 1, 0.0), q));
    return ref_level(t, s, su, tv, level, f);
  }
  uint32_t hi = uint32_t(std::floor(d)), lo = std::min(hi + 1, uint32_t(q));
  double delta = d - hi;
  Ref a = ref_level(t, s, su, tv, hi, f), b = ref_level(t, s, su, tv, lo, f), r;
  for (int k = 0; k < 4; ++k) r.v[k] = (1 - delta) * a.v[k] + delta * b.v[k];
  return r;
}

// Precision bounds: each of the bilinear weights may be off by 1/512 (rounded to
// 1/256), so a bilinear result by 4/512 of the texel range (1); trilinear adds
// the mip weight's 1/512 over two levels. Plus float rounding.
constexpr double kBilinearTol = 4.0 / 512 + 1e-5;
constexpr double kTrilinearTol = kBilinearTol + 2.0 / 512;

double g_max_error = 0;  // largest difference seen, reported by the tests
void expect_near(const uint32_t out[4], const Ref& r, double tol, const std::string& what) {
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(f32(out[k]), r.v[k], tol) << what << " component " << k;
    g_max_error = std::max(g_max_error, std::fabs(f32(out[k]) - r.v[k]));
  }
}

SampleRequest req(float s, float t, float lod = 0.0f) {
  SampleRequest r;
  r.coord[0] = s;
  r.coord[1] = t;
  r.lod = lod;
  return r;
}

const AddressMode kModes[] = {AddressMode::kRepeat, AddressMode::kMirroredRepeat, AddressMode::kClampToEdge,
                              AddressMode::kClampToBorder, AddressMode::kMirrorClampToEdge};
const BorderColor kBorders[] = {BorderColor::kFloatTransparentBlack, BorderColor::kFloatOpaqueBlack,
                                BorderColor::kFloatOpaqueWhite};

}  // namespace

TEST(Sampler, Log2) {
  for (int e = -40; e <= 40; ++e) EXPECT_EQ(lod_log2(std::ldexp(1.0f, e)), float(e));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-30.0f, 30.0f);
  for (int i = 0; i < 10000; ++i) {
    float x = std::exp2(d(rng));
    EXPECT_NEAR(lod_log2(x), std::log2(double(x)), 2e-5) << x;
  }
  EXPECT_LT(lod_log2(0.0f), -100.0f);
  EXPECT_NEAR(lod_log2(1e-42f), std::log2(1e-42), 1e-3);
}

// Every filter x address mode x border colour, magnified and minified, at random
// coordinates in [-2, 3] (outside the image on purpose).
TEST(Sampler, FiltersAddressModesBorders) {
  Texture t(ViewType::k2D, 7, 5, 1, 1, 11);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> c(-2.0f, 3.0f);
  int checked = 0;
  for (FilterMode f : {FilterMode::kNearest, FilterMode::kLinear})
    for (AddressMode m : kModes)
      for (BorderColor b : kBorders) {
        SamplerState s;
        s.mag_filter = s.min_filter = f;
        s.address[0] = s.address[1] = m;
        s.border = b;
        for (int i = 0; i < 300; ++i) {
          float u = c(rng), v = c(rng);
          uint32_t out[4];
          sample_lane(t.img, s, req(u, v), out);
          expect_near(out, ref_level(t, s, u, v, 0, f), f == FilterMode::kLinear ? kBilinearTol : 1e-7,
                      "filter " + std::to_string(int(f)) + " mode " + std::to_string(int(m)) + " border " +
                          std::to_string(int(b)) + " at " + std::to_string(u) + "," + std::to_string(v));
          ++checked;
        }
      }
  EXPECT_EQ(checked, 2 * 5 * 3 * 300);
  std::printf("largest error vs the double reference: %.6f (bound %.6f)\n", g_max_error, kBilinearTol);
}

// Level selection and mip filtering at explicit lambdas, both mipmap modes.
TEST(Sampler, MipSelection) {
  Texture t(ViewType::k2D, 16, 8, 1, 5, 12);
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> c(0.0f, 1.0f), l(-1.0f, 6.0f);
  for (MipmapMode mm : {MipmapMode::kNearest, MipmapMode::kLinear})
    for (FilterMode f : {FilterMode::kNearest, FilterMode::kLinear}) {
      SamplerState s;
      s.mag_filter = s.min_filter = f;
      s.mipmap_mode = mm;
      for (int i = 0; i < 500; ++i) {
        float u = c(rng), v = c(rng), lambda = l(rng);
        uint32_t out[4];
        sample_lane(t.img, s, req(u, v, lambda), out);
        // A lambda within 1/512 of a nearest-mode level boundary may round either way.
        if (mm == MipmapMode::kNearest && std::fabs(lambda - std::floor(lambda) - 0.5f) < 1e-6f) continue;
        double tol = mm == MipmapMode::kLinear ? kTrilinearTol : (f == FilterMode::kLinear ? kBilinearTol : 1e-7);
        expect_near(out, ref_sample(t, s, u, v, lambda), tol, "lambda " + std::to_string(lambda));
      }
    }
  std::printf("largest error vs the double reference: %.6f (bound %.6f)\n", g_max_error, kTrilinearTol);
  // Nearest mipmapping rounds 0.5 down (the spec's preferred ceil(d + 0.5) - 1).
  SamplerState s;
  s.mipmap_mode = MipmapMode::kNearest;
  for (auto [lambda, level] : {std::pair{0.5f, 0u}, {0.51f, 1u}, {1.5f, 1u}, {1.6f, 2u}, {9.0f, 4u}, {-3.0f, 0u}}) {
    uint32_t out[4];
    sample_lane(t.img, s, req(0.3f, 0.6f, lambda), out);
    expect_near(out, ref_level(t, s, 0.3, 0.6, level, FilterMode::kNearest), 0, "level " + std::to_string(level));
  }
}

TEST(Sampler, LambdaBiasAndClamp) {
  SamplerState s;
  s.lod_bias = 1.0f;
  s.min_lod = 0.5f;
  s.max_lod = 3.25f;
  EXPECT_EQ(compute_lambda(s, 1.0f, 0.5f), 2.5f);
  EXPECT_EQ(compute_lambda(s, -4.0f, 0.0f), 0.5f);
  EXPECT_EQ(compute_lambda(s, 9.0f, 0.0f), 3.25f);
  s.lod_bias = 30.0f;  // clamped to maxSamplerLodBias = 16
  s.max_lod = 100.0f;
  EXPECT_EQ(compute_lambda(s, 0.0f, 0.0f), 16.0f);
  Texture t(ViewType::k2D, 64, 32, 1, 1, 1);
  const float dx[3] = {4.0f / 64, 0, 0}, dy[3] = {0, 1.0f / 32, 0};
  EXPECT_EQ(lambda_from_gradients(t.img, dx, dy), 2.0f);  // 4 texels per pixel
  const float gx[3] = {3.0f / 64, 5.0f / 32, 0}, gy[3] = {1.0f / 64, 1.0f / 32, 0};
  EXPECT_NEAR(lambda_from_gradients(t.img, gx, gy), std::log2(std::sqrt(34.0)), 1e-5);
}

// Texel offsets are added in the sampled level's texel units (spec: u = s * width + offset).
TEST(Sampler, Offsets) {
  Texture t(ViewType::k2D, 8, 8, 1, 2, 21);
  for (FilterMode f : {FilterMode::kNearest, FilterMode::kLinear}) {
    SamplerState s;
    s.mag_filter = s.min_filter = f;
    for (float lambda : {0.0f, 1.0f}) {
      const float w = lambda == 0.0f ? 8.0f : 4.0f;
      SampleRequest r = req(0.33f, 0.61f, lambda);
      r.offset[0] = 3;
      r.offset[1] = -2;
      uint32_t a[4], b[4];
      sample_lane(t.img, s, r, a);
      sample_lane(t.img, s, req(0.33f + 3.0f / w, 0.61f - 2.0f / w, lambda), b);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(f32(a[k]), f32(b[k]), 2e-3) << "lambda " << lambda;
    }
  }
}

// Every format format_caps reports as sampled reads back through the sampler
// exactly as decode_texel decodes it (addressing, block size, depth planes).
TEST(Sampler, EveryReportedFormat) {
  std::mt19937 rng(22);
  int formats = 0;
  for (int i = 0; i < format_count(); ++i) {
    const FormatInfo& f = format_at(i);
    if (!format_caps(f.id, false).sampled) continue;
    const FormatId plane = f.has_depth ? depth_plane_format(f.id) : f.id;
    TestImage t(plane, 3, 2);
    t.randomize(rng);
    SampledImage img;
    img.format = format_info(plane);
    img.depth = f.has_depth;
    img.level[0] = t.s;
    SamplerState s;
    uint32_t out[4];
    sample_lane(img, s, req(0.5f, 0.75f), out);  // texel (1, 1)
    TexelValue v;
    if (f.compression == Compression::BC) decode_bc_texel(f, t.at(1, 1), 1, 1, &v);  // texel (1, 1) of the block
    else decode_texel(*img.format, t.at(1, 1), &v);
    if (f.has_depth) {
      EXPECT_EQ(out[0], v.u[0]) << f.name;
      EXPECT_EQ(f32(out[3]), 1.0f) << f.name;
    } else {
      for (int k = 0; k < 4; ++k) EXPECT_EQ(out[k], v.u[k]) << f.name << " component " << k;
    }
    ++formats;
  }
  EXPECT_GT(formats, 100);
  std::printf("%d sampled formats checked\n", formats);
}

// Integer border colours on an integer format are integers.
TEST(Sampler, IntegerBorder) {
  Texture t(ViewType::k2D, 2, 2, 1, 1, 23, fmt::R32G32B32A32_UINT);
  SamplerState s;
  s.address[0] = s.address[1] = AddressMode::kClampToBorder;
  for (auto [b, e] : {std::pair{BorderColor::kIntOpaqueWhite, 1u}, {BorderColor::kIntOpaqueBlack, 0u},
                      {BorderColor::kIntTransparentBlack, 0u}}) {
    s.border = b;
    uint32_t out[4];
    sample_lane(t.img, s, req(-0.5f, 0.5f), out);
    EXPECT_EQ(out[0], e);
    EXPECT_EQ(out[3], b == BorderColor::kIntTransparentBlack ? 0u : 1u);
  }
}

// Cube maps: face selection per the spec's table and the face's s/t orientation.
TEST(Sampler, CubeFaces) {
  Texture t(ViewType::kCube, 4, 4, 6, 1, 13);
  SamplerState s;
  struct Case { float r[3]; uint32_t face; int x, y; };
  // (major axis, sc, tc) -> texel: s = (sc/|ma| + 1) / 2 * 4.
  const Case cases[] = {
      {{1.0f, -0.9f, -0.9f}, 0, 3, 3},   // +X: sc = -rz, tc = -ry
      {{-1.0f, -0.9f, 0.9f}, 1, 3, 3},   // -X: sc = +rz, tc = -ry
      {{0.9f, 1.0f, 0.9f}, 2, 3, 3},     // +Y: sc = +rx, tc = +rz
      {{0.9f, -1.0f, -0.9f}, 3, 3, 3},   // -Y: sc = +rx, tc = -rz
      {{0.9f, -0.9f, 1.0f}, 4, 3, 3},    // +Z: sc = +rx, tc = -ry
      {{-0.9f, -0.9f, -1.0f}, 5, 3, 3},  // -Z: sc = -rx, tc = -ry
      {{2.0f, 0.1f, 0.1f}, 0, 1, 1},
      {{0.1f, 0.1f, -3.0f}, 5, 1, 1},
  };
  for (const Case& c : cases) {
    SampleRequest r;
    for (int k = 0; k < 3; ++k) r.coord[k] = c.r[k];
    uint32_t out[4];
    sample_lane(t.img, s, r, out);
    const float* e = t.texel(0, c.x, c.y, 0, c.face);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(f32(out[k]), e[k]) << "face " << c.face;
  }
}

// Array layers: round to nearest even, clamped to the view's layers.
TEST(Sampler, ArrayLayers) {
  Texture t(ViewType::k2DArray, 4, 4, 3, 1, 14);
  SamplerState s;
  for (auto [a, layer] : {std::pair{1.4f, 1u}, {1.5f, 2u}, {2.5f, 2u}, {0.5f, 0u}, {-1.0f, 0u}, {7.0f, 2u}}) {
    SampleRequest r = req(0.6f, 0.1f);
    r.coord[2] = a;
    uint32_t out[4];
    sample_lane(t.img, s, r, out);
    const float* e = t.texel(0, 2, 0, 0, layer);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(f32(out[k]), e[k]) << "layer coordinate " << a;
  }
}

// 3D images filter trilinearly within a level.
TEST(Sampler, Volume) {
  Texture t(ViewType::k3D, 4, 4, 1, 1, 15, fmt::R32G32B32A32_SFLOAT, 4);
  SamplerState s;
  s.mag_filter = s.min_filter = FilterMode::kLinear;
  s.address[0] = s.address[1] = s.address[2] = AddressMode::kClampToEdge;
  SampleRequest r = req(0.5f, 0.5f);
  r.coord[2] = 0.5f;  // the centre: the mean of the 8 middle texels
  uint32_t out[4];
  sample_lane(t.img, s, r, out);
  for (int k = 0; k < 4; ++k) {
    double sum = 0;
    for (int z = 1; z <= 2; ++z)
      for (int y = 1; y <= 2; ++y)
        for (int x = 1; x <= 2; ++x) sum += t.texel(0, x, y, z)[k];
    EXPECT_NEAR(f32(out[k]), sum / 8, 1e-6);
  }
}

// sRGB is decoded before filtering; integers are returned as integers; depth
// compares per texel; the view swizzle applies last.
TEST(Sampler, FormatsCompareSwizzle) {
  Texture srgb(ViewType::k2D, 2, 1, 1, 1, 16, fmt::R8G8B8A8_SRGB);
  uint8_t* p0 = srgb.levels[0]->at(0, 0);
  uint8_t* p1 = srgb.levels[0]->at(1, 0);
  const uint8_t a[4] = {0, 0, 0, 0}, b[4] = {255, 255, 255, 255};
  std::memcpy(p0, a, 4);
  std::memcpy(p1, b, 4);
  SamplerState lin;
  lin.mag_filter = lin.min_filter = FilterMode::kLinear;
  lin.address[0] = lin.address[1] = AddressMode::kClampToEdge;
  uint32_t out[4];
  sample_lane(srgb.img, lin, req(0.5f, 0.5f), out);  // halfway: 0.5 in linear space
  EXPECT_NEAR(f32(out[0]), 0.5, 1e-6);
  EXPECT_NEAR(f32(out[3]), 0.5, 1e-6);

  Texture ui(ViewType::k2D, 3, 3, 1, 1, 17, fmt::R32G32B32A32_UINT);
  SamplerState s;
  sample_lane(ui.img, s, req(0.5f, 0.5f), out);
  const uint8_t* texel = ui.levels[0]->at(1, 1);
  for (int k = 0; k < 4; ++k) {
    uint32_t e;
    std::memcpy(&e, texel + 4 * k, 4);
    EXPECT_EQ(out[k], e);
  }

  Texture depth(ViewType::k2D, 2, 2, 1, 1, 18, fmt::D32_SFLOAT);
  depth.img.depth = true;
  const float dv[4] = {0.2f, 0.4f, 0.6f, 0.8f};
  for (int i = 0; i < 4; ++i) std::memcpy(depth.levels[0]->at(i % 2, i / 2), &dv[i], 4);
  SamplerState cmp;
  cmp.compare_enable = true;
  cmp.compare_op = DepthCompareOp::kLess;
  cmp.mag_filter = cmp.min_filter = FilterMode::kLinear;
  cmp.address[0] = cmp.address[1] = AddressMode::kClampToEdge;
  SampleRequest r = req(0.5f, 0.5f);
  r.compare = true;
  r.dref = 0.5f;  // less than 0.6 and 0.8: half the texels pass
  sample_lane(depth.img, cmp, r, out);
  EXPECT_EQ(f32(out[0]), 0.5f);
  SamplerState near;
  sample_lane(depth.img, near, req(0.75f, 0.75f), out);  // no compare: (D, 0, 0, 1)
  EXPECT_EQ(f32(out[0]), 0.8f);
  EXPECT_EQ(f32(out[1]), 0.0f);
  EXPECT_EQ(f32(out[3]), 1.0f);

  Texture sw(ViewType::k2D, 1, 1, 1, 1, 19);
  sw.img.swizzle[0] = Swizzle::kB;
  sw.img.swizzle[1] = Swizzle::kZero;
  sw.img.swizzle[2] = Swizzle::kR;
  sw.img.swizzle[3] = Swizzle::kOne;
  sample_lane(sw.img, s, req(0.5f, 0.5f), out);
  const float* e = sw.texel(0, 0, 0);
  EXPECT_EQ(f32(out[0]), e[2]);
  EXPECT_EQ(f32(out[1]), 0.0f);
  EXPECT_EQ(f32(out[2]), e[0]);
  EXPECT_EQ(f32(out[3]), 1.0f);
}

// The SIMD-group callbacks: implicit LOD from a quad, texel fetch, queries.
TEST(Sampler, Callbacks) {
  Texture t(ViewType::k2D, 32, 16, 1, 4, 20);
  SamplerState s;
  s.mag_filter = s.min_filter = FilterMode::kLinear;
  s.mipmap_mode = MipmapMode::kLinear;
  const mosaic::abi::ImageCallbacks& cb = image_callbacks();
  mosaic::abi::ImageDescriptor d{&t.img, &s};
  const uint32_t W = 8;
  uint32_t cs[W], ct[W], zero[W] = {}, lod[W], res[4][W];
  // Two quads: 2 and 4.5 texels per pixel horizontally (lambda 1 and log2 4.5).
  const float step[2] = {2.0f / 32, 4.5f / 32};
  for (uint32_t l = 0; l < W; ++l) {
    float x = float(l & 1), y = float((l >> 1) & 1);
    float u = 0.3f + x * step[l / 4], v = 0.4f + y * (1.0f / 16);
    std::memcpy(&cs[l], &u, 4);
    std::memcpy(&ct[l], &v, 4);
  }
  mosaic::abi::ImageOperands op;
  op.lane_count = W;
  op.mask = 0xff;
  op.flags = mosaic::abi::kImageImplicitLod;
  op.coord[0] = cs;
  op.coord[1] = ct;
  op.coord[2] = op.coord[3] = zero;
  op.lod = zero;
  for (int k = 0; k < 3; ++k) op.grad_x[k] = op.grad_y[k] = op.offset[k] = zero;
  op.dref = zero;
  for (int k = 0; k < 4; ++k) op.result[k] = res[k];
  cb.sample(&d, &op);
  for (uint32_t l = 0; l < W; ++l) {
    uint32_t out[4];
    SampleRequest r = req(f32(cs[l]), f32(ct[l]), l < 4 ? 1.0f : lod_log2(4.5f));
    sample_lane(t.img, s, r, out);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(res[k][l], out[k]) << "lane " << l;
  }
  // Fetch: level 1 is 16x8; (15, 7) is in range, (16, 0) and level 4 are not.
  int32_t fx[W] = {15, 16, 0, 3}, fy[W] = {7, 0, 0, 2}, fl[W] = {1, 1, 4, 0};
  op.flags = mosaic::abi::kImageLod;
  op.mask = 0xf;
  op.coord[0] = reinterpret_cast<uint32_t*>(fx);
  op.coord[1] = reinterpret_cast<uint32_t*>(fy);
  op.lod = reinterpret_cast<uint32_t*>(fl);
  cb.fetch(&d, &op);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(f32(res[k][0]), t.texel(1, 15, 7)[k]);
    EXPECT_EQ(res[k][1], 0u);
    EXPECT_EQ(res[k][2], 0u);
    EXPECT_EQ(f32(res[k][3]), t.texel(0, 3, 2)[k]);
  }
  // Size at levels 0..3 and the level count.
  for (uint32_t l = 0; l < 4; ++l) lod[l] = l;
  op.lod = lod;
  cb.query(&d, mosaic::abi::ImageQuery::kSize, &op);
  for (uint32_t l = 0; l < 4; ++l) {
    EXPECT_EQ(res[0][l], 32u >> l);
    EXPECT_EQ(res[1][l], 16u >> l);
  }
  cb.query(&d, mosaic::abi::ImageQuery::kLevels, &op);
  EXPECT_EQ(res[0][0], 4u);
  (void)lod;
}

// ---- anisotropic filtering ------------------------------------------------------
// The method of sampler.h's anisotropic_lod (the spec's example in "Texel
// Anisotropic Filtering"), written again here in double: rho from the
// texel-scaled derivatives, eta = min(rho_max / rho_min, maxAnisotropy),
// lambda = log2(rho_max / eta), ceil(eta) trilinear probes along the major axis.

namespace {

struct AnisoCase {
  double u, v, dx[2], dy[2];
};

// Double-precision anisotropic sample of a 2D texture; `lambda_out` and
// `n_out` report the reference's LOD and probe count.
Ref ref_aniso(const Texture& t, const SamplerState& s, const AnisoCase& c, double shader_bias = 0,
              double* lambda_out = nullptr, int* n_out = nullptr) {
  const double w = t.img.level[0].width, h = t.img.level[0].height;
  const double rx = std::hypot(c.dx[0] * w, c.dx[1] * h), ry = std::hypot(c.dy[0] * w, c.dy[1] * h);
  const bool major_y = !(rx > ry);
  const double rmax = std::max(rx, ry), rmin = std::min(rx, ry);
  double eta = rmin == 0 ? s.max_anisotropy : std::min(rmax / rmin, double(s.max_anisotropy));
  eta = std::max(eta, 1.0);
  const int n = int(std::ceil(eta));
  double lambda = std::log2(rmax / eta) + std::clamp(s.lod_bias + shader_bias, -16.0, 16.0);
  lambda = std::min(std::max(lambda, double(s.min_lod)), double(s.max_lod));
  if (lambda_out) *lambda_out = lambda;
  if (n_out) *n_out = n;
  const double* d = major_y ? c.dy : c.dx;
  Ref sum{{0, 0, 0, 0}};
  for (int i = 1; i <= n; ++i) {
    const double k = double(i) / (n + 1) - 0.5;
    Ref r = ref_sample(t, s, c.u + d[0] * k, c.v + d[1] * k, lambda);
    for (int j = 0; j < 4; ++j) sum.v[j] += r.v[j] / n;
  }
  return sum;
}

// Random footprints: a major axis of 0.5..80 texels at a random angle, a minor
// axis up to 24 times shorter, x and y swapped at random. Ratios within 1e-3
// of an integer below the limit are skipped (float and double may ceil them
// differently).
std::vector<AnisoCase> aniso_cases(const Texture& t, float max_aniso, int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 2.0), len(std::log(0.5), std::log(80.0)), ratio(1.0, 24.0),
      ang(0.0, 6.283185307179586);
  const double w = t.img.level[0].width, h = t.img.level[0].height;
  std::vector<AnisoCase> out;
  while (int(out.size()) < count) {
    const double l = std::exp(len(rng)), q = ratio(rng), a = ang(rng);
    if (q < max_aniso && std::fabs(q - std::round(q)) < 1e-3) continue;
    AnisoCase c;
    c.u = pos(rng);
    c.v = pos(rng);
    double major[2] = {l * std::cos(a) / w, l * std::sin(a) / h}, minor[2] = {-l / q * std::sin(a) / w, l / q * std::cos(a) / h};
    const bool swap = rng() & 1u;
    for (int k = 0; k < 2; ++k) {
      // Rounded to float first: the device sees float gradients.
      c.dx[k] = float(swap ? minor[k] : major[k]);
      c.dy[k] = float(swap ? major[k] : minor[k]);
    }
    out.push_back(c);
  }
  return out;
}

mosaic::abi::ImageOperands operands(uint32_t lanes, uint32_t flags, uint32_t* coord[2], uint32_t* zero,
                                    uint32_t (*res)[8]) {
  mosaic::abi::ImageOperands op;
  op.lane_count = lanes;
  op.mask = (1u << lanes) - 1;
  op.flags = flags;
  op.coord[0] = coord[0];
  op.coord[1] = coord[1];
  op.coord[2] = op.coord[3] = zero;
  op.lod = zero;
  for (int k = 0; k < 3; ++k) op.grad_x[k] = op.grad_y[k] = op.offset[k] = zero;
  op.dref = zero;
  for (int k = 0; k < 4; ++k) op.result[k] = res[k];
  return op;
}

uint32_t bits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }

}  // namespace

// anisotropic_lod against the double formulas: probe count and LOD.
TEST(SamplerAnisotropy, Lod) {
  Texture t(ViewType::k2D, 64, 32, 1, 1, 30);
  for (float max_aniso : {2.0f, 4.0f, 16.0f}) {
    SamplerState s;
    s.max_anisotropy = max_aniso;
    s.min_lod = -1000.0f;  // lambda_base itself, unclamped
    int clamped = 0;
    for (const AnisoCase& c : aniso_cases(t, max_aniso, 2000, 31)) {
      const float dx[3] = {float(c.dx[0]), float(c.dx[1]), 0}, dy[3] = {float(c.dy[0]), float(c.dy[1]), 0};
      const AnisotropicLod a = anisotropic_lod(t.img, dx, dy, max_aniso);
      double lambda;
      int n;
      ref_aniso(t, s, c, 0, &lambda, &n);
      EXPECT_EQ(int(a.probes), n) << c.dx[0] << " " << c.dx[1] << " " << c.dy[0] << " " << c.dy[1];
      EXPECT_NEAR(a.lambda_base, lambda, 1e-4);
      clamped += n == int(max_aniso);
    }
    EXPECT_GT(clamped, 100) << "the limit is reached by some footprints";
  }
  // Degenerate derivatives: zero (magnification), one axis zero (the limit).
  const float z[3] = {0, 0, 0}, x[3] = {0.5f, 0, 0};
  EXPECT_EQ(anisotropic_lod(t.img, z, z, 16.0f).probes, 1u);
  EXPECT_LT(anisotropic_lod(t.img, z, z, 16.0f).lambda_base, -100.0f);
  const AnisotropicLod one = anisotropic_lod(t.img, x, z, 16.0f);
  EXPECT_EQ(one.probes, 16u);
  EXPECT_FALSE(one.major_y);
  EXPECT_NEAR(one.lambda_base, std::log2(32.0 / 16.0), 1e-5);
  const float inf[3] = {INFINITY, 0, 0};
  EXPECT_EQ(anisotropic_lod(t.img, inf, z, 16.0f).probes, 16u);  // bounded
}

// Explicit gradients through the SIMD-group callback against the double
// reference, trilinear probes, maxAnisotropy 16 and 4 (the clamp), and the
// anisotropic result must be far from the isotropic one for most footprints.
TEST(SamplerAnisotropy, Gradients) {
  Texture t(ViewType::k2D, 64, 64, 1, 7, 32);
  const mosaic::abi::ImageCallbacks& cb = image_callbacks();
  for (float max_aniso : {16.0f, 4.0f}) {
    SamplerState s;
    s.mag_filter = s.min_filter = FilterMode::kLinear;
    s.mipmap_mode = MipmapMode::kLinear;
    s.max_anisotropy = max_aniso;
    SamplerState iso = s;
    iso.max_anisotropy = 1.0f;
    mosaic::abi::ImageDescriptor d{&t.img, &s};
    const std::vector<AnisoCase> cases = aniso_cases(t, max_aniso, 1600, 33);
    int far_from_iso = 0;
    for (size_t i = 0; i < cases.size(); i += 8) {
      uint32_t cu[8], cv[8], gx[2][8], gy[2][8], zero[8] = {}, res[4][8];
      for (uint32_t l = 0; l < 8; ++l) {
        const AnisoCase& c = cases[i + l];
        cu[l] = bits(float(c.u));
        cv[l] = bits(float(c.v));
        for (int k = 0; k < 2; ++k) {
          gx[k][l] = bits(float(c.dx[k]));
          gy[k][l] = bits(float(c.dy[k]));
        }
      }
      uint32_t* coord[2] = {cu, cv};
      mosaic::abi::ImageOperands op = operands(8, mosaic::abi::kImageGrad, coord, zero, res);
      for (int k = 0; k < 2; ++k) {
        op.grad_x[k] = gx[k];
        op.grad_y[k] = gy[k];
      }
      cb.sample(&d, &op);
      for (uint32_t l = 0; l < 8; ++l) {
        AnisoCase c = cases[i + l];
        c.u = f32(cu[l]);
        c.v = f32(cv[l]);
        const Ref r = ref_aniso(t, s, c);
        const uint32_t out[4] = {res[0][l], res[1][l], res[2][l], res[3][l]};
        expect_near(out, r, kTrilinearTol + 1e-4, "aniso " + std::to_string(i + l));
        const Ref ri = ref_aniso(t, iso, c);
        double diff = 0;
        for (int k = 0; k < 4; ++k) diff = std::max(diff, std::fabs(ri.v[k] - r.v[k]));
        far_from_iso += diff > 3 * kTrilinearTol;
      }
    }
    EXPECT_GT(far_from_iso, int(cases.size()) / 2) << "anisotropy changes most results";
  }
}

// Implicit LOD: the quad's coarse differences are the derivatives, the same
// probes for the four lanes; with an explicit LOD anisotropy is ignored.
TEST(SamplerAnisotropy, ImplicitAndExplicitLod) {
  Texture t(ViewType::k2D, 64, 64, 1, 7, 34);
  SamplerState s;
  s.mag_filter = s.min_filter = FilterMode::kLinear;
  s.mipmap_mode = MipmapMode::kLinear;
  s.max_anisotropy = 16.0f;
  const mosaic::abi::ImageCallbacks& cb = image_callbacks();
  mosaic::abi::ImageDescriptor d{&t.img, &s};
  const std::vector<AnisoCase> cases = aniso_cases(t, 16.0f, 400, 35);
  for (size_t i = 0; i < cases.size(); i += 2) {
    uint32_t cu[8], cv[8], zero[8] = {}, res[4][8], lod[8];
    for (uint32_t l = 0; l < 8; ++l) {
      const AnisoCase& c = cases[i + l / 4];
      const float x = float(l & 1), y = float((l >> 1) & 1);
      cu[l] = bits(float(c.u + x * c.dx[0] + y * c.dy[0]));
      cv[l] = bits(float(c.v + x * c.dx[1] + y * c.dy[1]));
      lod[l] = bits(1.5f);
    }
    uint32_t* coord[2] = {cu, cv};
    mosaic::abi::ImageOperands op = operands(8, mosaic::abi::kImageImplicitLod, coord, zero, res);
    cb.sample(&d, &op);
    for (uint32_t l = 0; l < 8; ++l) {
      // The reference takes the derivatives the device sees: float differences.
      AnisoCase c;
      const uint32_t q = l & ~3u;
      c.u = f32(cu[l]);
      c.v = f32(cv[l]);
      c.dx[0] = double(f32(cu[q + 1]) - f32(cu[q]));
      c.dx[1] = double(f32(cv[q + 1]) - f32(cv[q]));
      c.dy[0] = double(f32(cu[q + 2]) - f32(cu[q]));
      c.dy[1] = double(f32(cv[q + 2]) - f32(cv[q]));
      const uint32_t out[4] = {res[0][l], res[1][l], res[2][l], res[3][l]};
      expect_near(out, ref_aniso(t, s, c), kTrilinearTol + 1e-4, "implicit " + std::to_string(i) + " lane " +
                  std::to_string(l));
    }
    // Explicit LOD 1.5: the isotropic trilinear sample.
    op.flags = mosaic::abi::kImageLod;
    op.lod = lod;
    cb.sample(&d, &op);
    for (uint32_t l = 0; l < 8; ++l) {
      const uint32_t out[4] = {res[0][l], res[1][l], res[2][l], res[3][l]};
      expect_near(out, ref_sample(t, s, f32(cu[l]), f32(cv[l]), 1.5), kTrilinearTol, "explicit lod");
    }
  }
}
