// The sampler's 4-lane path (raster/sampler_quad.h) against its generic
// per-lane path (sample_lane): the same SIMD groups sampled through both must
// give the same bits, over random textures, samplers, LOD sources, offsets,
// derivatives, coordinates (a few out of the 4-lane path's range, which it
// must hand back), address modes, border colours and depth compares. sample_lane itself is checked against an independent
// reference in sampler_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

constexpr uint32_t kW = mosaic::abi::kMaxSimdWidth;

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// A mip chain (sizes halving from w x h) of `layers` layers, random texels
// (RGBA32F: finite values in [-2, 2], so that no NaN payloads are involved).
struct Texture {
  std::vector<std::unique_ptr<TestImage>> levels;
  SampledImage img;
  Texture(FormatId fmt, ViewType vt, uint32_t w, uint32_t h, uint32_t layers, uint32_t nlevels, std::mt19937& rng) {
    img.format = format_info(fmt);
    img.depth = img.format->has_depth;
    img.view_type = vt;
    img.levels = nlevels;
    img.layers = layers;
    std::uniform_real_distribution<float> val(-2.0f, 2.0f);
    for (uint32_t l = 0; l < nlevels; ++l) {
      const uint32_t lw = std::max(w >> l, 1u), lh = std::max(h >> l, 1u);
      levels.push_back(std::make_unique<TestImage>(fmt, lw, lh, 1, layers));
      TestImage& t = *levels.back();
      t.randomize(rng);
      if (fmt == fmt::R32G32B32A32_SFLOAT)
        for (uint32_t a = 0; a < layers; ++a)
          for (uint32_t y = 0; y < lh; ++y)
            for (uint32_t x = 0; x < lw; ++x) {
              const float v[4] = {val(rng), val(rng), val(rng), val(rng)};
              std::memcpy(t.at(x, y, 0, a), v, 16);
            }
      img.level[l] = t.s;
    }
  }
};

struct Group {
  uint32_t c[4][kW] = {}, lod[kW] = {}, gx[3][kW] = {}, gy[3][kW] = {}, off[3][kW] = {}, dref[kW] = {};
  uint32_t res[4][kW] = {};
  mosaic::abi::ImageOperands op;
  Group() {
    op.lane_count = kW;
    for (int k = 0; k < 4; ++k) {
      op.coord[k] = c[k];
      op.result[k] = res[k];
    }
    for (int k = 0; k < 3; ++k) {
      op.grad_x[k] = gx[k];
      op.grad_y[k] = gy[k];
      op.offset[k] = off[k];
    }
    op.lod = lod;
    op.dref = dref;
  }
};

const FormatId kFormats[] = {fmt::R8G8B8A8_UNORM, fmt::B8G8R8A8_UNORM, fmt::R8G8B8A8_SRGB, fmt::B8G8R8A8_SRGB,
                             fmt::R32G32B32A32_SFLOAT, fmt::BC1_RGB_UNORM_BLOCK, fmt::BC1_RGBA_SRGB_BLOCK,
                             fmt::BC2_UNORM_BLOCK, fmt::BC3_SRGB_BLOCK, fmt::BC4_SNORM_BLOCK, fmt::BC5_UNORM_BLOCK,
                             fmt::BC7_UNORM_BLOCK, fmt::BC7_SRGB_BLOCK, fmt::D16_UNORM, fmt::X8_D24_UNORM_PACK32,
                             fmt::D32_SFLOAT};
constexpr uint32_t kFormatCount = sizeof kFormats / sizeof kFormats[0];
const AddressMode kModes[] = {AddressMode::kRepeat, AddressMode::kMirroredRepeat, AddressMode::kClampToEdge,
                              AddressMode::kClampToBorder, AddressMode::kMirrorClampToEdge};

