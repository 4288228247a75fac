// copy_texels, fill_texels and resolve against straightforward per-texel loops.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "raster/format_ids.h"
#include "raster/transfer.h"
#include "test_image.h"

using namespace mosaic::raster;
using mosaic::raster::test::TestImage;

namespace {

bool inside(uint32_t v, int32_t lo, uint32_t n) { return int64_t(v) >= lo && int64_t(v) < int64_t(lo) + n; }

}  // namespace

TEST(Copy, SubBoxLayersAndSamples) {
  std::mt19937 rng(1);
  TestImage src(fmt::R8G8B8A8_UNORM, 9, 7, 1, 3, 4), dst(fmt::R8G8B8A8_UINT, 11, 6, 1, 2, 4);
  src.randomize(rng);
  const std::vector<uint8_t> before = dst.mem;
  copy_texels(src.s, {2, 1, 0}, 1, dst.s, {5, 3, 0}, 0, {6, 3, 1}, 2);
  for (uint32_t l = 0; l < 2; ++l)
    for (uint32_t y = 0; y < 6; ++y)
      for (uint32_t x = 0; x < 11; ++x)
        for (uint32_t smp = 0; smp < 4; ++smp) {
          const uint8_t* d = dst.at(x, y, 0, l, smp);
          if (inside(x, 5, 6) && inside(y, 3, 3)) {
            ASSERT_EQ(std::memcmp(d, src.at(x - 3, y - 2, 0, l + 1, smp), 4), 0) << x << "," << y << " l" << l;
          } else {
            ASSERT_EQ(std::memcmp(d, &before[d - dst.mem.data()], 4), 0) << x << "," << y;
          }
        }
  // Padding between rows is never written.
  for (uint32_t y = 0; y < 6; ++y) {
    const uint8_t* pad = dst.at(0, y) + 11 * 4 * 4;
    for (int i = 0; i < 24; ++i) ASSERT_EQ(pad[i], 0xCD);
  }
}

TEST(Copy, TightBufferLikeRows) {
  // A buffer-shaped surface (row pitch = row bytes) to and from an image.
  std::mt19937 rng(5);
  TestImage img(fmt::R16G16B16A16_UINT, 5, 4, 1, 2);
  img.randomize(rng);
  std::vector<uint8_t> buf(5 * 4 * 8 * 2, 0xEE);
  Surface b;
  b.base = buf.data();
  b.format = fmt::R16G16B16A16_UINT;
  b.width = 5; b.height = 4; b.layers = 2;
  b.row_pitch = 5 * 8;
  b.slice_pitch = b.layer_pitch = 5 * 4 * 8;
  copy_texels(img.s, {0, 0, 0}, 0, b, {0, 0, 0}, 0, {5, 4, 1}, 2);
  for (uint32_t l = 0; l < 2; ++l)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 5; ++x)
        ASSERT_EQ(std::memcmp(&buf[l * 160 + y * 40 + x * 8], img.at(x, y, 0, l), 8), 0);
  std::vector<uint8_t> buf2(buf.size() + 16, 0x11);  // tight on both sides: slice-sized moves
  Surface b2 = b;
  b2.base = buf2.data();
  copy_texels(b, {0, 0, 0}, 0, b2, {0, 0, 0}, 0, {5, 4, 1}, 2);
  EXPECT_EQ(std::memcmp(buf.data(), buf2.data(), buf.size()), 0);
  EXPECT_EQ(buf2[buf.size()], 0x11);
  TestImage back(fmt::R16G16B16A16_UINT, 5, 4, 1, 2);
  copy_texels(b, {0, 0, 0}, 0, back.s, {0, 0, 0}, 0, {5, 4, 1}, 2);
  for (uint32_t l = 0; l < 2; ++l)
    for (uint32_t y = 0; y < 4; ++y) ASSERT_EQ(std::memcmp(back.at(0, y, 0, l), img.at(0, y, 0, l), 40), 0);
}

TEST(Copy, ThreeDimensionalZRange) {
  std::mt19937 rng(2);
  TestImage src(fmt::R16_SFLOAT, 4, 4, 5), dst(fmt::R16_UNORM, 4, 4, 6);
  src.randomize(rng);
  copy_texels(src.s, {0, 0, 1}, 0, dst.s, {1, 0, 2}, 0, {3, 4, 3}, 1);
  for (uint32_t z = 0; z < 6; ++z)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 4; ++x) {
        const uint8_t* d = dst.at(x, y, z);
        if (x >= 1 && z >= 2 && z < 5) {
          EXPECT_EQ(std::memcmp(d, src.at(x - 1, y, z - 1), 2), 0);
        } else {
          EXPECT_EQ(d[0], 0xCD);
          EXPECT_EQ(d[1], 0xCD);
        }
      }
}

