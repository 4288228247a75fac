// The 4-lane sampler path (sampler_quad.h). Only the texel loads and their
// decoding are its own; wrapping, footprints, weights, level selection, mip
// blending and the anisotropic mean are sampler_lanes.h's templates, which
// sample_lane instantiates for one lane.
#include "raster/sampler_quad.h"

#include <cstring>

#include "raster/format_ids.h"
#include "raster/sampler_lanes.h"
#include "raster/srgb.h"

namespace mosaic::raster {

namespace {
using lanes::F4;
using lanes::I4;

// Four lanes' filtered RGBA, channel-major (the shape linear_sum works on).
struct Quad {
  F4 f[4];
};

bool quad_address_mode(AddressMode m) {
  return m == AddressMode::kRepeat || m == AddressMode::kMirroredRepeat || m == AddressMode::kClampToEdge;
}

F4 abs4(F4 x) { return x < 0.0f ? -x : x; }
bool all4(I4 m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
}  // namespace

bool QuadSampler::init(const SampledImage& img, const SamplerState& s, uint32_t flags) {
  if (!img.format || (img.view_type != ViewType::k2D && img.view_type != ViewType::k2DArray)) return false;
  if (s.unnormalized || (flags & abi::kImageDref) || img.depth) return false;
  if (!quad_address_mode(s.address[0]) || !quad_address_mode(s.address[1])) return false;
  if (img.levels == 0 || img.levels > kMaxSampledLevels) return false;
  switch (img.format->id) {
    case fmt::R8G8B8A8_UNORM: texels_ = Texels::kRgba8; break;
    case fmt::B8G8R8A8_UNORM: texels_ = Texels::kBgra8; break;
    case fmt::R8G8B8A8_SRGB: texels_ = Texels::kRgba8Srgb; break;
    case fmt::B8G8R8A8_SRGB: texels_ = Texels::kBgra8Srgb; break;
    case fmt::R32G32B32A32_SFLOAT: texels_ = Texels::kRgba32f; break;
    default: return false;
  }
  texel_bytes_ = texels_ == Texels::kRgba32f ? 16 : 4;
  for (uint32_t l = 0; l < img.levels; ++l) {
    const Surface& sf = img.level[l];
    // Texel offsets within a layer in 32-bit lanes.
    if (!sf.base || sf.samples != 1 || sf.width == 0 || sf.height == 0 || sf.width > (1u << 24) ||
        sf.height > (1u << 24) || sf.row_pitch * sf.height > 0x7fffffffu)
      return false;
    level_[l] = Level{sf.base, int32_t(sf.width), int32_t(sf.height), int32_t(sf.row_pitch), sf.layer_pitch};
  }
  img_ = &img;
  s_ = &s;
  identity_swizzle_ = true;
  for (int k = 0; k < 4; ++k) identity_swizzle_ &= img.swizzle[k] == Swizzle::kIdentity;
  return true;
}

bool QuadSampler::sample(const SampleRequest* r, uint32_t active, uint32_t* const result[4], uint32_t lane) const {
  const SampledImage& img = *img_;
  const SamplerState& s = *s_;
  const uint32_t first = static_cast<uint32_t>(__builtin_ctz(active));
  const SampleRequest& f = r[first];
  // One LOD and one probe axis for the block (implicit LOD: the quad's).
  for (uint32_t l = first + 1; l < 4; ++l) {
    if (!((active >> l) & 1u)) continue;
    if (std::memcmp(&r[l].lod, &f.lod, 4) != 0 || r[l].probes != f.probes) return false;
    if (f.probes > 1 && std::memcmp(r[l].axis, f.axis, sizeof f.axis) != 0) return false;
  }
  // Inactive lanes sample lane `first`'s coordinates (their results are dropped).
  F4 coord[3] = {};
  I4 offset[2] = {};
  uint32_t layer[4] = {0, 0, 0, 0};
  for (uint32_t l = 0; l < 4; ++l) {
    const SampleRequest& q = ((active >> l) & 1u) ? r[l] : f;
    for (int k = 0; k < 2; ++k) {
      coord[k][l] = q.coord[k];
      offset[k][l] = q.offset[k];
    }
    if (img.view_type == ViewType::k2DArray) {
      int32_t a = lanes::round_even_int(q.coord[2]);
      const int32_t count = int32_t(img.layers);
      a = a < 0 ? 0 : a >= count ? count - 1 : a;
      layer[l] = uint32_t(a);
    }
  }
  // Texel-space coordinates of every probe stay below 2^24 (level 0 is the
  // largest): lanes::floor_int's 4-lane form is exact there; NaN fails too.
  const bool probes = f.probes > 1;
  for (int k = 0; k < 2; ++k) {
    const F4 reach = abs4(coord[k]) + (probes ? std::fabs(f.axis[k]) : 0.0f);
    const F4 u = reach * float(k == 0 ? level_[0].width : level_[0].height);
    const I4 off = offset[k];
    if (!all4(u < 16777216.0f) || !all4(off < 65536) || !all4(off > -65536)) return false;
  }

  // Texel (x, y) of level lv in each lane, decoded as decode_texel does.
  auto fetch = [&](const Level& lv, I4 x, I4 y) {
    const I4 at = y * lv.row_pitch + x * texel_bytes_;
    const uint8_t* at_layer[4];
    for (uint32_t l = 0; l < 4; ++l) at_layer[l] = lv.base + layer[l] * lv.layer_pitch + at[l];
    Quad t;
    if (texels_ == Texels::kRgba32f) {
      for (uint32_t l = 0; l < 4; ++l) {
        float v[4];
        std::memcpy(v, at_layer[l], 16);
        for (int j = 0; j < 4; ++j) t.f[j][l] = v[j];
      }
      return t;
    }
    I4 w;
    for (uint32_t l = 0; l < 4; ++l) std::memcpy(&w[l], at_layer[l], 4);
    const bool bgra = texels_ == Texels::kBgra8 || texels_ == Texels::kBgra8Srgb;
    const bool srgb = texels_ == Texels::kRgba8Srgb || texels_ == Texels::kBgra8Srgb;
    for (int c = 0; c < 4; ++c) {
      const I4 byte = (w >> (8 * c)) & 0xff;
      const int j = bgra && c != 1 && c != 3 ? 2 - c : c;
      if (srgb && c != 3) {
        for (uint32_t l = 0; l < 4; ++l) t.f[j][l] = srgb8_to_linear(uint8_t(byte[l]));
      } else {
        t.f[j] = __builtin_convertvector(byte, F4) / 255.0f;  // float(i) / 255.0f, as kUnorm8
      }
    }
    return t;
  };
  // One level, nearest or bilinear (sampler.cpp's sample_level for 2D views).
  auto sample_level = [&](uint32_t level, FilterMode filter, const F4* st) {
    const Level& lv = level_[level];
    if (filter == FilterMode::kNearest) {
      const I4 x = lanes::nearest_texel(st[0], lv.width, offset[0], false, s.address[0]);
      const I4 y = lanes::nearest_texel(st[1], lv.height, offset[1], false, s.address[1]);
      return fetch(lv, x, y);
    }
    I4 x0, x1, y0, y1;
    F4 w[3] = {};
    lanes::linear_texels(st[0], lv.width, offset[0], false, s.address[0], true, x0, x1, w[0]);
    lanes::linear_texels(st[1], lv.height, offset[1], false, s.address[1], true, y0, y1, w[1]);
    return lanes::linear_sum<Quad>(2, w, [&](uint32_t c) { return fetch(lv, c & 1u ? x1 : x0, c & 2u ? y1 : y0); });
  };
  const lanes::LevelPick pick = lanes::pick_levels(img, s, f.lod);
  auto isotropic = [&](const F4* st) {
    return lanes::filter_levels<Quad>(pick, [&](uint32_t level) { return sample_level(level, pick.filter, st); });
  };
  const Quad v = probes ? lanes::anisotropic_mean<Quad>(f.probes, 2, coord, f.axis, isotropic) : isotropic(coord);

  if (identity_swizzle_ && active == 0xfu) {
    for (int k = 0; k < 4; ++k) std::memcpy(result[k] + lane, &v.f[k], 16);
    return true;
  }
  for (uint32_t l = 0; l < 4; ++l) {
    if (!((active >> l) & 1u)) continue;
    TexelValue t;
    for (int j = 0; j < 4; ++j) t.f[j] = v.f[j][l];
    uint32_t out[4];
    lanes::write_result(img, t, out);
    for (int k = 0; k < 4; ++k) result[k][lane + l] = out[k];
  }
  return true;
}

}  // namespace mosaic::raster
