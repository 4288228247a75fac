// vkCmdBlitImage for one region (Vulkan spec, "Image Copies With Scaling"): each
// destination texel centre is mapped into the source, u = s0 + (x + 0.5 - d0) *
// (s1 - s0) / (d1 - d0), and the source is sampled there with unnormalized
// coordinates and clamp-to-edge: Nearest takes floor(u), Linear the spec's
// linear filter around u - 0.5. Destination rows are processed in chunks of
// kChunk texels through a stack buffer of TexelValue.
#include <cmath>
#include <cstring>

#include "raster/bc_decode.h"
#include "raster/transfer.h"

namespace mosaic::raster {
namespace {

constexpr int kChunk = 64;

struct Axis {
  double origin_src, origin_dst, scale;  // u = origin_src + (x + 0.5 - origin_dst) * scale
  int32_t size;                          // source extent, for clamping
  int32_t lo, hi;                        // destination range [lo, hi)
  double map(int32_t x) const { return origin_src + (double(x) + 0.5 - origin_dst) * scale; }
};

Axis make_axis(int32_t s0, int32_t s1, int32_t d0, int32_t d1, uint32_t src_size) {
  Axis a;
  a.origin_src = s0;
  a.origin_dst = d0;
  a.scale = double(s1 - s0) / double(d1 - d0);
  a.size = int32_t(src_size);
  a.lo = d0 < d1 ? d0 : d1;
  a.hi = d0 < d1 ? d1 : d0;
  return a;
}

int32_t clamp_index(double v, int32_t size) {
  const double f = std::floor(v);
  if (f < 0.0) return 0;
  if (f >= double(size - 1)) return size - 1;
  return int32_t(f);
}

// Linear taps along one axis: indices i0, i1 (clamped) and the weight of i1.
struct Taps { int32_t i0, i1; float w; };
Taps linear_taps(double u, int32_t size) {
  const double t = u - 0.5;
  const double f = std::floor(t);
  Taps k;
  k.w = float(t - f);
  k.i0 = clamp_index(f, size);
  k.i1 = clamp_index(f + 1.0, size);
  return k;
}

// Converts between value kinds where source and destination differ (the spec
// forbids that between integer and float; this keeps it defined anyway).
void convert_kind(ValueKind from, ValueKind to, TexelValue* v) {
  if (from == to) return;
  for (int c = 0; c < 4; ++c) {
    if (from == ValueKind::Float) {
      const float f = v->f[c];
      if (to == ValueKind::Sint) v->i[c] = !(f == f) ? 0 : f <= -2147483648.0f ? INT32_MIN : f >= 2147483647.0f ? INT32_MAX : int32_t(f);
      else v->u[c] = !(f > 0.0f) ? 0 : f >= 4294967295.0f ? UINT32_MAX : uint32_t(f);
    } else if (to == ValueKind::Float) {
      v->f[c] = from == ValueKind::Sint ? float(v->i[c]) : float(v->u[c]);
    } else if (from == ValueKind::Sint) {
      v->u[c] = v->i[c] < 0 ? 0 : uint32_t(v->i[c]);
    } else {
      v->i[c] = v->u[c] > uint32_t(INT32_MAX) ? INT32_MAX : int32_t(v->u[c]);
    }
  }
}

void lerp(TexelValue* a, const TexelValue& b, float w) {
  for (int c = 0; c < 4; ++c) a->f[c] = a->f[c] * (1.0f - w) + b.f[c] * w;
}

}  // namespace

void blit(const Surface& src, const Offset3 src_box[2], uint32_t src_layer,
          const Surface& dst, const Offset3 dst_box[2], uint32_t dst_layer, Filter filter) {
  const FormatInfo* sf = format_info(src.format);
  const FormatInfo* df = format_info(dst.format);
  // Sources may be BC-compressed (BLIT_SRC, which textureCompressionBC requires):
  // each texel decoded from its block as the sampler does; destinations are not.
  const bool bc = sf && sf->compression == Compression::BC && bc_decodable(sf->id);
  if (!sf || !df || (sf->compression != Compression::None && !bc) || df->compression != Compression::None) return;
  if (dst_box[0].x == dst_box[1].x || dst_box[0].y == dst_box[1].y || dst_box[0].z == dst_box[1].z) return;
  const Axis ax = make_axis(src_box[0].x, src_box[1].x, dst_box[0].x, dst_box[1].x, src.width);
  const Axis ay = make_axis(src_box[0].y, src_box[1].y, dst_box[0].y, dst_box[1].y, src.height);
  const Axis az = make_axis(src_box[0].z, src_box[1].z, dst_box[0].z, dst_box[1].z, src.depth);
  const uint32_t sb = sf->block_bytes, db = df->block_bytes;
  const bool raw = filter == Filter::Nearest && sf->id == df->id && !bc;
  const bool linear = filter == Filter::Linear && sf->kind == ValueKind::Float;

  auto src_texel = [&](int32_t x, int32_t y, int32_t z) {
    return texel_address(src, sb, 1, 1, uint32_t(x), uint32_t(y), uint32_t(z), src_layer);
  };
  auto decode = [&](int32_t x, int32_t y, int32_t z, TexelValue* out) {
    if (bc) {
      const uint8_t* block = texel_address(src, sb, 4, 4, uint32_t(x), uint32_t(y), uint32_t(z), src_layer);
      decode_bc_texel(*sf, block, uint32_t(x) & 3u, uint32_t(y) & 3u, out);
    } else {
      decode_texel(*sf, src_texel(x, y, z), out);
    }
  };

  TexelValue buf[kChunk];
  int32_t ix[kChunk];
  Taps tx[kChunk];
  for (int32_t z = az.lo; z < az.hi; ++z) {
    const double w = az.map(z);
    for (int32_t y = ay.lo; y < ay.hi; ++y) {
      const double v = ay.map(y);
      uint8_t* drow = texel_address(dst, db, 1, 1, uint32_t(ax.lo), uint32_t(y), uint32_t(z), dst_layer);
      for (int32_t x0 = ax.lo; x0 < ax.hi; x0 += kChunk) {
        const int n = ax.hi - x0 < kChunk ? ax.hi - x0 : kChunk;
        uint8_t* d = drow + uint64_t(x0 - ax.lo) * db;
        if (!linear) {
          const int32_t j = clamp_index(v, src.height), k = clamp_index(w, src.depth);
          for (int i = 0; i < n; ++i) ix[i] = clamp_index(ax.map(x0 + i), src.width);
          if (raw) {
            // Same format, nearest: the exact bits move, no conversion.
            bool contiguous = true;
            for (int i = 1; i < n && contiguous; ++i) contiguous = ix[i] == ix[0] + i;
            if (contiguous) {
              std::memcpy(d, src_texel(ix[0], j, k), uint64_t(n) * sb);
            } else {
              for (int i = 0; i < n; ++i) std::memcpy(d + uint64_t(i) * db, src_texel(ix[i], j, k), sb);
            }
            continue;
          }
          for (int i = 0; i < n; ++i) decode(ix[i], j, k, &buf[i]);
        } else {
          const Taps ty = linear_taps(v, src.height), tz = linear_taps(w, src.depth);
          for (int i = 0; i < n; ++i) tx[i] = linear_taps(ax.map(x0 + i), src.width);
          for (int i = 0; i < n; ++i) {
            // Filter in x, then y, then z; a tap that clamps onto its neighbour is skipped.
            auto row = [&](int32_t yy, int32_t zz, TexelValue* out) {
              decode(tx[i].i0, yy, zz, out);
              if (tx[i].i1 != tx[i].i0) {
                TexelValue b;
                decode(tx[i].i1, yy, zz, &b);
                lerp(out, b, tx[i].w);
              }
            };
            auto plane = [&](int32_t zz, TexelValue* out) {
              row(ty.i0, zz, out);
              if (ty.i1 != ty.i0) {
                TexelValue b;
                row(ty.i1, zz, &b);
                lerp(out, b, ty.w);
              }
            };
            plane(tz.i0, &buf[i]);
            if (tz.i1 != tz.i0) {
              TexelValue b;
              plane(tz.i1, &b);
              lerp(&buf[i], b, tz.w);
            }
          }
        }
        for (int i = 0; i < n; ++i) {
          convert_kind(sf->kind, df->kind, &buf[i]);
          encode_texel(*df, buf[i], d + uint64_t(i) * db);
        }
      }
    }
  }
}

}  // namespace mosaic::raster
