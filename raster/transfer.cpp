// Copies, fills and resolves: whole rows of texel blocks are moved with memmove /
// memcpy; only resolves decode texels, a row chunk at a time into a stack buffer.
#include "raster/transfer.h"

#include <algorithm>
#include <cstring>

#include "raster/format_ids.h"
#include "raster/srgb.h"

namespace mosaic::raster {
namespace {

uint32_t div_up(uint32_t a, uint32_t b) { return (a + b - 1) / b; }

uint8_t* block_address(const Surface& s, uint32_t bytes, uint32_t bx, uint32_t by, uint32_t z, uint32_t layer) {
  return s.base + layer * s.layer_pitch + z * s.slice_pitch + by * s.row_pitch +
         uint64_t(bx) * s.samples * bytes;
}

// One row of 8-bit RGBA/BGRA texels, UNORM or sRGB, resolved into the same
// format: what the generic loop below computes (decode_texel's float(c) / 255
// or sRGB table per channel, summed in sample order, scaled by 1/n, encoded
// with encode_texel's rounding), four channels at a time without the per-texel
// format dispatch. Byte order does not matter: source and destination share it.
template <bool kSrgb>
void resolve_row_8888(const uint8_t* s, uint8_t* d, uint32_t width, uint32_t n, uint32_t dst_step, float inv_n) {
  typedef float F4 __attribute__((vector_size(16)));
  typedef double D4 __attribute__((vector_size(32)));
  typedef int32_t I4 __attribute__((vector_size(16)));
  typedef uint8_t B4 __attribute__((vector_size(4)));
  const F4 zero = F4{} + 0.0f, one = F4{} + 1.0f;
  for (uint32_t x = 0; x < width; ++x, s += 4 * n, d += dst_step) {
    F4 sum = zero;
    for (uint32_t i = 0; i < n; ++i) {
      B4 t;
      std::memcpy(&t, s + 4 * i, 4);
      F4 v = __builtin_convertvector(__builtin_convertvector(t, I4), F4) / 255.0f;
      if (kSrgb) v = F4{srgb8_to_linear(t[0]), srgb8_to_linear(t[1]), srgb8_to_linear(t[2]), v[3]};
      sum += v;
    }
    sum *= inv_n;
    // UNORM: 0 below or at 0 (and NaN), 255 at 1 and above, else floor(x * 255 + 0.5) in double.
    const F4 c = sum > zero ? (sum < one ? sum : one) : zero;
    B4 out = __builtin_convertvector(__builtin_convertvector(__builtin_convertvector(c, D4) * 255.0 + 0.5, I4), B4);
    if (kSrgb)
      for (int k = 0; k < 3; ++k) out[k] = linear_to_srgb8(sum[k]);
    std::memcpy(d, &out, 4);
  }
}

}  // namespace

void copy_texels(const Surface& src, Offset3 src_offset, uint32_t src_layer,
                 const Surface& dst, Offset3 dst_offset, uint32_t dst_layer,
                 Extent3 extent, uint32_t layer_count) {
  const FormatInfo* sf = format_info(src.format);
  const FormatInfo* df = format_info(dst.format);
  if (!sf || !df) return;
  // The extent is in source texels (spec: copies between compressed and
  // uncompressed formats); both sides move the same number of blocks.
  const uint32_t bytes = sf->block_bytes;
  const uint32_t nbx = div_up(extent.width, sf->block_width);
  const uint32_t nby = div_up(extent.height, sf->block_height);
  const uint32_t nbz = div_up(extent.depth, sf->block_depth);
  const uint32_t sbx = uint32_t(src_offset.x) / sf->block_width, sby = uint32_t(src_offset.y) / sf->block_height;
  const uint32_t dbx = uint32_t(dst_offset.x) / df->block_width, dby = uint32_t(dst_offset.y) / df->block_height;
  const uint32_t sz = uint32_t(src_offset.z) / sf->block_depth, dz = uint32_t(dst_offset.z) / df->block_depth;
  const uint64_t row_bytes = uint64_t(nbx) * src.samples * bytes;
  // Whole rows on both sides with tight pitches: one move per slice.
  const bool slices = src.row_pitch == row_bytes && dst.row_pitch == row_bytes;
  for (uint32_t l = 0; l < layer_count; ++l)
    for (uint32_t z = 0; z < nbz; ++z) {
      if (slices) {
        std::memmove(block_address(dst, bytes, dbx, dby, dz + z, dst_layer + l),
                     block_address(src, bytes, sbx, sby, sz + z, src_layer + l), row_bytes * nby);
        continue;
      }
      for (uint32_t y = 0; y < nby; ++y)
        // memmove: a copy within one image may share memory pages between regions.
        std::memmove(block_address(dst, bytes, dbx, dby + y, dz + z, dst_layer + l),
                     block_address(src, bytes, sbx, sby + y, sz + z, src_layer + l), row_bytes);
    }
}

void fill_texels(const Surface& dst, Offset3 offset, Extent3 extent,
                 uint32_t base_layer, uint32_t layer_count, const void* block) {
  const FormatInfo* f = format_info(dst.format);
  if (!f || extent.width == 0 || extent.height == 0 || extent.depth == 0 || layer_count == 0) return;
  const uint32_t bytes = f->block_bytes;
  const uint32_t bx = uint32_t(offset.x) / f->block_width, by = uint32_t(offset.y) / f->block_height;
  const uint32_t nbx = div_up(extent.width, f->block_width), nby = div_up(extent.height, f->block_height);
  const uint64_t row_blocks = uint64_t(nbx) * dst.samples;
  const uint64_t row_bytes = row_blocks * bytes;
  // Build the first row block by block, then copy it to every other row.
  uint8_t* first = block_address(dst, bytes, bx, by, uint32_t(offset.z), base_layer);
  for (uint64_t i = 0; i < row_blocks; ++i) std::memcpy(first + i * bytes, block, bytes);
  for (uint32_t l = 0; l < layer_count; ++l)
    for (uint32_t z = 0; z < extent.depth; ++z)
      for (uint32_t y = 0; y < nby; ++y) {
        uint8_t* row = block_address(dst, bytes, bx, by + y, uint32_t(offset.z) + z, base_layer + l);
        if (row != first) std::memcpy(row, first, row_bytes);
      }
}

void resolve(const Surface& src, Offset3 src_offset, uint32_t src_layer,
             const Surface& dst, Offset3 dst_offset, uint32_t dst_layer,
             Extent3 extent, uint32_t layer_count) {
  const FormatInfo* sf = format_info(src.format);
  const FormatInfo* df = format_info(dst.format);
  if (!sf || !df || sf->compression != Compression::None) return;
  const uint32_t sb = sf->block_bytes, db = df->block_bytes, n = src.samples;
  const bool average = sf->kind == ValueKind::Float && n > 1;
  const float inv_n = 1.0f / float(n);
  const bool srgb = sf->id == fmt::R8G8B8A8_SRGB || sf->id == fmt::B8G8R8A8_SRGB;
  const bool fast_8888 = average && sf->id == df->id &&
                         (srgb || sf->id == fmt::R8G8B8A8_UNORM || sf->id == fmt::B8G8R8A8_UNORM);
  for (uint32_t l = 0; l < layer_count; ++l)
    for (uint32_t z = 0; z < extent.depth; ++z)
      for (uint32_t y = 0; y < extent.height; ++y) {
        const uint8_t* s = texel_address(src, sb, 1, 1, uint32_t(src_offset.x), uint32_t(src_offset.y) + y,
                                         uint32_t(src_offset.z) + z, src_layer + l);
        uint8_t* d = texel_address(dst, db, 1, 1, uint32_t(dst_offset.x), uint32_t(dst_offset.y) + y,
                                   uint32_t(dst_offset.z) + z, dst_layer + l);
        if (fast_8888) {
          if (srgb) resolve_row_8888<true>(s, d, extent.width, n, db * dst.samples, inv_n);
          else resolve_row_8888<false>(s, d, extent.width, n, db * dst.samples, inv_n);
          continue;
        }
        for (uint32_t x = 0; x < extent.width; ++x, s += uint64_t(sb) * n, d += uint64_t(db) * dst.samples) {
          if (!average) {
            // Integer formats take sample 0 (spec); so does a single-sample source.
            std::memcpy(d, s, std::min(sb, db));
            continue;
          }
          TexelValue sum{}, t;
          sum.f[0] = sum.f[1] = sum.f[2] = sum.f[3] = 0.0f;
          for (uint32_t i = 0; i < n; ++i) {
            decode_texel(*sf, s + uint64_t(i) * sb, &t);
            for (int c = 0; c < 4; ++c) sum.f[c] += t.f[c];
          }
          for (int c = 0; c < 4; ++c) sum.f[c] *= inv_n;
          encode_texel(*df, sum, d);
        }
      }
}

}  // namespace mosaic::raster