// Samples `cases` random SIMD groups through both paths; returns the lanes
// the 4-lane path took and the lanes sampled in all.
void compare_paths(uint32_t seed, uint32_t cases, uint64_t& quad_lanes, uint64_t& all_lanes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  auto pick = [&](uint32_t n) { return uint32_t(rng() % n); };
  for (uint32_t t = 0; t < cases; ++t) {
    const FormatId f = kFormats[pick(kFormatCount)];
    const bool array = pick(3) == 0;
    // Power-of-two and other sizes (REPEAT by mask or by division).
    const uint32_t w = pick(2) ? 1u << (1 + pick(7)) : 1 + pick(90), h = pick(2) ? 1u << pick(7) : 1 + pick(70);
    uint32_t max_levels = 1;
    while ((std::max(w, h) >> max_levels) > 0) ++max_levels;
    const uint32_t layers = array ? 1 + pick(4) : 1;
    Texture tex(f, array ? ViewType::k2DArray : ViewType::k2D, w, h, layers, 1 + pick(max_levels), rng);
    if (pick(4) == 0)
      for (int k = 0; k < 4; ++k) tex.img.swizzle[k] = Swizzle(pick(7));
    SamplerState s;
    s.mag_filter = FilterMode(pick(2));
    s.min_filter = FilterMode(pick(2));
    s.mipmap_mode = MipmapMode(pick(2));
    for (int k = 0; k < 3; ++k) s.address[k] = kModes[pick(2) ? pick(3) : pick(5)];
    s.border = BorderColor(pick(8));
    for (int k = 0; k < 4; ++k) s.custom_border[k] = pick(8) == 0 ? uint32_t(rng()) : bits(u01(rng) * 4.0f - 2.0f);
    s.compare_op = DepthCompareOp(pick(8));
    s.lod_bias = pick(3) == 0 ? u01(rng) * 4.0f - 2.0f : 0.0f;
    s.min_lod = pick(4) == 0 ? u01(rng) * 2.0f : 0.0f;
    s.max_lod = pick(4) == 0 ? s.min_lod + u01(rng) * 4.0f : 1000.0f;
    s.max_anisotropy = pick(3) == 0 ? 1.0f + u01(rng) * 15.0f : 1.0f;
    ASSERT_TRUE(quad_path_accepts(tex.img, s, mosaic::abi::kImageImplicitLod)) << "case " << t;

    Group g;
    const uint32_t source = pick(4);  // implicit, implicit + bias, explicit LOD, gradients
    g.op.flags = source == 0 ? mosaic::abi::kImageImplicitLod
                 : source == 1 ? mosaic::abi::kImageImplicitLod | mosaic::abi::kImageBias
                 : source == 2 ? mosaic::abi::kImageLod : mosaic::abi::kImageGrad;
    if (pick(4) == 0) g.op.flags |= mosaic::abi::kImageOffset;
    // Depth compare: mostly on depth views; references around [0, 1] and
    // sometimes exactly texel (0, 0)'s depth (so EQUAL and the bounds matter).
    if (pick(tex.img.depth ? 2 : 8) == 0) g.op.flags |= mosaic::abi::kImageDref;
    const float equal_ref = tex.img.depth ? decode_depth(f, tex.levels[0]->at(0, 0)) : 0.0f;
    g.op.mask = pick(3) == 0 ? uint32_t(rng()) & 0xffffu : 0xffffu;
    const bool per_lane_lod = pick(3) == 0;  // explicit LOD or bias differing inside a quad
    for (uint32_t q = 0; q < kW / 4; ++q) {
      // A quad: a base coordinate (sometimes far outside [0, 1]) and derivatives
      // from a fraction of a texel to many texels per pixel.
      const float range = pick(4) == 0 ? 40.0f : 1.5f;
      const float s0 = (u01(rng) * 2.0f - 1.0f) * range, t0 = (u01(rng) * 2.0f - 1.0f) * range;
      const float scale = std::exp2(u01(rng) * 12.0f - 6.0f) / float(std::max(w, h));
      const float dsx = (u01(rng) - 0.5f) * scale, dtx = (u01(rng) - 0.5f) * scale;
      const float dsy = (u01(rng) - 0.5f) * scale * (pick(2) ? 8.0f : 1.0f), dty = (u01(rng) - 0.5f) * scale;
      const float lod = u01(rng) * float(max_levels + 1) - 1.0f;
      for (uint32_t i = 0; i < 4; ++i) {
        const uint32_t l = q * 4 + i;
        const float x = float(i & 1), y = float(i >> 1);
        g.c[0][l] = bits(s0 + x * dsx + y * dsy);
        g.c[1][l] = bits(t0 + x * dtx + y * dty);
        g.c[2][l] = bits(u01(rng) * float(layers + 1) - 0.5f);  // layer, clamped
        g.lod[l] = bits(per_lane_lod ? u01(rng) * 6.0f - 2.0f : lod);
        const float gs = pick(8) == 0 ? 0.5f : 1.0f;  // gradients: sometimes differing per lane
        g.gx[0][l] = bits(dsx * gs);
        g.gx[1][l] = bits(dtx);
        g.gy[0][l] = bits(dsy);
        g.gy[1][l] = bits(dty * gs);
        for (int k = 0; k < 2; ++k) g.off[k][l] = uint32_t(int32_t(pick(16)) - 8);
        g.dref[l] = bits(pick(4) == 0 ? equal_ref : u01(rng) * 1.4f - 0.2f);
      }
      if (pick(16) == 0) g.c[0][q * 4 + pick(4)] = bits(pick(2) ? 3.0e9f : NAN);  // the 4-lane path declines
    }
    const uint32_t quads = sample_group(tex.img, s, g.op, true);
    uint32_t fast[4][kW];
    std::memcpy(fast, g.res, sizeof fast);
    std::memset(g.res, 0xEE, sizeof g.res);
    EXPECT_EQ(sample_group(tex.img, s, g.op, false), 0u);
    for (uint32_t l = 0; l < kW; ++l) {
      if (!((g.op.mask >> l) & 1u)) continue;
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(fast[k][l], g.res[k][l]) << "case " << t << " lane " << l << " component " << k << " format "
                                           << f << " flags " << g.op.flags << " filters " << int(s.mag_filter)
                                           << int(s.min_filter) << int(s.mipmap_mode) << " aniso "
                                           << s.max_anisotropy << " address " << int(s.address[0])
                                           << int(s.address[1]) << " border " << int(s.border) << " compare "
                                           << int(s.compare_op);
    }
    quad_lanes += quads;
    all_lanes += uint32_t(__builtin_popcount(g.op.mask));
  }
}

}  // namespace

