// blit() against a double-precision reference of the spec's "Image Copies With
// Scaling": dst texel centre -> source coordinate, nearest = floor, linear =
// weights around u - 0.5, clamp to edge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "raster/format_ids.h"
#include "raster/transfer.h"
#include "test_image.h"

using namespace mosaic::raster;
using mosaic::raster::test::TestImage;

namespace {

double map_coord(int32_t x, int32_t s0, int32_t s1, int32_t d0, int32_t d1) {
  return s0 + (x + 0.5 - d0) * double(s1 - s0) / double(d1 - d0);
}
int32_t clampi(double f, int32_t size) { return f < 0 ? 0 : f > size - 1 ? size - 1 : int32_t(f); }

using Fetch = std::function<double(int32_t, int32_t, int32_t)>;

double ref_sample(const Fetch& fetch, int32_t W, int32_t H, int32_t D, double u, double v, double w, bool linear) {
  if (!linear) return fetch(clampi(std::floor(u), W), clampi(std::floor(v), H), clampi(std::floor(w), D));
  const double tu = u - 0.5, tv = v - 0.5, tw = w - 0.5;
  const double fu = std::floor(tu), fv = std::floor(tv), fw = std::floor(tw);
  const double a = tu - fu, b = tv - fv, c = tw - fw;
  double sum = 0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const double wt = (di ? a : 1 - a) * (dj ? b : 1 - b) * (dk ? c : 1 - c);
        sum += wt * fetch(clampi(fu + di, W), clampi(fv + dj, H), clampi(fw + dk, D));
      }
  return sum;
}

// Checks every texel of dst: inside the dst box against the reference for each of
// `channels` channels (given by `got`), outside unchanged (0xCD sentinel).
void check_blit(TestImage& dst, const Offset3 sb[2], const Offset3 db[2], const TestImage& src,
                const std::function<double(int32_t, int32_t, int32_t, int)>& fetch,
                const std::function<double(const uint8_t*, int)>& got, int channels, bool linear, double tol) {
  const int32_t x0 = std::min(db[0].x, db[1].x), x1 = std::max(db[0].x, db[1].x);
  const int32_t y0 = std::min(db[0].y, db[1].y), y1 = std::max(db[0].y, db[1].y);
  const int32_t z0 = std::min(db[0].z, db[1].z), z1 = std::max(db[0].z, db[1].z);
  for (uint32_t z = 0; z < dst.s.depth; ++z)
    for (uint32_t y = 0; y < dst.s.height; ++y)
      for (uint32_t x = 0; x < dst.s.width; ++x) {
        const uint8_t* p = dst.at(x, y, z);
        const int32_t X = int32_t(x), Y = int32_t(y), Z = int32_t(z);
        if (X < x0 || X >= x1 || Y < y0 || Y >= y1 || Z < z0 || Z >= z1) {
          for (uint32_t i = 0; i < dst.f->block_bytes; ++i) ASSERT_EQ(p[i], 0xCD) << x << "," << y << "," << z;
          continue;
        }
        const double u = map_coord(X, sb[0].x, sb[1].x, db[0].x, db[1].x);
        const double v = map_coord(Y, sb[0].y, sb[1].y, db[0].y, db[1].y);
        const double w = map_coord(Z, sb[0].z, sb[1].z, db[0].z, db[1].z);
        for (int c = 0; c < channels; ++c) {
          const double ref = ref_sample([&](int32_t i, int32_t j, int32_t k) { return fetch(i, j, k, c); },
                                        int32_t(src.s.width), int32_t(src.s.height), int32_t(src.s.depth), u, v, w, linear);
          ASSERT_NEAR(got(p, c), ref, tol) << "texel " << x << "," << y << "," << z << " channel " << c;
        }
      }
}

float rd_f32(const uint8_t* p, int c) { float f; std::memcpy(&f, p + 4 * c, 4); return f; }

