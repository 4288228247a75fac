// Vertex fetch: the attributes of a SIMD group's vertices, decoded through the
// format table (every vertex format works) into structure-of-arrays words.
// Reads past a binding's buffer (or from a null one) give zero with the
// format's missing G, B, A filled with (0, 0, 1), as robustBufferAccess2 and
// nullDescriptor require.
#include "raster/draw_internal.h"

namespace mosaic::raster::detail {

void fetch_vertices(const DrawState& s, const DrawCall& c, const uint32_t* vertex_ids, uint32_t instance,
                    uint32_t count, uint32_t* const* inputs, uint32_t input_components) {
  for (uint32_t a = 0; a < s.attribute_count; ++a) {
    const VertexAttribute& attr = s.attributes[a];
    if (attr.location * 4 + 4 > input_components || attr.binding >= kMaxVertexBindings) continue;
    const FormatInfo* fi = format_info(attr.format);
    uint32_t* out[4] = {inputs[attr.location * 4], inputs[attr.location * 4 + 1], inputs[attr.location * 4 + 2],
                        inputs[attr.location * 4 + 3]};
    const VertexBinding& b = s.bindings[attr.binding];
    const uint8_t* buf = c.vertex_buffers[attr.binding];
    uint64_t size = buf ? c.vertex_buffer_sizes[attr.binding] : 0;
    uint32_t bytes = fi ? fi->block_bytes : 0;
    // Per-instance attributes: the same element for the whole group.
    uint64_t inst_elem = b.divisor == 0 ? c.first_instance : uint64_t(c.first_instance) + instance / b.divisor;
    for (uint32_t i = 0; i < count; ++i) {
      uint64_t elem = b.per_instance ? inst_elem : vertex_ids[i];
      uint64_t off = elem * b.stride + attr.offset;
      TexelValue v;
      if (fi && bytes && off + bytes <= size) decode_texel(*fi, buf + off, &v);
      else if (fi) v = zero_texel(*fi);
      else v.u[0] = v.u[1] = v.u[2] = v.u[3] = 0;
      for (int k = 0; k < 4; ++k) out[k][i] = v.u[k];
    }
  }
}

}  // namespace mosaic::raster::detail