TEST(Copy, CompressedToUncompressedBlocks) {
  // BC1 (8-byte 4x4 blocks) to R32G32_UINT (8-byte texels): the extent is in
  // source texels, and a 6x6 image ends in partial blocks.
  std::mt19937 rng(3);
  TestImage src(fmt::BC1_RGBA_UNORM_BLOCK, 6, 6), dst(fmt::R32G32_UINT, 4, 4);
  src.randomize(rng);
  copy_texels(src.s, {0, 0, 0}, 0, dst.s, {1, 2, 0}, 0, {6, 6, 1}, 1);
  for (uint32_t by = 0; by < 2; ++by)
    for (uint32_t bx = 0; bx < 2; ++bx)
      EXPECT_EQ(std::memcmp(dst.at(1 + bx, 2 + by), src.at(bx * 4, by * 4), 8), 0);
  EXPECT_EQ(*dst.at(0, 2), 0xCD);
  EXPECT_EQ(*dst.at(3, 1), 0xCD);
  // And back into a compressed image at a block offset.
  TestImage back(fmt::BC1_RGBA_UNORM_BLOCK, 12, 8);
  copy_texels(dst.s, {1, 2, 0}, 0, back.s, {4, 4, 0}, 0, {2, 2, 1}, 1);
  EXPECT_EQ(std::memcmp(back.at(4, 4), src.at(0, 0), 8), 0);
  EXPECT_EQ(std::memcmp(back.at(8, 4), src.at(4, 0), 8), 0);
  EXPECT_EQ(*back.at(0, 4), 0xCD);
  EXPECT_EQ(*back.at(4, 0), 0xCD);
}

TEST(Fill, BoxOfEverySample) {
  TestImage img(fmt::R16G16_UINT, 7, 5, 1, 3, 2);
  const uint8_t value[4] = {1, 2, 3, 4};
  fill_texels(img.s, {2, 1, 0}, {4, 3, 1}, 1, 2, value);
  for (uint32_t l = 0; l < 3; ++l)
    for (uint32_t y = 0; y < 5; ++y)
      for (uint32_t x = 0; x < 7; ++x)
        for (uint32_t smp = 0; smp < 2; ++smp) {
          const uint8_t* p = img.at(x, y, 0, l, smp);
          const bool in = l >= 1 && inside(x, 2, 4) && inside(y, 1, 3);
          for (int i = 0; i < 4; ++i) ASSERT_EQ(p[i], in ? value[i] : 0xCD) << x << "," << y << " l" << l;
        }
}

TEST(Fill, EmptyWritesNothing) {
  TestImage img(fmt::R8_UINT, 4, 4);
  const uint8_t v = 1;
  fill_texels(img.s, {0, 0, 0}, {4, 4, 1}, 0, 0, &v);
  fill_texels(img.s, {0, 0, 0}, {0, 4, 1}, 0, 1, &v);
  for (uint8_t b : img.mem) ASSERT_EQ(b, 0xCD);
}

TEST(Fill, ThreeDAndThreeByteBlocks) {
  TestImage img(fmt::R8G8B8_UNORM, 3, 3, 4);
  const uint8_t v[3] = {9, 8, 7};
  fill_texels(img.s, {0, 1, 1}, {3, 2, 2}, 0, 1, v);
  for (uint32_t z = 0; z < 4; ++z)
    for (uint32_t y = 0; y < 3; ++y)
      for (uint32_t x = 0; x < 3; ++x) {
        const bool in = y >= 1 && z >= 1 && z < 3;
        EXPECT_EQ(img.at(x, y, z)[0], in ? 9 : 0xCD);
        EXPECT_EQ(img.at(x, y, z)[2], in ? 7 : 0xCD);
      }
}

TEST(Resolve, AveragesFloatFormats) {
  std::mt19937 rng(4);
  TestImage src(fmt::R8G8B8A8_UNORM, 5, 4, 1, 2, 4), dst(fmt::R8G8B8A8_UNORM, 6, 5, 1, 2);
  src.randomize(rng);
  resolve(src.s, {1, 0, 0}, 1, dst.s, {0, 1, 0}, 0, {4, 4, 1}, 1);
  for (uint32_t y = 0; y < 5; ++y)
    for (uint32_t x = 0; x < 6; ++x) {
      const uint8_t* d = dst.at(x, y);
      if (x < 4 && y >= 1) {
        for (int c = 0; c < 4; ++c) {
          double sum = 0;
          for (int smp = 0; smp < 4; ++smp) sum += src.at(x + 1, y - 1, 0, 1, smp)[c];
          EXPECT_LE(std::fabs(d[c] - sum / 4.0), 0.5 + 1e-3) << x << "," << y;
        }
      } else {
        EXPECT_EQ(d[0], 0xCD);
      }
    }
}

