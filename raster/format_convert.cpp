// decode_texel / encode_texel and the depth plane conversions (Vulkan spec,
// "Fixed-Point Data Conversions" and the 16/11/10-bit and shared-exponent float
// sections). One generic loop over the table's components covers every
// uncompressed format except E5B9G9R9, whose exponent is shared.
#include <cmath>
#include <cstring>

#include "raster/format.h"
#include "raster/format_ids.h"
#include "raster/half.h"
#include "raster/srgb.h"

namespace mosaic::raster {
namespace {

int slot(Channel c) {
  switch (c) {
    case Channel::R: return 0;
    case Channel::G: return 1;
    case Channel::B: return 2;
    case Channel::A: return 3;
    default: return 0;  // depth or stencil of a plane format reads as the first lane
  }
}

uint64_t low_mask(int bits) { return bits >= 64 ? ~uint64_t(0) : (uint64_t(1) << bits) - 1; }

int64_t sign_extend(uint64_t raw, int bits) {
  if (bits >= 64) return int64_t(raw);
  const uint64_t sign = uint64_t(1) << (bits - 1);
  return int64_t((raw ^ sign) - sign);
}

// Round half away from zero of a double that holds an exact product.
double round_nearest(double x) { return x < 0 ? -std::floor(-x + 0.5) : std::floor(x + 0.5); }

uint64_t read_bits(const FormatInfo& f, const uint8_t* src, const FormatComponent& c) {
  if (f.packed_bits) {
    uint32_t word = 0;
    std::memcpy(&word, src, f.packed_bits / 8);  // little-endian host (x86-64)
    return (word >> c.bit_offset) & low_mask(c.bits);
  }
  uint64_t raw = 0;
  std::memcpy(&raw, src + c.bit_offset / 8, (c.bits + 7) / 8);
  return raw & low_mask(c.bits);
}

void write_bits(const FormatInfo& f, uint8_t* dst, const FormatComponent& c, uint64_t raw,
                uint32_t* packed_word) {
  raw &= low_mask(c.bits);
  if (f.packed_bits) {
    *packed_word |= uint32_t(raw) << c.bit_offset;
    return;
  }
  std::memcpy(dst + c.bit_offset / 8, &raw, (c.bits + 7) / 8);
}

void decode_component(const FormatComponent& c, uint64_t raw, TexelValue* out) {
  const int s = slot(c.channel);
  const int b = c.bits;
  switch (c.type) {
    case NumericType::Unorm:
      out->f[s] = b <= 24 ? float(raw) / float(low_mask(b)) : float(double(raw) / double(low_mask(b)));
      break;
    case NumericType::Snorm: {
      const float v = float(sign_extend(raw, b)) / float(low_mask(b - 1));
      out->f[s] = v < -1.0f ? -1.0f : v;
      break;
    }
    case NumericType::Uscaled: out->f[s] = float(raw); break;
    case NumericType::Sscaled: out->f[s] = float(sign_extend(raw, b)); break;
    case NumericType::Uint: out->u[s] = raw > 0xFFFFFFFFu ? 0xFFFFFFFFu : uint32_t(raw); break;
    case NumericType::Sint: {
      const int64_t v = sign_extend(raw, b);
      out->i[s] = v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : int32_t(v);
      break;
    }
    case NumericType::Sfloat:
      if (b == 16) {
        out->f[s] = half_to_float(uint16_t(raw));
      } else if (b == 32) {
        out->f[s] = bits_float(uint32_t(raw));
      } else {
        double d;
        std::memcpy(&d, &raw, 8);
        out->f[s] = float(d);
      }
      break;
    case NumericType::Ufloat: out->f[s] = ufloat_to_float(uint32_t(raw), b - 5); break;
    case NumericType::Srgb: out->f[s] = srgb8_to_linear(uint8_t(raw)); break;
    case NumericType::None: break;
  }
}

uint64_t encode_component(const FormatComponent& c, const TexelValue& v) {
  const int s = slot(c.channel);
  const int b = c.bits;
  const float x = v.f[s];
  switch (c.type) {
    case NumericType::Unorm: {
      if (!(x > 0.0f)) return 0;
      if (x >= 1.0f) return low_mask(b);
      return uint64_t(std::floor(double(x) * double(low_mask(b)) + 0.5));
    }
    case NumericType::Snorm: {
      const double m = double(low_mask(b - 1));
      if (!(x == x)) return 0;
      const double y = x <= -1.0f ? -m : x >= 1.0f ? m : round_nearest(double(x) * m);
      return uint64_t(int64_t(y));
    }
    case NumericType::Uscaled: {
      const double m = double(low_mask(b));
      if (!(x > 0.0f)) return 0;
      const double y = round_nearest(double(x));
      return uint64_t(y > m ? m : y);
    }
    case NumericType::Sscaled: {
      const double lo = -double(uint64_t(1) << (b - 1)), hi = double(low_mask(b - 1));
      if (!(x == x)) return 0;
      const double y = round_nearest(double(x));
      return uint64_t(int64_t(y < lo ? lo : y > hi ? hi : y));
    }
    case NumericType::Uint: {
      const uint64_t m = low_mask(b);
      return v.u[s] > m ? m : v.u[s];
    }
    case NumericType::Sint: {
      if (b >= 32) return uint64_t(int64_t(v.i[s]));
      const int32_t hi = int32_t(low_mask(b - 1)), lo = -hi - 1;
      const int32_t y = v.i[s] < lo ? lo : v.i[s] > hi ? hi : v.i[s];
      return uint64_t(int64_t(y));
    }
    case NumericType::Sfloat:
      if (b == 16) return float_to_half(x);
      if (b == 32) return float_bits(x);
      {
        const double d = x;
        uint64_t raw;
        std::memcpy(&raw, &d, 8);
        return raw;
      }
    case NumericType::Ufloat: return float_to_ufloat(x, b - 5);
    case NumericType::Srgb: return linear_to_srgb8(x);
    case NumericType::None: break;
  }
  return 0;
}

void set_defaults(const FormatInfo& f, TexelValue* out) {
  if (f.kind == ValueKind::Float) {
    out->f[0] = out->f[1] = out->f[2] = 0.0f;
    out->f[3] = 1.0f;
  } else {
    out->u[0] = out->u[1] = out->u[2] = 0;
    out->u[3] = 1;
  }
}

// 8-bit UNORM to float, exactly float(i) / 255.0f: one load instead of a division.
struct Unorm8Table {
  float v[256];
  constexpr Unorm8Table() : v() {
    for (int i = 0; i < 256; ++i) v[i] = float(i) / 255.0f;
  }
};
constexpr Unorm8Table kUnorm8;

}  // namespace

void decode_texel(const FormatInfo& f, const void* src, TexelValue* out) {
  const auto* p = static_cast<const uint8_t*>(src);
  // The formats textures and attachments use most, without the generic
  // component loop (same results: the table and bits_float are exact).
  switch (f.id) {
    case fmt::R8G8B8A8_UNORM:
    case fmt::B8G8R8A8_UNORM: {
      const int r = f.id == fmt::R8G8B8A8_UNORM ? 0 : 2;
      out->f[r] = kUnorm8.v[p[0]];
      out->f[1] = kUnorm8.v[p[1]];
      out->f[2 - r] = kUnorm8.v[p[2]];
      out->f[3] = kUnorm8.v[p[3]];
      return;
    }
    case fmt::R32_SFLOAT:
    case fmt::D32_SFLOAT: {
      std::memcpy(&out->f[0], p, 4);
      out->f[1] = out->f[2] = 0.0f;
      out->f[3] = 1.0f;
      return;
    }
    default: break;
  }
  set_defaults(f, out);
  if (f.id == fmt::E5B9G9R9_UFLOAT_PACK32) {
    uint32_t w;
    std::memcpy(&w, p, 4);
    decode_rgb9e5(w, out->f);
    return;
  }
  for (int i = 0; i < f.component_count; ++i) decode_component(f.components[i], read_bits(f, p, f.components[i]), out);
}

TexelValue zero_texel(const FormatInfo& f) {
  TexelValue v;
  set_defaults(f, &v);
  for (int i = 0; i < f.component_count; ++i)
    if (f.components[i].channel == Channel::A) v.u[3] = 0;  // 0.0f and 0 share the bits
  return v;
}

void encode_texel(const FormatInfo& f, const TexelValue& v, void* dst) {
  auto* p = static_cast<uint8_t*>(dst);
  if (f.id == fmt::E5B9G9R9_UFLOAT_PACK32) {
    const uint32_t w = encode_rgb9e5(v.f[0], v.f[1], v.f[2]);
    std::memcpy(p, &w, 4);
    return;
  }
  uint32_t word = 0;
  for (int i = 0; i < f.component_count; ++i)
    write_bits(f, p, f.components[i], encode_component(f.components[i], v), &word);
  if (f.packed_bits) std::memcpy(p, &word, f.packed_bits / 8);
}

float decode_depth(FormatId plane, const void* src) {
  uint32_t w = 0;
  switch (plane) {
    case fmt::D16_UNORM:
      std::memcpy(&w, src, 2);
      return float(w) / 65535.0f;
    case fmt::X8_D24_UNORM_PACK32:
      std::memcpy(&w, src, 4);
      return float(w & 0xFFFFFF) / 16777215.0f;
    case fmt::D32_SFLOAT:
      std::memcpy(&w, src, 4);
      return bits_float(w);
    default: return 0.0f;
  }
}

void encode_depth(FormatId plane, float depth, void* dst) {
  auto unorm = [depth](double m) -> uint32_t {
    if (!(depth > 0.0f)) return 0;
    if (depth >= 1.0f) return uint32_t(m);
    return uint32_t(std::floor(double(depth) * m + 0.5));
  };
  uint32_t w;
  switch (plane) {
    case fmt::D16_UNORM: w = unorm(65535.0); std::memcpy(dst, &w, 2); break;
    case fmt::X8_D24_UNORM_PACK32: w = unorm(16777215.0); std::memcpy(dst, &w, 4); break;  // top 8 bits 0
    case fmt::D32_SFLOAT: w = float_bits(depth); std::memcpy(dst, &w, 4); break;
    default: break;
  }
}

}  // namespace mosaic::raster