void random_floats(TestImage& img, std::mt19937& rng, float lo, float hi) {
  std::uniform_real_distribution<float> dist(lo, hi);
  const int n = img.f->block_bytes / 4;
  for (uint32_t z = 0; z < img.s.depth; ++z)
    for (uint32_t y = 0; y < img.s.height; ++y)
      for (uint32_t x = 0; x < img.s.width; ++x)
        for (int c = 0; c < n; ++c) {
          const float f = dist(rng);
          std::memcpy(img.at(x, y, z) + 4 * c, &f, 4);
        }
}

}  // namespace

TEST(Blit, NearestScaledAndFlipped) {
  std::mt19937 rng(10);
  TestImage src(fmt::R32_SFLOAT, 7, 5);
  random_floats(src, rng, -10, 10);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int) { return double(rd_f32(src.at(i, j, k), 0)); };
  struct Case { Offset3 sb[2], db[2]; };
  const Case cases[] = {
      {{{1, 0, 0}, {6, 5, 1}}, {{12, 1, 0}, {0, 9, 1}}},   // magnify, dst flipped in x
      {{{0, 5, 0}, {7, 0, 1}}, {{2, 2, 0}, {5, 4, 1}}},    // minify, src flipped in y
      {{{7, 5, 0}, {0, 0, 1}}, {{0, 0, 0}, {14, 10, 1}}},  // both axes flipped, 2x
      {{{0, 0, 0}, {7, 5, 1}}, {{3, 2, 0}, {10, 7, 1}}},   // 1:1 (contiguous rows)
  };
  for (FormatId dfmt : {fmt::R32_SFLOAT, fmt::R32G32B32A32_SFLOAT}) {  // raw path and conversion path
    for (const Case& c : cases) {
      TestImage dst(dfmt, 14, 10);
      blit(src.s, c.sb, 0, dst.s, c.db, 0, Filter::Nearest);
      check_blit(dst, c.sb, c.db, src, fetch, rd_f32, 1, false, 0.0);
      if (dfmt == fmt::R32G32B32A32_SFLOAT) {  // missing components read as (0, 0, 1)
        const uint8_t* p = dst.at(std::min(c.db[0].x, c.db[1].x), std::min(c.db[0].y, c.db[1].y));
        EXPECT_EQ(rd_f32(p, 1), 0.0f);
        EXPECT_EQ(rd_f32(p, 3), 1.0f);
      }
    }
  }
}

TEST(Blit, LinearScaled2D) {
  std::mt19937 rng(11);
  TestImage src(fmt::R32G32B32A32_SFLOAT, 6, 5);
  random_floats(src, rng, -1, 1);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int c) { return double(rd_f32(src.at(i, j, k), c)); };
  const Offset3 sb1[2] = {{0, 0, 0}, {6, 5, 1}}, db1[2] = {{1, 1, 0}, {10, 7, 1}};
  TestImage d1(fmt::R32G32B32A32_SFLOAT, 11, 8);
  blit(src.s, sb1, 0, d1.s, db1, 0, Filter::Linear);
  check_blit(d1, sb1, db1, src, fetch, rd_f32, 4, true, 1e-5);
  const Offset3 sb2[2] = {{5, 1, 0}, {1, 4, 1}}, db2[2] = {{0, 3, 0}, {3, 0, 1}};  // minify, flips
  TestImage d2(fmt::R32G32B32A32_SFLOAT, 3, 3);
  blit(src.s, sb2, 0, d2.s, db2, 0, Filter::Linear);
  check_blit(d2, sb2, db2, src, fetch, rd_f32, 4, true, 1e-5);
}

TEST(Blit, Linear3DWithZFlip) {
  std::mt19937 rng(12);
  TestImage src(fmt::R32_SFLOAT, 4, 3, 5);
  random_floats(src, rng, 0, 4);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int) { return double(rd_f32(src.at(i, j, k), 0)); };
  const Offset3 sb[2] = {{0, 0, 5}, {4, 3, 0}}, db[2] = {{0, 0, 0}, {6, 4, 3}};
  TestImage dst(fmt::R32_SFLOAT, 7, 4, 4);
  blit(src.s, sb, 0, dst.s, db, 0, Filter::Linear);
  check_blit(dst, sb, db, src, fetch, rd_f32, 1, true, 1e-5);
  TestImage dn(fmt::R32_SFLOAT, 6, 4, 3);
  blit(src.s, sb, 0, dn.s, db, 0, Filter::Nearest);
  check_blit(dn, sb, db, src, fetch, rd_f32, 1, false, 0.0);
}