TEST(Resolve, SrgbAveragesInLinear) {
  TestImage src(fmt::R8G8B8A8_SRGB, 1, 1, 1, 1, 2), dst(fmt::R8G8B8A8_SRGB, 1, 1);
  std::memcpy(src.at(0, 0, 0, 0, 0), "\x00\x00\x00\x00", 4);
  std::memcpy(src.at(0, 0, 0, 0, 1), "\xff\xff\xff\xff", 4);
  resolve(src.s, {}, 0, dst.s, {}, 0, {1, 1, 1}, 1);
  // Linear average 0.5 -> sRGB 255 * (1.055 * 0.5^(1/2.4) - 0.055) = 187.5... -> 188; alpha 127.5 -> 128.
  EXPECT_EQ(dst.at(0, 0)[0], 188);
  EXPECT_EQ(dst.at(0, 0)[3], 128);
}

TEST(Resolve, FloatAndIntegerFormats) {
  TestImage fsrc(fmt::R32_SFLOAT, 2, 1, 1, 1, 4), fdst(fmt::R32_SFLOAT, 2, 1);
  const float vals[8] = {1, 2, 3, 4, -1, 0.5f, 0.25f, 8};
  for (int x = 0; x < 2; ++x)
    for (int s = 0; s < 4; ++s) std::memcpy(fsrc.at(x, 0, 0, 0, s), &vals[x * 4 + s], 4);
  resolve(fsrc.s, {}, 0, fdst.s, {}, 0, {2, 1, 1}, 1);
  float out[2];
  std::memcpy(&out[0], fdst.at(0, 0), 4);
  std::memcpy(&out[1], fdst.at(1, 0), 4);
  EXPECT_EQ(out[0], 2.5f);
  EXPECT_EQ(out[1], 1.9375f);
  TestImage isrc(fmt::R8G8_UINT, 1, 1, 1, 1, 4), idst(fmt::R8G8_UINT, 1, 1);
  const uint8_t iv[8] = {10, 20, 30, 40, 50, 60, 70, 80};
  for (int s = 0; s < 4; ++s) std::memcpy(isrc.at(0, 0, 0, 0, s), &iv[s * 2], 2);
  resolve(isrc.s, {}, 0, idst.s, {}, 0, {1, 1, 1}, 1);
  EXPECT_EQ(idst.at(0, 0)[0], 10);  // sample 0
  EXPECT_EQ(idst.at(0, 0)[1], 20);
}

// The 8-bit RGBA/BGRA path (UNORM and sRGB into the same format) against the
// per-texel conversion it replaces: decode every sample, sum in sample order,
// scale by 1/n, encode. Bytes compared exactly, for 2, 4 and 8 samples, with
// the extremes 0 and 255 mixed in.
TEST(Resolve, Rgba8PathMatchesPerTexelConversion) {
  std::mt19937 rng(9);
  for (FormatId id : {fmt::R8G8B8A8_UNORM, fmt::B8G8R8A8_UNORM, fmt::R8G8B8A8_SRGB, fmt::B8G8R8A8_SRGB})
    for (uint32_t n : {2u, 4u, 8u}) {
      TestImage src(id, 7, 3, 1, 1, n), dst(id, 7, 3);
      src.randomize(rng);
      for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t smp = 0; smp < n; ++smp)
          if ((y + smp) % 3 == 0) std::memset(src.at(1, y, 0, 0, smp), y == 0 ? 0 : 255, 4);
      resolve(src.s, {}, 0, dst.s, {}, 0, {7, 3, 1}, 1);
      for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 7; ++x) {
          TexelValue sum{}, t;
          for (uint32_t smp = 0; smp < n; ++smp) {
            decode_texel(*src.f, src.at(x, y, 0, 0, smp), &t);
            for (int c = 0; c < 4; ++c) sum.f[c] += t.f[c];
          }
          for (int c = 0; c < 4; ++c) sum.f[c] *= 1.0f / float(n);
          uint8_t want[4];
          encode_texel(*dst.f, sum, want);
          EXPECT_EQ(std::memcmp(dst.at(x, y), want, 4), 0) << int(id) << " n=" << n << " at " << x << "," << y;
        }
    }
}
