// Vertex fetch: the attributes of a task's vertices into the vertex shader's
// structure-of-arrays input words. Each attribute is planned once per call
// (not per vertex): formats whose components are 32-bit words in R, G, B, A
// order (R32..R32G32B32A32 SFLOAT / UINT / SINT, the common vertex formats)
// are plain word copies (decode_texel leaves their bits as they are), with
// the defaults of the components they lack filled in a loop of their own;
// every other format goes through decode_texel (the format table covers them
// all). Reads past a binding's buffer (or from a null one) give zero_texel:
// zero with the format's missing G, B, A filled with (0, 0, 1), as
// robustBufferAccess2 and nullDescriptor require.
#include <cstring>

#include "raster/draw_internal.h"

namespace mosaic::raster::detail {

// Components read as words: the count n when the format is n 32-bit
// non-packed components R, G, B, A at byte offsets 0, 4, 8, 12 that decode
// to their own bits; 0 otherwise.
uint32_t word_components(const FormatInfo& f) {
  if (f.packed_bits || f.compression != Compression::None || f.block_bytes != 4u * f.component_count) return 0;
  for (uint32_t k = 0; k < f.component_count; ++k) {
    const FormatComponent& c = f.components[k];
    const bool word = c.type == NumericType::Sfloat || c.type == NumericType::Uint || c.type == NumericType::Sint;
    if (!word || c.bits != 32 || c.bit_offset != 32 * k || uint32_t(c.channel) != k) return 0;
  }
  return f.component_count;
}

void fetch_vertices(const DrawState& s, const DrawCall& c, const uint32_t* vertex_ids, uint32_t instance,
                    uint32_t count, uint32_t* const* inputs, uint32_t input_components) {
  for (uint32_t a = 0; a < s.attribute_count; ++a) {
    const VertexAttribute& attr = s.attributes[a];
    if (attr.location * 4 + 4 > input_components || attr.binding >= kMaxVertexBindings) continue;
    const FormatInfo* fi = format_info(attr.format);
    uint32_t* out[4] = {inputs[attr.location * 4], inputs[attr.location * 4 + 1], inputs[attr.location * 4 + 2],
                        inputs[attr.location * 4 + 3]};
    if (!fi) {
      for (int k = 0; k < 4; ++k) std::memset(out[k], 0, size_t(count) * 4);
      continue;
    }
    const VertexBinding& b = s.bindings[attr.binding];
    const uint8_t* buf = c.vertex_buffers[attr.binding];
    const uint64_t size = buf ? c.vertex_buffer_sizes[attr.binding] : 0;
    const uint32_t bytes = fi->block_bytes;
    const TexelValue zero = zero_texel(*fi);
    // Per-instance attributes: the same element for the whole group.
    const uint64_t inst_elem = b.divisor == 0 ? c.first_instance : uint64_t(c.first_instance) + instance / b.divisor;
    auto offset_of = [&](uint32_t i) { return (b.per_instance ? inst_elem : vertex_ids[i]) * b.stride + attr.offset; };
    auto in_range = [&](uint64_t off) { return bytes && off + bytes <= size; };
    const uint32_t n = word_components(*fi);
    if (n == 0) {
      for (uint32_t i = 0; i < count; ++i) {
        const uint64_t off = offset_of(i);
        TexelValue v = zero;
        if (in_range(off)) decode_texel(*fi, buf + off, &v);
        for (int k = 0; k < 4; ++k) out[k][i] = v.u[k];
      }
      continue;
    }
    // Word formats: the components the format has are its words, the others
    // its defaults, which zero_texel holds too (it zeroes only a present A).
    for (uint32_t k = n; k < 4; ++k)
      for (uint32_t i = 0; i < count; ++i) out[k][i] = zero.u[k];
    for (uint32_t i = 0; i < count; ++i) {
      const uint64_t off = offset_of(i);
      if (in_range(off)) {
        const uint8_t* src = buf + off;
        for (uint32_t k = 0; k < n; ++k) std::memcpy(&out[k][i], src + 4 * k, 4);
      } else {
        for (uint32_t k = 0; k < n; ++k) out[k][i] = zero.u[k];
      }
    }
  }
}

}  // namespace mosaic::raster::detail
