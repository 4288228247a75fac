// The 4-lane sampler path (sampler_quad.h). Only the texel loads and their
// decoding are its own; wrapping, footprints, weights, level selection, mip
// blending, the border colour, the depth compare and the anisotropic mean are
// sampler_lanes.h's templates, which sample_lane instantiates for one lane.
#include "raster/sampler_quad.h"

#include <cstring>

#include "raster/bc_decode.h"
#include "raster/format_ids.h"
#include "raster/sampler_lanes.h"
#include "raster/srgb.h"

namespace mosaic::raster {

namespace {
using lanes::F4;
using lanes::I4;
using Texels = QuadSampler::Texels;

// Four lanes' filtered RGBA, channel-major (the shape linear_sum works on).
struct Quad {
  F4 f[4];
};

F4 abs4(F4 x) { return x < 0.0f ? -x : x; }
// Whether every lane of a comparison mask is true (-1), in three vector operations.
bool all4(I4 m) {
  m &= __builtin_shufflevector(m, m, 2, 3, 0, 1);
  return (m & __builtin_shufflevector(m, m, 1, 0, 3, 2))[0] != 0;
}

// A level the 4-lane path addresses: byte offsets within a layer in 32 bits.
bool level_ok(const Surface& sf) {
  return sf.base && sf.samples == 1 && sf.width != 0 && sf.height != 0 && sf.width <= (1u << 24) &&
         sf.height <= (1u << 24) && sf.row_pitch * sf.height <= 0x7fffffffu;
}

// Four lanes' RGBA float texels (16 bytes each) into channel-major form.
Quad transpose(const void* const p[4]) {
  F4 r[4];
  for (int l = 0; l < 4; ++l) std::memcpy(&r[l], p[l], 16);
  const F4 xy01 = __builtin_shufflevector(r[0], r[1], 0, 4, 1, 5), xy23 = __builtin_shufflevector(r[2], r[3], 0, 4, 1, 5);
  const F4 zw01 = __builtin_shufflevector(r[0], r[1], 2, 6, 3, 7), zw23 = __builtin_shufflevector(r[2], r[3], 2, 6, 3, 7);
  return {{__builtin_shufflevector(xy01, xy23, 0, 1, 4, 5), __builtin_shufflevector(xy01, xy23, 2, 3, 6, 7),
           __builtin_shufflevector(zw01, zw23, 0, 1, 4, 5), __builtin_shufflevector(zw01, zw23, 2, 3, 6, 7)}};
}

constexpr int32_t texel_bytes(Texels t) { return t == Texels::kRgba32f ? 16 : t == Texels::kD16 ? 2 : 4; }

// The formats of four bytes a texel, whose texels decode_words takes.
constexpr bool word_texels(Texels t) { return t != Texels::kRgba32f && t != Texels::kBc && t != Texels::kD16; }

// Four lanes' 32-bit texels decoded (word_texels formats).
template <Texels kT>
Quad decode_words(I4 w) {
  Quad t;
  if constexpr (kT == Texels::kD32 || kT == Texels::kD24) {
    if constexpr (kT == Texels::kD32) std::memcpy(&t.f[0], &w, 16);
    else t.f[0] = __builtin_convertvector(w & 0xffffff, F4) / 16777215.0f;
    t.f[1] = t.f[2] = F4{};
    t.f[3] = lanes::splat<F4>(1.0f);
  } else {
    constexpr bool bgra = kT == Texels::kBgra8 || kT == Texels::kBgra8Srgb;
    constexpr bool srgb = kT == Texels::kRgba8Srgb || kT == Texels::kBgra8Srgb;
    for (int c = 0; c < 4; ++c) {
      const I4 byte = (w >> (8 * c)) & 0xff;
      const int j = bgra && (c == 0 || c == 2) ? 2 - c : c;
      if (srgb && c != 3) {
        for (uint32_t l = 0; l < 4; ++l) t.f[j][l] = srgb8_to_linear(uint8_t(byte[l]));
      } else {
        t.f[j] = __builtin_convertvector(byte, F4) / 255.0f;
      }
    }
  }
  return t;
}

// The uncompressed formats' texels at byte offsets `at` from each lane's base.
template <Texels kT>
Quad load_texels(const uint8_t* const base[4], I4 at) {
  Quad t;
  if constexpr (kT == Texels::kRgba32f) {
    const void* const p[4] = {base[0] + at[0], base[1] + at[1], base[2] + at[2], base[3] + at[3]};
    t = transpose(p);
  } else if constexpr (kT == Texels::kD16) {
    I4 w = {};
    for (uint32_t l = 0; l < 4; ++l) std::memcpy(&w[l], base[l] + at[l], 2);
    t.f[0] = __builtin_convertvector(w, F4) / 65535.0f;
    t.f[1] = t.f[2] = F4{};
    t.f[3] = lanes::splat<F4>(1.0f);
  } else {
    I4 w;
    for (uint32_t l = 0; l < 4; ++l) std::memcpy(&w[l], base[l] + at[l], 4);
    t = decode_words<kT>(w);
  }
  return t;
}

// A bilinear footprint's four texels when each lane's two columns are
// adjacent (x1 = x0 + 1, in range): one 8-byte load per lane and row instead
// of two 4-byte ones. t[c] is corner c of linear_sum (x1 when bit 0, y1 when bit 1).
template <Texels kT>
void load_adjacent(const uint8_t* const base[4], int32_t pitch, I4 x0, const I4 y[2], Quad t[4]) {
  const I4 col = x0 * 4;
  for (int r = 0; r < 2; ++r) {
    const I4 at = y[r] * pitch + col;
    uint32_t pair[8];
    for (uint32_t l = 0; l < 4; ++l) std::memcpy(&pair[2 * l], base[l] + at[l], 8);
    I4 a, b;
    std::memcpy(&a, pair, 16);
    std::memcpy(&b, pair + 4, 16);
    t[2 * r] = decode_words<kT>(__builtin_shufflevector(a, b, 0, 2, 4, 6));
    t[2 * r + 1] = decode_words<kT>(__builtin_shufflevector(a, b, 1, 3, 5, 7));
  }
}

// The texels (x, y) (in range) of each lane's layer `base`, decoded as
// load_texel does: 8-bit UNORM as float(i) / 255.0f (decode_texel's table),
// sRGB through srgb8_to_linear, BC through decode_bc_block (decode_bc_texel's
// code), depth as decode_texel's (d, 0, 0, 1) with texel()'s fix-up.
template <Texels kT>
Quad load(const FormatInfo& f, const uint8_t* const base[4], int32_t pitch, I4 x, I4 y,
          QuadSampler::BlockCache* cache) {
  if constexpr (kT == Texels::kBc) {
    const I4 at = (y >> 2) * pitch + (x >> 2) * int32_t(f.block_bytes), t = (y & 3) * 4 + (x & 3);
    const uint8_t* block[4];
    for (uint32_t l = 0; l < 4; ++l) block[l] = base[l] + at[l];
    const void* p[4];
    if (block[0] == block[1] && block[0] == block[2] && block[0] == block[3]) {  // mostly: one block
      const TexelValue* b = cache->block(f, block[0]);
      for (uint32_t l = 0; l < 4; ++l) p[l] = &b[t[l]];
      return transpose(p);
    }
    TexelValue v[4];  // copied: a later lane's block may replace an earlier one's
    for (uint32_t l = 0; l < 4; ++l) {
      v[l] = cache->block(f, block[l])[t[l]];
      p[l] = &v[l];
    }
    return transpose(p);
  } else {
    return load_texels<kT>(base, y * pitch + x * texel_bytes(kT));
  }
}

}  // namespace

const TexelValue* QuadSampler::BlockCache::block(const FormatInfo& f, const uint8_t* p) {
  // BC blocks are 8 or 16 bytes: the second word only for 16.
  uint64_t now[2] = {0, 0};
  std::memcpy(now, p, f.block_bytes == 16 ? 16 : 8);
  auto hit = [&](uint32_t i) {
    return tag[i] == p && format[i] == &f && bytes[i][0] == now[0] && bytes[i][1] == now[1];
  };
  if (hit(last)) return texel[last];
  for (uint32_t i = 0; i < kEntries; ++i)
    if (hit(i)) return texel[last = i];
  last = next;
  next = (next + 1) % kEntries;
  tag[last] = p;
  format[last] = &f;
  bytes[last][0] = now[0];
  bytes[last][1] = now[1];
  decode_bc_block(f, p, texel[last]);
  return texel[last];
}

namespace {
QuadSampler::BlockCache& thread_block_cache() {
  thread_local QuadSampler::BlockCache cache;
  return cache;
}
}  // namespace

bool QuadSampler::init(const SampledImage& img, const SamplerState& s, uint32_t flags) {
  if (!img.format || (img.view_type != ViewType::k2D && img.view_type != ViewType::k2DArray)) return false;
  if (s.unnormalized || img.format->kind != ValueKind::Float) return false;
  if (img.levels == 0 || img.levels > kMaxSampledLevels) return false;
  const FormatId id = img.format->id;
  switch (id) {
    case fmt::R8G8B8A8_UNORM: texels_ = Texels::kRgba8; break;
    case fmt::B8G8R8A8_UNORM: texels_ = Texels::kBgra8; break;
    case fmt::R8G8B8A8_SRGB: texels_ = Texels::kRgba8Srgb; break;
    case fmt::B8G8R8A8_SRGB: texels_ = Texels::kBgra8Srgb; break;
    case fmt::R32G32B32A32_SFLOAT: texels_ = Texels::kRgba32f; break;
    case fmt::D16_UNORM: texels_ = Texels::kD16; break;
    case fmt::X8_D24_UNORM_PACK32: texels_ = Texels::kD24; break;
    case fmt::D32_SFLOAT: texels_ = Texels::kD32; break;
    default:
      // BC6H decodes texel by texel (no block-wide work to share): per lane.
      if (!bc_decodable(id) || id == fmt::BC6H_UFLOAT_BLOCK || id == fmt::BC6H_SFLOAT_BLOCK) return false;
      texels_ = Texels::kBc;
      cache_ = &thread_block_cache();
      break;
  }
  // Depth formats only as depth views (d, 0, 0, 1), the others only as colour.
  const bool depth_format = texels_ == Texels::kD16 || texels_ == Texels::kD24 || texels_ == Texels::kD32;
  if (img.depth != depth_format) return false;
  img_ = &img;
  s_ = &s;
  identity_swizzle_ = true;
  for (int k = 0; k < 4; ++k) identity_swizzle_ &= img.swizzle[k] == Swizzle::kIdentity;
  border_ = s.address[0] == AddressMode::kClampToBorder || s.address[1] == AddressMode::kClampToBorder;
  compare_ = (flags & abi::kImageDref) != 0;
  border_value_ = lanes::border_value(img, s);
  return true;
}

bool QuadSampler::sample(const QuadRequest& q, uint32_t active, uint32_t* const result[4], uint32_t lane) {
  switch (texels_) {
    case Texels::kRgba8: return sample_as<Texels::kRgba8>(q, active, result, lane);
    case Texels::kBgra8: return sample_as<Texels::kBgra8>(q, active, result, lane);
    case Texels::kRgba8Srgb: return sample_as<Texels::kRgba8Srgb>(q, active, result, lane);
    case Texels::kBgra8Srgb: return sample_as<Texels::kBgra8Srgb>(q, active, result, lane);
    case Texels::kRgba32f: return sample_as<Texels::kRgba32f>(q, active, result, lane);
    case Texels::kBc: return sample_as<Texels::kBc>(q, active, result, lane);
    case Texels::kD16: return sample_as<Texels::kD16>(q, active, result, lane);
    case Texels::kD24: return sample_as<Texels::kD24>(q, active, result, lane);
    case Texels::kD32: return sample_as<Texels::kD32>(q, active, result, lane);
  }
  return false;
}

template <Texels kT>
bool QuadSampler::sample_as(const QuadRequest& q, uint32_t active, uint32_t* const result[4], uint32_t lane) {
  const SampledImage& img = *img_;
  const SamplerState& s = *s_;
  const lanes::LevelPick pick = lanes::pick_levels(img, s, q.lod);
  const Surface& big = img.level[pick.level];  // the larger of the two levels
  if (!level_ok(big) || (pick.blend && !level_ok(img.level[pick.second]))) return false;

  const F4* coord = q.coord;
  const I4* offset = q.offset;
  uint32_t layer[4] = {0, 0, 0, 0};
  if (img.view_type == ViewType::k2DArray) {
    for (uint32_t l = 0; l < 4; ++l) {
      int32_t a = lanes::round_even_int(coord[2][l]);
      const int32_t count = int32_t(img.layers);
      a = a < 0 ? 0 : a >= count ? count - 1 : a;
      layer[l] = uint32_t(a);
    }
  }
  // Texel-space coordinates of every probe stay below 2^24, where
  // lanes::floor_int's 4-lane form is exact; NaN fails too.
  const bool probes = q.probes > 1;
  I4 in_range = lanes::splat_int<I4>(-1);
  for (int k = 0; k < 2; ++k) {
    const F4 reach = abs4(coord[k]) + (probes ? std::fabs(q.axis[k]) : 0.0f);
    const F4 u = reach * float(k == 0 ? big.width : big.height);
    const I4 off = offset[k];
    in_range &= (u < 16777216.0f) & (off < 65536) & (off > -65536);
  }
  if (!all4(in_range)) return false;
  const F4 ref = compare_ ? lanes::depth_reference(img, q.dref) : F4{};

  // The texels (x, y) of a level after wrapping, as sampler.cpp's texel():
  // -1 (CLAMP_TO_BORDER) reads the border colour, then the depth compare.
  auto texels = [&](const Surface& sf, const uint8_t* const base[4], I4 x, I4 y) {
    if (!border_) {
      const Quad t = load<kT>(*img.format, base, int32_t(sf.row_pitch), x, y, cache_);
      return compare_ ? lanes::compare_texel<Quad>(s.compare_op, ref, t) : t;
    }
    const I4 inside = (x >= 0) & (y >= 0);
    Quad t = load<kT>(*img.format, base, int32_t(sf.row_pitch), x & inside, y & inside, cache_);
    for (int j = 0; j < 4; ++j) t.f[j] = inside ? t.f[j] : lanes::splat<F4>(border_value_.f[j]);
    return compare_ ? lanes::compare_texel<Quad>(s.compare_op, ref, t) : t;
  };
  // One level, nearest or bilinear (sampler.cpp's sample_level for 2D views).
  auto sample_level = [&](uint32_t level, const F4* st) {
    const Surface& sf = img.level[level];
    const int32_t w = int32_t(sf.width), h = int32_t(sf.height);
    const uint8_t* base[4];
    for (uint32_t l = 0; l < 4; ++l) base[l] = sf.base + layer[l] * sf.layer_pitch;
    if (pick.filter == FilterMode::kNearest) {
      const I4 x = lanes::nearest_texel(st[0], w, offset[0], false, s.address[0]);
      const I4 y = lanes::nearest_texel(st[1], h, offset[1], false, s.address[1]);
      return texels(sf, base, x, y);
    }
    I4 x[2], y[2];
    F4 wt[3] = {};
    lanes::linear_texels(st[0], w, offset[0], false, s.address[0], true, x[0], x[1], wt[0]);
    lanes::linear_texels(st[1], h, offset[1], false, s.address[1], true, y[0], y[1], wt[1]);
    if constexpr (word_texels(kT)) {
      if (!border_ && all4(x[1] == x[0] + 1)) {  // mostly: no lane wraps between its two columns
        Quad t[4];
        load_adjacent<kT>(base, int32_t(sf.row_pitch), x[0], y, t);
        return lanes::linear_sum<2, Quad>(
            wt, [&](uint32_t c) { return compare_ ? lanes::compare_texel<Quad>(s.compare_op, ref, t[c]) : t[c]; });
      }
    }
    return lanes::linear_sum<2, Quad>(wt, [&](uint32_t c) { return texels(sf, base, x[c & 1u], y[c >> 1]); });
  };
  auto isotropic = [&](const F4* st) {
    return lanes::filter_levels<Quad>(pick, [&](uint32_t level) { return sample_level(level, st); });
  };
  const Quad v = probes ? lanes::anisotropic_mean<Quad>(q.probes, 2, coord, q.axis, isotropic) : isotropic(coord);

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
