// The JIT's inline sampler (compiler/jit/jit_codegen_sample.cpp) against
// raster's sampler: every lane's result equals raster::sample_lane's for the
// same request, bit for bit, over the formats, filters, address modes and
// sizes it takes and some it does not; with the JIT, the callback is never
// called for the views and samplers it takes (unless a coordinate is out of
// its range), always for the others.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>

#include "harness.h"
#include "raster/format_ids.h"
#include "raster/sampler.h"

namespace mosaic::test {
namespace {

uint32_t g_sample_calls = 0;
void counting_sample(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  ++g_sample_calls;
  raster::image_callbacks().sample(d, op);
}

bool jit_backend() {
  const char* b = std::getenv("MOSAIC_BACKEND");
  return !(b && std::strcmp(b, "interp") == 0);
}

// Dispatches `shader` over `groups` workgroups with set 0 binding i =
// descriptors[i], raster's callbacks behind it and sample calls counted in
// g_sample_calls.
Status dispatch_counted(const char* shader, const Config& cfg, std::vector<abi::Descriptor>& descriptors,
                        uint32_t groups) {
  std::vector<abi::DescriptorBinding> bindings;
  for (abi::Descriptor& d : descriptors) bindings.push_back({&d, 1});
  abi::DescriptorSet set{bindings.data(), uint32_t(bindings.size())};
  abi::ImageCallbacks callbacks = raster::image_callbacks();
  callbacks.sample = counting_sample;
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.images = &callbacks;
  std::unique_ptr<Shader> sh;
  Status st = compile_named(shader, cfg, sh);
  if (!st) return st;
  g_sample_calls = 0;
  const uint32_t g[3] = {groups, 1, 1};
  return dispatch(*sh, res, g);
}

struct Case {
  raster::FormatId format;
  raster::FilterMode filter;
  raster::AddressMode address[2];
  uint32_t width, height;
  bool inline_expected;  // whether the view and sampler are ones the inline sampler takes
};

constexpr uint32_t kGroups = 4, kLanes = 64 * kGroups;

// Coordinates around and outside [0, 1]: texel centres and edges, random
// values; `wild` puts a huge, an infinite or a NaN coordinate into some groups.
std::vector<float> coordinates(uint32_t w, uint32_t h, uint32_t seed, bool wild) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> any(-3.0f, 3.0f);
  std::vector<float> c(2 * kLanes);
  for (uint32_t i = 0; i < kLanes; ++i) {
    for (uint32_t k = 0; k < 2; ++k) {
      const float size = float(k == 0 ? w : h);
      switch (rng() % 4) {
        case 0: c[2 * i + k] = (float(int(rng() % 40) - 10) + 0.5f) / size; break;  // centres
        case 1: c[2 * i + k] = float(int(rng() % 40) - 10) / size; break;            // edges
        default: c[2 * i + k] = any(rng); break;
      }
    }
  }
  if (wild) {
    c[2 * 3] = 3.0e9f;
    c[2 * 70 + 1] = INFINITY;
    c[2 * 140] = NAN;
  }
  return c;
}

void run_case(const Case& cs, const Config& cfg, bool wild) {
  SCOPED_TRACE(testing::Message() << "format " << cs.format << " filter " << int(cs.filter) << " address "
                                  << int(cs.address[0]) << "," << int(cs.address[1]) << " size " << cs.width << "x"
                                  << cs.height << (wild ? " wild" : ""));
  std::mt19937 rng(cs.width * 131 + cs.height + uint32_t(cs.format));
  const uint32_t pitch = cs.width * 4 + 12;  // rows padded: the pitch is not width * 4
  std::vector<uint8_t> texels(size_t(pitch) * cs.height);
  for (uint8_t& t : texels) t = uint8_t(rng());
  raster::SampledImage img;
  img.format = raster::format_info(cs.format);
  img.view_type = raster::ViewType::k2D;
  raster::Surface& s = img.level[0];
  s.base = texels.data();
  s.format = cs.format;
  s.width = cs.width;
  s.height = cs.height;
  s.row_pitch = pitch;
  s.slice_pitch = s.layer_pitch = s.row_pitch * cs.height;
  img.inline_image = raster::inline_image(img);
  raster::SamplerState smp;
  smp.mag_filter = smp.min_filter = cs.filter;
  smp.address[0] = cs.address[0];
  smp.address[1] = cs.address[1];
  smp.inline_sampler = raster::inline_sampler(smp);
  // REPEAT of a size that is no power of two: the structs allow it, the generated code declines it.
  const bool npot_repeat = (cs.address[0] == raster::AddressMode::kRepeat && (cs.width & (cs.width - 1))) ||
                           (cs.address[1] == raster::AddressMode::kRepeat && (cs.height & (cs.height - 1)));
  const bool structs = img.inline_image.texels != abi::InlineTexels::kNone &&
                       smp.inline_sampler.filter != abi::InlineFilter::kNone;
  ASSERT_EQ(structs, cs.inline_expected || npot_repeat);

  std::vector<float> coord = coordinates(cs.width, cs.height, cs.width ^ (cs.height << 8), wild);
  std::vector<float> out(2 * kLanes * 4, -7.0f);
  std::vector<abi::Descriptor> d(5);
  d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
  d[1].buffer = {reinterpret_cast<uint8_t*>(coord.data()), coord.size() * 4};
  d[2].image = {&img, &smp};
  d[3].image = {&img, nullptr};
  d[4].image = {nullptr, &smp};
  ASSERT_OK(dispatch_counted("inline_sample", cfg, d, kGroups));

  uint32_t mismatches = 0;
  for (uint32_t i = 0; i < 2 * kLanes; ++i) {
    const bool second = i >= kLanes;
    const uint32_t lane = i % kLanes;
    uint32_t expect[4] = {0xc0e00000u, 0xc0e00000u, 0xc0e00000u, 0xc0e00000u};  // -7.0f: not written
    if (!second || (lane & 1u)) {
      raster::SampleRequest r;
      r.coord[0] = coord[2 * lane + (second ? 1 : 0)];
      r.coord[1] = coord[2 * lane + (second ? 0 : 1)];
      r.lod = raster::compute_lambda(smp, second ? 2.5f : 0.0f, 0.0f);
      raster::sample_lane(img, smp, r, expect);
    }
    for (uint32_t k = 0; k < 4; ++k) {
      uint32_t got;
      std::memcpy(&got, &out[i * 4 + k], 4);
      if (got != expect[k] && mismatches++ < 8)
        ADD_FAILURE() << "invocation " << lane << (second ? " (separate sampler)" : "") << " component " << k
                      << ": " << f32(got) << " expected " << f32(expect[k]) << " at (" << coord[2 * lane] << ", "
                      << coord[2 * lane + 1] << ")";
    }
  }
  EXPECT_EQ(mismatches, 0u);
  // Two sample instructions per SIMD group.
  const uint32_t group_calls = 2 * kLanes / cfg.width;
  if (!jit_backend() || !cs.inline_expected) {
    EXPECT_EQ(g_sample_calls, group_calls);
  } else if (!wild) {
    EXPECT_EQ(g_sample_calls, 0u);
  } else {
    EXPECT_GT(g_sample_calls, 0u);  // the groups with a wild coordinate
    EXPECT_LT(g_sample_calls, group_calls);
  }
}

using F = raster::FilterMode;
using A = raster::AddressMode;
const Case kCases[] = {
    {raster::fmt::R8G8B8A8_UNORM, F::kLinear, {A::kRepeat, A::kRepeat}, 16, 8, true},
    {raster::fmt::R8G8B8A8_UNORM, F::kNearest, {A::kRepeat, A::kRepeat}, 16, 8, true},
    {raster::fmt::B8G8R8A8_UNORM, F::kLinear, {A::kClampToEdge, A::kRepeat}, 8, 32, true},
    {raster::fmt::B8G8R8A8_UNORM, F::kNearest, {A::kClampToEdge, A::kClampToEdge}, 13, 7, true},
    {raster::fmt::R8G8B8A8_SRGB, F::kLinear, {A::kClampToEdge, A::kClampToEdge}, 13, 7, true},
    {raster::fmt::R8G8B8A8_SRGB, F::kNearest, {A::kRepeat, A::kClampToEdge}, 4, 5, true},
    {raster::fmt::B8G8R8A8_SRGB, F::kLinear, {A::kRepeat, A::kRepeat}, 1, 64, true},
    {raster::fmt::B8G8R8A8_SRGB, F::kNearest, {A::kRepeat, A::kRepeat}, 32, 1, true},
    {raster::fmt::R8G8B8A8_UNORM, F::kLinear, {A::kClampToBorder, A::kRepeat}, 16, 8, true},
    // Not taken: REPEAT of a size that is no power of two, other address
    // modes, other formats.
    {raster::fmt::R8G8B8A8_UNORM, F::kLinear, {A::kRepeat, A::kClampToEdge}, 13, 8, false},
    {raster::fmt::R8G8B8A8_UNORM, F::kLinear, {A::kMirroredRepeat, A::kRepeat}, 16, 8, false},
    {raster::fmt::R8G8B8A8_UNORM, F::kNearest, {A::kMirrorClampToEdge, A::kClampToEdge}, 16, 8, false},
    {raster::fmt::R8G8B8A8_UINT, F::kNearest, {A::kRepeat, A::kRepeat}, 16, 8, false},
};

class InlineSample : public testing::TestWithParam<Config> {};

TEST_P(InlineSample, MatchesRasterSampler) {
  for (const Case& c : kCases) run_case(c, GetParam(), false);
}

TEST_P(InlineSample, OutOfRangeCoordinatesTakeTheCallback) {
  for (const Case& c : kCases) run_case(c, GetParam(), true);
}

// What the ICD's structs say decides it: a second level, a swizzle, a
// multisampled level, anisotropy or different filters each send it back.
TEST(InlineSampleEligibility, DeclinesWhatLodOrLayoutWouldChange) {
  std::vector<uint8_t> texels(16 * 16 * 4);
  raster::SampledImage img;
  img.format = raster::format_info(raster::fmt::R8G8B8A8_UNORM);
  img.level[0].base = texels.data();
  img.level[0].width = img.level[0].height = 16;
  img.level[0].row_pitch = 64;
  EXPECT_EQ(raster::inline_image(img).texels, abi::InlineTexels::kRgba8);
  EXPECT_EQ(raster::inline_image(img).pow2, 3);
  raster::SampledImage two = img;
  two.levels = 2;
  EXPECT_EQ(raster::inline_image(two).texels, abi::InlineTexels::kNone);  // level 1 has no texels
  two.level[1] = img.level[0];
  two.level[1].width = 12;  // no power of two: REPEAT then goes to the callback
  const abi::InlineImage t = raster::inline_image(two);
  EXPECT_EQ(t.texels, abi::InlineTexels::kRgba8);
  EXPECT_EQ(t.levels, 2);
  EXPECT_EQ(t.pow2, 2);
  raster::SampledImage swz = img;
  swz.swizzle[0] = raster::Swizzle::kG;
  EXPECT_EQ(raster::inline_image(swz).texels, abi::InlineTexels::kNone);
  swz.swizzle[0] = raster::Swizzle::kR;  // the identity spelled out
  EXPECT_EQ(raster::inline_image(swz).texels, abi::InlineTexels::kRgba8);
  raster::SampledImage ms = img;
  ms.level[0].samples = 4;
  EXPECT_EQ(raster::inline_image(ms).texels, abi::InlineTexels::kNone);
  raster::SampledImage arr = img;
  arr.view_type = raster::ViewType::k2DArray;
  EXPECT_EQ(raster::inline_image(arr).texels, abi::InlineTexels::kNone);

  raster::SamplerState s;
  s.mag_filter = s.min_filter = raster::FilterMode::kLinear;
  EXPECT_EQ(raster::inline_sampler(s).filter, abi::InlineFilter::kLinear);
  raster::SamplerState aniso = s;
  aniso.max_anisotropy = 4.0f;
  EXPECT_EQ(raster::inline_sampler(aniso).filter, abi::InlineFilter::kNone);
  raster::SamplerState mixed = s;
  mixed.min_filter = raster::FilterMode::kNearest;
  EXPECT_EQ(raster::inline_sampler(mixed).filter, abi::InlineFilter::kNone);
  raster::SamplerState unnorm = s;
  unnorm.unnormalized = true;
  EXPECT_EQ(raster::inline_sampler(unnorm).filter, abi::InlineFilter::kNone);
  raster::SamplerState nan_lod = s;
  nan_lod.min_lod = NAN;
  EXPECT_EQ(raster::inline_sampler(nan_lod).filter, abi::InlineFilter::kNone);
}

// Mipmapped views (LINEAR filtering, either mipmap mode): explicit LOD and
// gradients, against sample_lane with raster's own lambda.
struct MipCase {
  raster::FormatId format;
  raster::MipmapMode mipmap;
  raster::AddressMode address;
  uint32_t width, height, levels;
  float bias, min_lod, max_lod;
};

// Many lanes: lambda's last bits show only where the quantised mip fraction steps.
constexpr uint32_t kMipLanes = 64 * 64;

void run_mip_case(const MipCase& cs, const Config& cfg) {
  SCOPED_TRACE(testing::Message() << "format " << cs.format << " mipmap " << int(cs.mipmap) << " address "
                                  << int(cs.address) << " size " << cs.width << "x" << cs.height << " levels "
                                  << cs.levels << " bias " << cs.bias);
  std::mt19937 rng(cs.width * 7 + cs.levels);
  std::vector<std::vector<uint8_t>> mem(cs.levels);
  raster::SampledImage img;
  img.format = raster::format_info(cs.format);
  img.levels = cs.levels;
  for (uint32_t l = 0; l < cs.levels; ++l) {
    raster::Surface& s = img.level[l];
    s.width = std::max(1u, cs.width >> l);
    s.height = std::max(1u, cs.height >> l);
    s.row_pitch = s.width * 4 + 4 * l;
    s.slice_pitch = s.layer_pitch = s.row_pitch * s.height;
    mem[l].resize(s.row_pitch * s.height);
    for (uint8_t& t : mem[l]) t = uint8_t(rng());
    s.base = mem[l].data();
    s.format = cs.format;
  }
  img.inline_image = raster::inline_image(img);
  ASSERT_EQ(img.inline_image.levels, cs.levels);
  raster::SamplerState smp;
  smp.mag_filter = smp.min_filter = raster::FilterMode::kLinear;
  smp.mipmap_mode = cs.mipmap;
  smp.address[0] = smp.address[1] = cs.address;
  smp.lod_bias = cs.bias;
  smp.min_lod = cs.min_lod;
  smp.max_lod = cs.max_lod;
  smp.inline_sampler = raster::inline_sampler(smp);
  ASSERT_EQ(smp.inline_sampler.filter, abi::InlineFilter::kLinear);

  std::vector<float> req(4 * kMipLanes), grad(4 * kMipLanes);
  std::uniform_real_distribution<float> any(-2.0f, 2.0f), lod(-2.0f, float(cs.levels) + 1.0f);
  for (uint32_t i = 0; i < kMipLanes; ++i) {
    req[4 * i] = any(rng);
    req[4 * i + 1] = any(rng);
    // LODs at level boundaries, at quantisation steps of the mip fraction, random.
    // And far below 0, where a large sampler bias brings them back (its clamp to 16 shows).
    const uint32_t kind = i % 4;
    req[4 * i + 2] = kind == 0   ? float(int(rng() % (cs.levels + 2)) - 1)
                     : kind == 1 ? float(rng() % 1024) / 256.0f
                     : kind == 2 ? lod(rng)
                                 : lod(rng) - 16.0f;
    for (uint32_t k = 0; k < 4; ++k) {
      // Derivatives from a fraction of a texel to many (and 0: a lambda of -inf).
      const float scale = std::ldexp(1.0f, int(rng() % 12) - 8) / float(cs.width);
      grad[4 * i + k] = i % 17 == 0 ? 0.0f : any(rng) * scale;
    }
    // Workgroups 1 and 2: one LOD and one footprint for all their lanes, so
    // every lane of a SIMD group reads the same levels.
    if (i / 64 == 1) req[4 * i + 2] = 1.375f;
    if (i / 64 == 2)
      for (uint32_t k = 0; k < 4; ++k) grad[4 * i + k] = (k == 0 || k == 3 ? 1.7f : 0.3f) / float(cs.width);
  }
  std::vector<float> out(2 * kMipLanes * 4, -7.0f);
  std::vector<abi::Descriptor> d(4);
  d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
  d[1].buffer = {reinterpret_cast<uint8_t*>(req.data()), req.size() * 4};
  d[2].buffer = {reinterpret_cast<uint8_t*>(grad.data()), grad.size() * 4};
  d[3].image = {&img, &smp};
  ASSERT_OK(dispatch_counted("inline_sample_mips", cfg, d, kMipLanes / 64));

  uint32_t mismatches = 0;
  for (uint32_t i = 0; i < 2 * kMipLanes; ++i) {
    const bool gradient = i >= kMipLanes;
    const uint32_t lane = i % kMipLanes;
    uint32_t expect[4] = {0xc0e00000u, 0xc0e00000u, 0xc0e00000u, 0xc0e00000u};  // -7.0f: not written
    if (!gradient || lane % 3 != 1) {
      raster::SampleRequest r;
      r.coord[0] = req[4 * lane];
      r.coord[1] = req[4 * lane + 1];
      float base = req[4 * lane + 2];
      if (gradient) {
        const float dx[3] = {grad[4 * lane], grad[4 * lane + 1], 0.0f};
        const float dy[3] = {grad[4 * lane + 2], grad[4 * lane + 3], 0.0f};
        base = raster::lambda_from_gradients(img, dx, dy);
      }
      r.lod = raster::compute_lambda(smp, base, 0.0f);
      raster::sample_lane(img, smp, r, expect);
    }
    for (uint32_t k = 0; k < 4; ++k) {
      uint32_t got;
      std::memcpy(&got, &out[i * 4 + k], 4);
      if (got != expect[k] && mismatches++ < 8)
        ADD_FAILURE() << "invocation " << lane << (gradient ? " (textureGrad)" : " (textureLod)") << " component "
                      << k << ": " << f32(got) << " expected " << f32(expect[k]) << " lod " << req[4 * lane + 2];
    }
  }
  EXPECT_EQ(mismatches, 0u);
  if (jit_backend()) {
    EXPECT_EQ(g_sample_calls, 0u);
  }
}

const MipCase kMipCases[] = {
    {raster::fmt::R8G8B8A8_UNORM, raster::MipmapMode::kLinear, A::kRepeat, 32, 16, 6, 0.0f, 0.0f, 1000.0f},
    {raster::fmt::R8G8B8A8_UNORM, raster::MipmapMode::kNearest, A::kRepeat, 16, 16, 5, 0.0f, 0.0f, 1000.0f},
    {raster::fmt::B8G8R8A8_SRGB, raster::MipmapMode::kLinear, A::kClampToEdge, 24, 10, 4, 0.75f, 0.5f, 2.25f},
    {raster::fmt::R8G8B8A8_SRGB, raster::MipmapMode::kNearest, A::kClampToEdge, 9, 33, 3, -1.5f, 0.0f, 1000.0f},
    {raster::fmt::B8G8R8A8_UNORM, raster::MipmapMode::kLinear, A::kRepeat, 64, 4, 7, 20.0f, -3.0f, 1000.0f},
};

TEST_P(InlineSample, MipmappedViewsMatchRasterSampler) {
  for (const MipCase& c : kMipCases) run_mip_case(c, GetParam());
}

// Implicit LOD in a fragment stage: each quad's coarse derivatives (lanes
// 4q+1 - 4q, 4q+2 - 4q) give the lambda of its lanes, helper lanes included.
TEST_P(InlineSample, ImplicitLodPerQuadMatchesRasterSampler) {
  const uint32_t W = GetParam().width;
  std::unique_ptr<Module> mod;
  ASSERT_OK(Module::create(load_spv("inline_sample_frag"), mod));
  CompileOptions opt;
  opt.stage = abi::Stage::kFragment;
  opt.optimize = GetParam().optimize;
  opt.simd_width = W;
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile(*mod, opt, sh));
  std::mt19937 rng(99);
  std::vector<std::vector<uint8_t>> mem(6);
  raster::SampledImage img;
  img.format = raster::format_info(raster::fmt::R8G8B8A8_SRGB);
  img.levels = 6;
  for (uint32_t l = 0; l < 6; ++l) {
    raster::Surface& s = img.level[l];
    s.width = 32u >> l;
    s.height = 32u >> l;
    s.row_pitch = s.width * 4;
    mem[l].resize(s.row_pitch * s.height);
    for (uint8_t& t : mem[l]) t = uint8_t(rng());
    s.base = mem[l].data();
    s.format = raster::fmt::R8G8B8A8_SRGB;
  }
  img.inline_image = raster::inline_image(img);
  raster::SamplerState smp;
  smp.mag_filter = smp.min_filter = raster::FilterMode::kLinear;
  smp.mipmap_mode = raster::MipmapMode::kLinear;
  smp.lod_bias = 0.25f;
  smp.inline_sampler = raster::inline_sampler(smp);
  abi::Descriptor d;
  d.image = {&img, &smp};
  abi::DescriptorBinding binding{&d, 1};
  abi::DescriptorSet set{&binding, 1};
  abi::ImageCallbacks callbacks = raster::image_callbacks();
  callbacks.sample = counting_sample;
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.images = &callbacks;
  // Inputs: uv at slots 0-1, bias at 4; outputs: plain at 0-3, biased at 4-7.
  std::vector<std::vector<uint32_t>> slot(abi::kSlotCount, std::vector<uint32_t>(W, 0)), result = slot;
  std::vector<const uint32_t*> in;
  std::vector<uint32_t*> outs;
  for (uint32_t k = 0; k < abi::kSlotCount; ++k) {
    in.push_back(slot[k].data());
    outs.push_back(result[k].data());
  }
  std::vector<float> fx(W), fy(W);
  std::uniform_real_distribution<float> any(-1.0f, 2.0f);
  uint32_t mismatches = 0;
  for (uint32_t round = 0; round < 200; ++round) {
    // Per quad a base point and a footprint from a fraction of a texel to several levels.
    for (uint32_t q = 0; q < W; q += 4) {
      const float u0 = any(rng), v0 = any(rng);
      const float sx = std::ldexp(1.0f, int(rng() % 10) - 8), sy = std::ldexp(1.0f, int(rng() % 10) - 8);
      for (uint32_t k = 0; k < 4; ++k) {
        const uint32_t l = q + k;
        fx[l] = float(k & 1) + 0.5f;
        fy[l] = float(k >> 1) + 0.5f;
        slot[0][l] = bits(u0 + sx * float(k & 1) + (rng() % 3 == 0 ? sx * 0.3f : 0.0f) * float(k >> 1));
        slot[1][l] = bits(v0 + sy * float(k >> 1));
        slot[4][l] = bits(float(int(rng() % 9) - 4) * 0.375f);
      }
    }
    for (uint32_t o = 0; o < 8; ++o) std::fill(result[o].begin(), result[o].end(), 0xdeadbeefu);
    abi::SimdGroup g;
    g.lane_count = W;
    g.exec_mask = (1u << W) - 1u;
    g.helper_mask = round % 2 ? 0x5u : 0u;  // helper lanes take part in the derivatives
    g.frag_coord[0] = fx.data();
    g.frag_coord[1] = fy.data();
    g.inputs = in.data();
    g.outputs = outs.data();
    g_sample_calls = 0;
    abi::StageEntry e = sh->entry();
    ASSERT_EQ(e.run_simd_group(e.stage, &res, &g), 0);
    if (jit_backend()) {
    EXPECT_EQ(g_sample_calls, 0u);
  }
    for (uint32_t l = 0; l < W; ++l) {
      if ((g.helper_mask >> l) & 1u) continue;  // no outputs
      const uint32_t q = l & ~3u;
      const float dx[3] = {f32(slot[0][q + 1]) - f32(slot[0][q]), f32(slot[1][q + 1]) - f32(slot[1][q]), 0.0f};
      const float dy[3] = {f32(slot[0][q + 2]) - f32(slot[0][q]), f32(slot[1][q + 2]) - f32(slot[1][q]), 0.0f};
      const float base = raster::lambda_from_gradients(img, dx, dy);
      for (uint32_t which = 0; which < 2; ++which) {
        raster::SampleRequest r;
        r.coord[0] = f32(slot[0][l]);
        r.coord[1] = f32(slot[1][l]);
        r.lod = raster::compute_lambda(smp, base, which ? f32(slot[4][l]) : 0.0f);
        uint32_t expect[4];
        raster::sample_lane(img, smp, r, expect);
        for (uint32_t k = 0; k < 4; ++k)
          if (result[4 * which + k][l] != expect[k] && mismatches++ < 8)
            ADD_FAILURE() << "round " << round << " lane " << l << (which ? " biased" : "") << " component " << k
                          << ": " << f32(result[4 * which + k][l]) << " expected " << f32(expect[k]);
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

// Depth views with the depth compare, borders and texel offsets.
struct DepthCase {
  raster::FormatId depth_format;
  raster::DepthCompareOp op;
  raster::FilterMode filter;
  raster::AddressMode address;
  raster::BorderColor border;
};

void run_depth_case(const DepthCase& cs, const Config& cfg) {
  SCOPED_TRACE(testing::Message() << "depth format " << cs.depth_format << " op " << int(cs.op) << " filter "
                                  << int(cs.filter) << " address " << int(cs.address) << " border " << int(cs.border));
  const uint32_t w = 16, h = 8;
  std::mt19937 rng(uint32_t(cs.depth_format) * 31 + uint32_t(cs.op));
  std::vector<uint32_t> depth(w * h), colour(w * h);
  std::vector<float> values;  // depths the references hit exactly
  for (uint32_t& d : depth) {
    const float v = float(rng() % 4096) / 4096.0f;
    if (cs.depth_format == raster::fmt::D32_SFLOAT) std::memcpy(&d, &v, 4);
    else d = (rng() & 0xff000000u) | (rng() & 0xffffffu);  // the X8 bits must not matter
    values.push_back(cs.depth_format == raster::fmt::D32_SFLOAT ? v : float(d & 0xffffff) / 16777215.0f);
  }
  for (uint32_t& c : colour) c = rng();
  auto view = [&](raster::FormatId f, std::vector<uint32_t>& mem, bool is_depth) {
    raster::SampledImage img;
    img.format = raster::format_info(f);
    img.depth = is_depth;
    raster::Surface& s = img.level[0];
    s.base = reinterpret_cast<uint8_t*>(mem.data());
    s.format = f;
    s.width = w;
    s.height = h;
    s.row_pitch = w * 4;
    s.slice_pitch = s.layer_pitch = w * h * 4;
    img.inline_image = raster::inline_image(img);
    return img;
  };
  raster::SampledImage dimg = view(cs.depth_format, depth, true), cimg = view(raster::fmt::R8G8B8A8_UNORM, colour, false);
  ASSERT_NE(dimg.inline_image.texels, abi::InlineTexels::kNone);
  raster::SamplerState smp;
  smp.mag_filter = smp.min_filter = cs.filter;
  smp.address[0] = smp.address[1] = cs.address;
  smp.border = cs.border;
  const float custom[4] = {-0.0f, 0.25f, -1.5f, 0.5f};  // -0: linear_sum's 0 + w t shows
  std::memcpy(smp.custom_border, custom, sizeof(custom));
  smp.compare_enable = true;
  smp.compare_op = cs.op;
  smp.inline_sampler = raster::inline_sampler(smp);
  ASSERT_NE(smp.inline_sampler.filter, abi::InlineFilter::kNone);

  std::vector<float> req(4 * kLanes);
  std::uniform_real_distribution<float> any(-0.3f, 1.3f);
  for (uint32_t i = 0; i < kLanes; ++i) {
    req[4 * i] = i % 3 ? any(rng) : (float(int(rng() % 24) - 4) + 0.5f) / float(w);
    req[4 * i + 1] = i % 3 ? any(rng) : (float(int(rng() % 16) - 4) + 0.5f) / float(h);
    req[4 * i + 2] = i % 5 == 0 ? values[rng() % values.size()] : i == 77 ? NAN : any(rng);
  }
  std::vector<float> out(2 * kLanes * 4, -7.0f);
  std::vector<abi::Descriptor> d(4);
  d[0].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
  d[1].buffer = {reinterpret_cast<uint8_t*>(req.data()), req.size() * 4};
  d[2].image = {&dimg, &smp};
  d[3].image = {&cimg, &smp};
  ASSERT_OK(dispatch_counted("inline_sample_depth", cfg, d, kGroups));

  uint32_t mismatches = 0;
  auto check = [&](uint32_t got, uint32_t expect, uint32_t lane, const char* what) {
    if (got != expect && mismatches++ < 8)
      ADD_FAILURE() << "invocation " << lane << " " << what << ": " << f32(got) << " expected " << f32(expect)
                    << " at (" << req[4 * lane] << ", " << req[4 * lane + 1] << ") dref " << req[4 * lane + 2];
  };
  for (uint32_t lane = 0; lane < kLanes; ++lane) {
    raster::SampleRequest r;
    r.coord[0] = req[4 * lane];
    r.coord[1] = req[4 * lane + 1];
    r.dref = req[4 * lane + 2];
    r.compare = true;
    r.lod = raster::compute_lambda(smp, 0.0f, 0.0f);
    uint32_t shifted[4], plain[4], offset_colour[4];
    r.offset[0] = -1;
    r.offset[1] = 2;
    raster::sample_lane(dimg, smp, r, shifted);
    r.offset[0] = r.offset[1] = 0;
    raster::sample_lane(dimg, smp, r, plain);
    r.compare = false;
    r.offset[0] = 3;
    r.offset[1] = -2;
    raster::sample_lane(cimg, smp, r, offset_colour);
    auto got = [&](uint32_t i, uint32_t k) {
      uint32_t v;
      std::memcpy(&v, &out[i * 4 + k], 4);
      return v;
    };
    check(got(lane, 0), shifted[0], lane, "depth compare with offset");
    check(got(lane, 1), plain[0], lane, "depth compare");
    for (uint32_t k = 0; k < 4; ++k) check(got(kLanes + lane, k), offset_colour[k], lane, "colour with offset");
  }
  EXPECT_EQ(mismatches, 0u);
  if (jit_backend()) {
    EXPECT_EQ(g_sample_calls, 0u);
  }
}

TEST_P(InlineSample, DepthCompareBordersAndOffsetsMatchRasterSampler) {
  using O = raster::DepthCompareOp;
  using B = raster::BorderColor;
  const DepthCase cases[] = {
      {raster::fmt::D32_SFLOAT, O::kLessOrEqual, F::kNearest, A::kClampToBorder, B::kFloatOpaqueWhite},
      {raster::fmt::D32_SFLOAT, O::kLess, F::kLinear, A::kClampToBorder, B::kFloatCustom},
      {raster::fmt::D32_SFLOAT, O::kEqual, F::kNearest, A::kClampToEdge, B::kFloatOpaqueBlack},
      {raster::fmt::D32_SFLOAT, O::kGreater, F::kLinear, A::kRepeat, B::kFloatTransparentBlack},
      {raster::fmt::X8_D24_UNORM_PACK32, O::kNotEqual, F::kNearest, A::kClampToBorder, B::kFloatTransparentBlack},
      {raster::fmt::X8_D24_UNORM_PACK32, O::kGreaterOrEqual, F::kLinear, A::kClampToEdge, B::kFloatOpaqueWhite},
      {raster::fmt::X8_D24_UNORM_PACK32, O::kAlways, F::kLinear, A::kClampToBorder, B::kFloatCustom},
      {raster::fmt::X8_D24_UNORM_PACK32, O::kNever, F::kNearest, A::kRepeat, B::kFloatOpaqueBlack},
  };
  for (const DepthCase& c : cases) run_depth_case(c, GetParam());
}

INSTANTIATE_TEST_SUITE_P(All, InlineSample, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