TEST(Blit, OneDimensionalAndLayers) {
  TestImage src(fmt::R32_SFLOAT, 8, 1, 1, 2);
  for (int x = 0; x < 8; ++x) {
    const float a = float(x * x), b = -1.0f;
    std::memcpy(src.at(x, 0, 0, 1), &a, 4);
    std::memcpy(src.at(x, 0, 0, 0), &b, 4);
  }
  TestImage dst(fmt::R32_SFLOAT, 3, 1, 1, 2);
  const Offset3 sb[2] = {{0, 0, 0}, {8, 1, 1}}, db[2] = {{0, 0, 0}, {3, 1, 1}};
  blit(src.s, sb, 1, dst.s, db, 1, Filter::Linear);
  // Centres map to u = 4/3, 4, 20/3; taps around u - 0.5.
  const double expect[3] = {0 + (1 - 0) * (4.0 / 3 - 0.5 - 0) * 1.0, 3 * 3 + (16 - 9) * 0.5, 36 + (49 - 36) * (20.0 / 3 - 0.5 - 6)};
  for (int x = 0; x < 3; ++x) EXPECT_NEAR(rd_f32(dst.at(x, 0, 0, 1), 0), expect[x], 1e-5);
  EXPECT_EQ(dst.at(0, 0, 0, 0)[0], 0xCD);  // layer 0 untouched
}

TEST(Blit, UnormToFloatLinear) {
  std::mt19937 rng(13);
  TestImage src(fmt::R8G8B8A8_UNORM, 5, 5);
  src.randomize(rng);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int c) { return src.at(i, j, k)[c] / 255.0; };
  const Offset3 sb[2] = {{0, 0, 0}, {5, 5, 1}}, db[2] = {{8, 0, 0}, {0, 3, 1}};
  TestImage dst(fmt::R32G32B32A32_SFLOAT, 8, 3);
  blit(src.s, sb, 0, dst.s, db, 0, Filter::Linear);
  check_blit(dst, sb, db, src, fetch, rd_f32, 4, true, 1e-5);
}

TEST(Blit, FloatToSrgbAndUnorm) {
  std::mt19937 rng(14);
  TestImage src(fmt::R32G32B32A32_SFLOAT, 9, 4);
  random_floats(src, rng, -0.2f, 1.2f);
  const Offset3 sb[2] = {{0, 0, 0}, {9, 4, 1}}, db[2] = {{0, 0, 0}, {9, 4, 1}};
  for (FormatId dfmt : {fmt::R8G8B8A8_SRGB, fmt::B8G8R8A8_UNORM}) {
    TestImage dst(dfmt, 9, 4);
    blit(src.s, sb, 0, dst.s, db, 0, Filter::Nearest);
    const bool srgb = dfmt == fmt::R8G8B8A8_SRGB;
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 9; ++x)
        for (int c = 0; c < 4; ++c) {
          double l = std::min(1.0, std::max(0.0, double(rd_f32(src.at(x, y), c))));
          if (srgb && c < 3) l = l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
          const int byte = srgb ? c : (c < 3 ? 2 - c : 3);
          EXPECT_NEAR(dst.at(x, y)[byte], l * 255.0, 0.5 + 1e-6) << x << "," << y << " c" << c;
        }
  }
}