TEST(SamplerQuadPath, BitIdenticalToPerLanePath) {
  uint64_t quad_lanes = 0, all_lanes = 0;
  compare_paths(1, 3000, quad_lanes, all_lanes);
  // The comparison means something only if the 4-lane path did most of the work.
  EXPECT_GT(quad_lanes, all_lanes / 2);
  EXPECT_LT(quad_lanes, all_lanes);  // and declined some blocks (out of range, mixed LODs)
  std::printf("4-lane path: %llu of %llu lanes\n", (unsigned long long)quad_lanes, (unsigned long long)all_lanes);
}

// The bilinear footprint's one 8-byte load per lane and row (4-byte texel
// formats, the two columns adjacent) and its fallback in the same SIMD groups:
// coordinates on and next to the edges, where the columns wrap (REPEAT),
// mirror or clamp, so quads mix both; partial masks; depth compare on the
// depth formats.
TEST(SamplerQuadPath, AdjacentColumnsMatchPerLanePath) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const FormatId formats[] = {fmt::R8G8B8A8_UNORM, fmt::B8G8R8A8_UNORM, fmt::R8G8B8A8_SRGB, fmt::B8G8R8A8_SRGB,
                              fmt::X8_D24_UNORM_PACK32, fmt::D32_SFLOAT};
  uint32_t quads = 0, lanes = 0;
  for (uint32_t t = 0; t < 600; ++t) {
    const FormatId f = formats[t % 6];
    const uint32_t w = 1 + rng() % 19, h = 1 + rng() % 9;
    Texture tex(f, t % 3 == 0 ? ViewType::k2DArray : ViewType::k2D, w, h, 2, 1, rng);
    SamplerState s;
    s.mag_filter = s.min_filter = FilterMode::kLinear;
    for (int k = 0; k < 2; ++k) s.address[k] = kModes[rng() % 3];  // REPEAT, MIRRORED_REPEAT, CLAMP_TO_EDGE
    s.compare_op = DepthCompareOp(rng() % 8);
    Group g;
    g.op.flags = mosaic::abi::kImageLod | (tex.img.depth && rng() % 2 ? mosaic::abi::kImageDref : 0u);
    g.op.mask = t % 4 == 0 ? uint32_t(rng()) & 0xffffu : 0xffffu;
    for (uint32_t l = 0; l < kW; ++l) {
      // s around the edges (0, 1) and inside, in texel steps with a random fraction.
      const float edge = float(rng() % 3) * 0.5f;  // 0, 0.5, 1
      g.c[0][l] = bits(edge + (float(int32_t(rng() % 5) - 2) + u01(rng)) / float(w));
      g.c[1][l] = bits(u01(rng) * 1.2f - 0.1f);
      g.c[2][l] = bits(float(rng() % 2));
      g.dref[l] = bits(u01(rng));
    }
    quads += sample_group(tex.img, s, g.op, true);
    uint32_t fast[4][kW];
    std::memcpy(fast, g.res, sizeof fast);
    std::memset(g.res, 0xEE, sizeof g.res);
    sample_group(tex.img, s, g.op, false);
    for (uint32_t l = 0; l < kW; ++l) {
      if (!((g.op.mask >> l) & 1u)) continue;
      ++lanes;
      for (int k = 0; k < 4; ++k)
        ASSERT_EQ(fast[k][l], g.res[k][l]) << "case " << t << " lane " << l << " component " << k << " format " << f
                                           << " address " << int(s.address[0]) << int(s.address[1]) << " size " << w
                                           << "x" << h;
    }
  }
  EXPECT_EQ(quads, lanes);  // every lane through the 4-lane path (adjacent or not)
}

