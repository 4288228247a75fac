#include "raster/blend.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "raster/format_ids.h"

namespace mosaic::raster::detail {
namespace {

// The blend equations on V = float (one sample) or F4 (four lanes at once):
// the same operations either way. vmin/vmax pick like std::min/std::max.
template <typename V>
inline V vmin(V a, V b) { return b < a ? b : a; }
template <typename V>
inline V vmax(V a, V b) { return a < b ? b : a; }
template <typename V>
inline V vclamp(V v, V lo, V hi) { return v < lo ? lo : (hi < v ? hi : v); }  // std::clamp's comparisons

template <typename V>
V factor(BlendFactor f, int c, const V* s, const V* s1, const V* d, const V* k) {
  const V zero = V{} + 0.0f, one = V{} + 1.0f;
  switch (f) {
    case BlendFactor::Zero: return zero;
    case BlendFactor::One: return one;
    case BlendFactor::SrcColor: return s[c];
    case BlendFactor::OneMinusSrcColor: return 1 - s[c];
    case BlendFactor::DstColor: return d[c];
    case BlendFactor::OneMinusDstColor: return 1 - d[c];
    case BlendFactor::SrcAlpha: return s[3];
    case BlendFactor::OneMinusSrcAlpha: return 1 - s[3];
    case BlendFactor::DstAlpha: return d[3];
    case BlendFactor::OneMinusDstAlpha: return 1 - d[3];
    case BlendFactor::ConstantColor: return k[c];
    case BlendFactor::OneMinusConstantColor: return 1 - k[c];
    case BlendFactor::ConstantAlpha: return k[3];
    case BlendFactor::OneMinusConstantAlpha: return 1 - k[3];
    case BlendFactor::SrcAlphaSaturate: return c == 3 ? one : vmin(s[3], 1 - d[3]);
    case BlendFactor::Src1Color: return s1[c];
    case BlendFactor::OneMinusSrc1Color: return 1 - s1[c];
    case BlendFactor::Src1Alpha: return s1[3];
    case BlendFactor::OneMinusSrc1Alpha: return 1 - s1[3];
  }
  return zero;
}

template <typename V>
V apply(BlendOp op, V s, V fs, V d, V fd) {
  switch (op) {
    case BlendOp::Add: return s * fs + d * fd;
    case BlendOp::Subtract: return s * fs - d * fd;
    case BlendOp::ReverseSubtract: return d * fd - s * fs;
    case BlendOp::Min: return vmin(s, d);
    case BlendOp::Max: return vmax(s, d);
  }
  return s;
}

// Four samples' blended colour from clamped sources and decoded destinations.
template <typename V>
void blend_equations(const BlendAttachment& b, const V* sc, const V* s1, const V* d, const V* k, V* r) {
  for (int c = 0; c < 3; ++c)
    r[c] = apply(b.color_op, sc[c], factor(b.src_color, c, sc, s1, d, k), d[c], factor(b.dst_color, c, sc, s1, d, k));
  r[3] = apply(b.alpha_op, sc[3], factor(b.src_alpha, 3, sc, s1, d, k), d[3], factor(b.dst_alpha, 3, sc, s1, d, k));
}

uint8_t logic(LogicOp op, uint8_t s, uint8_t d) {
  switch (op) {
    case LogicOp::Clear: return 0;
    case LogicOp::And: return s & d;
    case LogicOp::AndReverse: return s & uint8_t(~d);
    case LogicOp::Copy: return s;
    case LogicOp::AndInverted: return uint8_t(~s) & d;
    case LogicOp::NoOp: return d;
    case LogicOp::Xor: return s ^ d;
    case LogicOp::Or: return s | d;
    case LogicOp::Nor: return uint8_t(~(s | d));
    case LogicOp::Equivalent: return uint8_t(~(s ^ d));
    case LogicOp::Invert: return uint8_t(~d);
    case LogicOp::OrReverse: return s | uint8_t(~d);
    case LogicOp::CopyInverted: return uint8_t(~s);
    case LogicOp::OrInverted: return uint8_t(~s) | d;
    case LogicOp::Nand: return uint8_t(~(s & d));
    case LogicOp::Set: return 0xff;
  }
  return s;
}

float unorm8_table[256];
bool init_tables() {
  for (int i = 0; i < 256; ++i) unorm8_table[i] = float(i) / 255.0f;  // decode_texel's UNORM formula
  return true;
}
const bool tables_ready = init_tables();

inline void decode(const ColorTarget& t, const uint8_t* src, TexelValue* v) {
  switch (t.fast) {
    case ColorTarget::Fast::RGBA8Unorm:
      for (int c = 0; c < 4; ++c) v->f[c] = unorm8_table[src[c]];
      return;
    case ColorTarget::Fast::BGRA8Unorm:
      v->f[0] = unorm8_table[src[2]];
      v->f[1] = unorm8_table[src[1]];
      v->f[2] = unorm8_table[src[0]];
      v->f[3] = unorm8_table[src[3]];
      return;
    case ColorTarget::Fast::RGBA32: std::memcpy(v->u, src, 16); return;
    case ColorTarget::Fast::R32:
      std::memcpy(v->u, src, 4);
      v->u[1] = v->u[2] = 0;
      if (t.fmt->kind == ValueKind::Float) v->f[3] = 1.0f; else v->u[3] = 1;
      return;
    case ColorTarget::Fast::None: decode_texel(*t.fmt, src, v); return;
  }
}

inline void encode(const ColorTarget& t, const TexelValue& v, uint8_t* dst) {
  if (!encode_color_fast(t, v.u, dst)) encode_texel(*t.fmt, v, dst);
}

}  // namespace

void init_color_target(ColorTarget& t, const FormatInfo* f) {
  t = ColorTarget{};
  t.fmt = f;
  if (!f) return;
  t.bytes = std::min<uint32_t>(f->block_bytes, kMaxBlockBytes);
  bool all_norm = f->component_count > 0, any_srgb = false;
  for (uint32_t i = 0; i < f->component_count; ++i) {
    const FormatComponent& c = f->components[i];
    int ch = int(c.channel);
    if (ch > 3) continue;
    for (uint32_t b = c.bit_offset; b < uint32_t(c.bit_offset) + c.bits && b / 8 < kMaxBlockBytes; ++b)
      t.channel_bits[ch][b / 8] |= uint8_t(1u << (b % 8));
    if (c.type != NumericType::Unorm && c.type != NumericType::Snorm) all_norm = false;
    if (c.type == NumericType::Snorm) t.snorm = true;
    if (c.type == NumericType::Srgb) any_srgb = true;
  }
  t.normalized = all_norm;
  (void)tables_ready;
  switch (f->id) {
    case fmt::R8G8B8A8_UNORM: t.fast = ColorTarget::Fast::RGBA8Unorm; break;
    case fmt::B8G8R8A8_UNORM: t.fast = ColorTarget::Fast::BGRA8Unorm; break;
    case fmt::R32G32B32A32_SFLOAT: case fmt::R32G32B32A32_UINT: case fmt::R32G32B32A32_SINT:
      t.fast = ColorTarget::Fast::RGBA32;
      break;
    case fmt::R32_SFLOAT: case fmt::R32_UINT: case fmt::R32_SINT: t.fast = ColorTarget::Fast::R32; break;
    default: break;
  }
  t.logic_op_ok = !any_srgb && (all_norm || f->kind != ValueKind::Float);
}

void encode_color_slow(const ColorTarget& t, const uint32_t src[4], uint8_t* block) {
  TexelValue v;
  std::memcpy(v.u, src, 16);
  encode_texel(*t.fmt, v, block);
}

bool uses_src1(const BlendAttachment& b) {
  auto is1 = [](BlendFactor f) { return f >= BlendFactor::Src1Color; };
  return b.enable && (is1(b.src_color) || is1(b.dst_color) || is1(b.src_alpha) || is1(b.dst_alpha));
}

void write_color(const ColorTarget& t, const DrawState& s, uint32_t att, const uint32_t src[4], const uint32_t* src1,
                 uint8_t* dst) {
  const BlendAttachment& b = s.blend[att];
  uint8_t mask = b.write_mask & 0xf;
  if (!mask || !t.fmt) return;
  const FormatInfo& f = *t.fmt;
  uint8_t out[kMaxBlockBytes];
  TexelValue sv;
  std::memcpy(sv.u, src, 16);
  if (s.logic_op_enable && t.logic_op_ok) {
    // Logic ops are bitwise, so applying them to the whole encoded block is
    // applying them to each component's bits.
    encode(t, sv, out);
    for (uint32_t i = 0; i < t.bytes; ++i) out[i] = logic(s.logic_op, out[i], dst[i]);
  } else if (b.enable && f.kind == ValueKind::Float) {
    TexelValue dv{};
    decode(t, dst, &dv);
    float sc[4], s1[4] = {0, 0, 0, 0}, k[4];
    if (src1) std::memcpy(s1, src1, 16);
    for (int c = 0; c < 4; ++c) {
      sc[c] = sv.f[c];
      k[c] = s.blend_constants[c];
      if (t.normalized) {  // the spec clamps sources and constants of normalized formats
        float lo = t.snorm ? -1.0f : 0.0f;
        sc[c] = vclamp(sc[c], lo, 1.0f);
        s1[c] = vclamp(s1[c], lo, 1.0f);
        k[c] = vclamp(k[c], lo, 1.0f);
      }
    }
    TexelValue r;
    blend_equations<float>(b, sc, s1, dv.f, k, r.f);
    encode(t, r, out);
  } else {
    encode(t, sv, out);
  }
  if (mask == 0xf) {
    std::memcpy(dst, out, t.bytes);
    return;
  }
  for (uint32_t i = 0; i < t.bytes; ++i) {
    uint8_t keep_new = 0;
    for (int c = 0; c < 4; ++c)
      if (mask & (1u << c)) keep_new |= t.channel_bits[c][i];
    dst[i] = uint8_t((out[i] & keep_new) | (dst[i] & ~keep_new));
  }
}

void blend_unorm8_x4(const DrawState& s, uint32_t att, bool bgra, const float* const src[4], uint32_t dst[4]) {
  const F4 zero = F4{} + 0.0f, one = F4{} + 1.0f;
  F4 sc[4], s1[4] = {}, d[4], k[4], r[4];
  I4 px;
  std::memcpy(&px, dst, sizeof px);
  for (int c = 0; c < 4; ++c) {
    std::memcpy(&sc[c], src[c], sizeof sc[c]);
    sc[c] = vclamp(sc[c], zero, one);  // UNORM: sources and constants clamp to [0, 1]
    k[c] = F4{} + std::clamp(s.blend_constants[c], 0.0f, 1.0f);
    const int byte = bgra && c != 1 && c != 3 ? 2 - c : c;  // the channel's byte in the texel
    d[c] = __builtin_convertvector((px >> (8 * byte)) & 0xff, F4) / 255.0f;  // unorm8_table's formula
  }
  blend_equations<F4>(s.blend[att], sc, s1, d, k, r);
  const I4 out = encode_unorm8_x4(r, bgra);
  std::memcpy(dst, &out, sizeof out);
}

}  // namespace mosaic::raster::detail