TEST(Blit, IntegerFormatsClamp) {
  std::mt19937 rng(15);
  TestImage src(fmt::R16G16_SINT, 4, 4);
  src.randomize(rng);
  const Offset3 sb[2] = {{0, 0, 0}, {4, 4, 1}}, db[2] = {{8, 8, 0}, {0, 0, 1}};
  TestImage dst(fmt::R8G8_SINT, 8, 8);
  blit(src.s, sb, 0, dst.s, db, 0, Filter::Nearest);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int c) {
    int16_t v;
    std::memcpy(&v, src.at(i, j, k) + 2 * c, 2);
    return double(std::min(127, std::max(-128, int(v))));
  };
  check_blit(dst, sb, db, src, fetch, [](const uint8_t* p, int c) { return double(int8_t(p[c])); }, 2, false, 0.0);

  TestImage usrc(fmt::R32_UINT, 2, 1), udst(fmt::R16_UINT, 2, 1);
  const uint32_t uvals[2] = {70000, 1234};
  std::memcpy(usrc.at(0, 0), &uvals[0], 4);
  std::memcpy(usrc.at(1, 0), &uvals[1], 4);
  const Offset3 b[2] = {{0, 0, 0}, {2, 1, 1}};
  blit(usrc.s, b, 0, udst.s, b, 0, Filter::Nearest);
  uint16_t out[2];
  std::memcpy(&out[0], udst.at(0, 0), 2);
  std::memcpy(&out[1], udst.at(1, 0), 2);
  EXPECT_EQ(out[0], 65535);
  EXPECT_EQ(out[1], 1234);
}

TEST(Blit, SameFormatNearestKeepsBits) {
  // SNORM -128 would decode to -1 and re-encode as -127; same-format nearest
  // blits move the bits unchanged, flipped or not.
  TestImage src(fmt::R8_SNORM, 4, 1), dst(fmt::R8_SNORM, 4, 1), flip(fmt::R8_SNORM, 4, 1);
  const uint8_t v[4] = {0x80, 0x81, 0x00, 0x7F};
  std::memcpy(src.at(0, 0), v, 4);
  const Offset3 sb[2] = {{0, 0, 0}, {4, 1, 1}}, db[2] = {{4, 0, 0}, {0, 1, 1}};
  blit(src.s, sb, 0, dst.s, sb, 0, Filter::Nearest);
  blit(src.s, sb, 0, flip.s, db, 0, Filter::Nearest);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(dst.at(i, 0)[0], v[i]);
    EXPECT_EQ(flip.at(i, 0)[0], v[3 - i]);
  }
}

TEST(Blit, DepthAndStencilPlanesNearest) {
  std::mt19937 rng(16);
  TestImage src(fmt::D32_SFLOAT, 5, 3);
  random_floats(src, rng, 0, 1);
  const Offset3 sb[2] = {{0, 0, 0}, {5, 3, 1}}, db[2] = {{0, 6, 0}, {10, 0, 1}};
  TestImage dst(fmt::D32_SFLOAT, 10, 6);
  blit(src.s, sb, 0, dst.s, db, 0, Filter::Nearest);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int) { return double(rd_f32(src.at(i, j, k), 0)); };
  check_blit(dst, sb, db, src, fetch, rd_f32, 1, false, 0.0);

  TestImage ssrc(fmt::S8_UINT, 5, 3);
  ssrc.randomize(rng);
  TestImage sdst(fmt::S8_UINT, 10, 6);
  blit(ssrc.s, sb, 0, sdst.s, db, 0, Filter::Nearest);
  check_blit(sdst, sb, db, ssrc, [&](int32_t i, int32_t j, int32_t k, int) { return double(ssrc.at(i, j, k)[0]); },
             [](const uint8_t* p, int) { return double(p[0]); }, 1, false, 0.0);

  TestImage d16s(fmt::D16_UNORM, 2, 1), d16d(fmt::D16_UNORM, 4, 1);
  const uint16_t dv[2] = {7, 65535};
  std::memcpy(d16s.at(0, 0), dv, 4);
  const Offset3 a[2] = {{0, 0, 0}, {2, 1, 1}}, b[2] = {{0, 0, 0}, {4, 1, 1}};
  blit(d16s.s, a, 0, d16d.s, b, 0, Filter::Nearest);
  uint16_t o[4];
  std::memcpy(o, d16d.at(0, 0), 8);
  EXPECT_EQ(o[0], 7); EXPECT_EQ(o[1], 7); EXPECT_EQ(o[2], 65535); EXPECT_EQ(o[3], 65535);
}