// The BC block cache outlives a call (one per thread): after the image's
// blocks are rewritten in place, at the same addresses, the next call must
// decode the new bytes, not answer from the cache.
TEST(SamplerQuadPath, BlockCacheSeesRewrittenBlocks) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (FormatId f : {fmt::BC1_RGB_UNORM_BLOCK, fmt::BC3_UNORM_BLOCK, fmt::BC7_UNORM_BLOCK}) {
    Texture tex(f, ViewType::k2D, 8, 8, 1, 1, rng);
    SamplerState s;
    Group g;
    g.op.flags = mosaic::abi::kImageLod;
    g.op.mask = 0xffffu;
    for (uint32_t l = 0; l < kW; ++l) {
      g.c[0][l] = bits(u01(rng));
      g.c[1][l] = bits(u01(rng));
    }
    for (int round = 0; round < 3; ++round) {
      if (round > 0) tex.levels[0]->randomize(rng);  // new bytes, same addresses
      EXPECT_EQ(sample_group(tex.img, s, g.op, true), kW);
      uint32_t fast[4][kW];
      std::memcpy(fast, g.res, sizeof fast);
      sample_group(tex.img, s, g.op, false);
      for (uint32_t l = 0; l < kW; ++l)
        for (int k = 0; k < 4; ++k)
          ASSERT_EQ(fast[k][l], g.res[k][l]) << "format " << f << " round " << round << " lane " << l;
    }
  }
}

TEST(SamplerQuadPath, TakesOnlyItsCases) {
  std::mt19937 rng(2);
  Texture rgba(fmt::R8G8B8A8_UNORM, ViewType::k2D, 16, 16, 1, 1, rng);
  SamplerState s;
  EXPECT_TRUE(quad_path_accepts(rgba.img, s, mosaic::abi::kImageImplicitLod));
  // Every address mode and border colour, and the depth compare (which the
  // per-lane path applies to any format).
  EXPECT_TRUE(quad_path_accepts(rgba.img, s, mosaic::abi::kImageImplicitLod | mosaic::abi::kImageDref));
  SamplerState border = s;
  border.address[1] = AddressMode::kClampToBorder;
  border.border = BorderColor::kFloatCustom;
  EXPECT_TRUE(quad_path_accepts(rgba.img, border, mosaic::abi::kImageImplicitLod));
  SamplerState mirror_clamp = s;
  mirror_clamp.address[0] = AddressMode::kMirrorClampToEdge;
  EXPECT_TRUE(quad_path_accepts(rgba.img, mirror_clamp, mosaic::abi::kImageImplicitLod));
  for (FormatId f : kFormats) {
    Texture t(f, ViewType::k2DArray, 8, 8, 2, 1, rng);
    EXPECT_TRUE(quad_path_accepts(t.img, s, mosaic::abi::kImageLod)) << f;
  }
  // BC6H decodes texel by texel (no block-wide work to share): per lane.
  Texture bc6(fmt::BC6H_UFLOAT_BLOCK, ViewType::k2D, 16, 16, 1, 1, rng);
  EXPECT_FALSE(quad_path_accepts(bc6.img, s, mosaic::abi::kImageImplicitLod));
  // A depth format only as a depth view.
  Texture d16(fmt::D16_UNORM, ViewType::k2D, 16, 16, 1, 1, rng);
  d16.img.depth = false;
  EXPECT_FALSE(quad_path_accepts(d16.img, s, mosaic::abi::kImageImplicitLod));
  Texture integer(fmt::R8G8B8A8_UINT, ViewType::k2D, 16, 16, 1, 1, rng);
  EXPECT_FALSE(quad_path_accepts(integer.img, s, mosaic::abi::kImageImplicitLod));
  SamplerState unnormalized = s;
  unnormalized.unnormalized = true;
  EXPECT_FALSE(quad_path_accepts(rgba.img, unnormalized, mosaic::abi::kImageImplicitLod));
  Texture half(fmt::R16G16B16A16_SFLOAT, ViewType::k2D, 16, 16, 1, 1, rng);
  EXPECT_FALSE(quad_path_accepts(half.img, s, mosaic::abi::kImageImplicitLod));
  Texture cube(fmt::R8G8B8A8_UNORM, ViewType::kCube, 16, 16, 6, 1, rng);
  EXPECT_FALSE(quad_path_accepts(cube.img, s, mosaic::abi::kImageImplicitLod));
}

// The whole-block decode the 4-lane path caches gives, texel for texel, the
// bits of decode_bc_texel (which bc_decode_test.cpp and bc_bptc_test.cpp
// check against independent reference decoders), for every BC format.
TEST(SamplerQuadPath, BlockDecodeMatchesTexelDecode) {
  std::mt19937 rng(3);
  for (FormatId id = fmt::BC1_RGB_UNORM_BLOCK; id <= fmt::BC7_SRGB_BLOCK; ++id) {
    const FormatInfo& f = *format_info(id);
    for (int n = 0; n < 400; ++n) {
      uint8_t block[16];
      for (uint8_t& b : block) b = uint8_t(rng());
      // BC7: every mode as often (a random first byte is mostly mode 0).
      if (id >= fmt::BC7_UNORM_BLOCK) block[0] = uint8_t((block[0] & ~((2u << (n % 8)) - 1u)) | (1u << (n % 8)));
      TexelValue whole[16];
      ASSERT_TRUE(decode_bc_block(f, block, whole));
      for (uint32_t t = 0; t < 16; ++t) {
        TexelValue one;
        ASSERT_TRUE(decode_bc_texel(f, block, t % 4, t / 4, &one));
        for (int k = 0; k < 4; ++k) ASSERT_EQ(whole[t].u[k], one.u[k]) << "format " << id << " texel " << t;
      }
    }
  }
}