TEST(Blit, SrgbSourceFiltersInLinear) {
  std::mt19937 rng(17);
  TestImage src(fmt::R8G8B8A8_SRGB, 4, 4);
  src.randomize(rng);
  auto fetch = [&](int32_t i, int32_t j, int32_t k, int c) {
    const double s = src.at(i, j, k)[c] / 255.0;
    if (c == 3) return s;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  const Offset3 sb[2] = {{0, 0, 0}, {4, 4, 1}}, db[2] = {{0, 0, 0}, {7, 5, 1}};
  TestImage dst(fmt::R32G32B32A32_SFLOAT, 7, 5);
  blit(src.s, sb, 0, dst.s, db, 0, Filter::Linear);
  check_blit(dst, sb, db, src, fetch, rd_f32, 4, true, 1e-5);
}

// BC sources (BLIT_SRC, required with textureCompressionBC): texels decoded
// from their blocks. Two BC1 blocks of one colour each (4-colour mode, every
// index 0: colour0 = pure red 0xF800, or colour1 = pure blue 0x001F), so the
// decoded texels are exact and the reference is the spec's filter over them.
TEST(Blit, Bc1SourceNearestAndLinear) {
  TestImage src(fmt::BC1_RGBA_UNORM_BLOCK, 8, 4);
  const uint8_t red_block[8] = {0x00, 0xF8, 0x1F, 0x00, 0, 0, 0, 0};          // indices 0: colour0
  const uint8_t blue_block[8] = {0x00, 0xF8, 0x1F, 0x00, 0x55, 0x55, 0x55, 0x55};  // indices 1: colour1
  std::memcpy(src.at(0, 0), red_block, 8);
  std::memcpy(src.at(4, 0), blue_block, 8);
  auto fetch = [&](int32_t i, int32_t, int32_t, int c) {
    const double red[4] = {1, 0, 0, 1}, blue[4] = {0, 0, 1, 1};
    return i < 4 ? red[c] : blue[c];
  };
  const Offset3 sb[2] = {{0, 0, 0}, {8, 4, 1}};
  const Offset3 same[2] = {{0, 0, 0}, {8, 4, 1}}, wide[2] = {{1, 0, 0}, {17, 3, 1}}, flipped[2] = {{8, 4, 0}, {0, 0, 1}};
  TestImage d1(fmt::R32G32B32A32_SFLOAT, 8, 4);
  blit(src.s, sb, 0, d1.s, same, 0, Filter::Nearest);
  check_blit(d1, sb, same, src, fetch, rd_f32, 4, false, 0.0);
  TestImage d2(fmt::R32G32B32A32_SFLOAT, 18, 4);
  blit(src.s, sb, 0, d2.s, wide, 0, Filter::Linear);
  check_blit(d2, sb, wide, src, fetch, rd_f32, 4, true, 1e-6);
  TestImage d3(fmt::R32G32B32A32_SFLOAT, 8, 4);
  blit(src.s, sb, 0, d3.s, flipped, 0, Filter::Linear);
  check_blit(d3, sb, flipped, src, fetch, rd_f32, 4, true, 1e-6);
  // And into an 8-bit UNORM destination through the format's rounding.
  TestImage d4(fmt::R8G8B8A8_UNORM, 8, 4);
  blit(src.s, sb, 0, d4.s, same, 0, Filter::Nearest);
  EXPECT_EQ(d4.at(1, 1)[0], 255);
  EXPECT_EQ(d4.at(1, 1)[2], 0);
  EXPECT_EQ(d4.at(6, 2)[0], 0);
  EXPECT_EQ(d4.at(6, 2)[2], 255);
}
