// The fused vertex routine (compiler/shader_abi.h): which draws take it, and
// the call for a front-end task's vertices. It replaces fetch_vertices and
// the per-group shader calls for the common vertex input states (per-vertex
// bindings, 32-bit word and RGBA8 / BGRA8 UNORM formats) with one compiled
// function per state; the results are bit-identical to that path, which stays
// the reference and runs everything else. MOSAIC_FUSED=0 turns it off.
#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "raster/format_ids.h"
#include "raster/pass.h"

namespace mosaic::raster::detail {

static_assert(abi::kMaxFusedVertexBindings == kMaxVertexBindings && kMaxVertexAttributes <= abi::kMaxLocations);

bool fused_vertex_state(DrawContext& c) {
  const DrawState& s = c.state;
  if (!s.vertex.fused_vertex || !s.vertex.run_simd_group) return false;
  if (const char* e = std::getenv("MOSAIC_FUSED"); e && e[0] == '0') return false;
  abi::FusedVertexState& st = c.fused_vertex_state;
  st = abi::FusedVertexState{};
  st.simd_width = std::clamp<uint32_t>(s.vertex.simd_width, 1, abi::kMaxSimdWidth);
  // The attributes fetch_vertices fetches, in its order (the others leave
  // their inputs zero there, as the caller's zeroed rows do here).
  for (uint32_t a = 0; a < s.attribute_count && a < kMaxVertexAttributes; ++a) {
    const VertexAttribute& attr = s.attributes[a];
    if (attr.location * 4 + 4 > kMaxVaryingComponents || attr.binding >= kMaxVertexBindings) continue;
    const FormatInfo* fi = format_info(attr.format);
    const VertexBinding& b = s.bindings[attr.binding];
    if (!fi || b.per_instance) return false;  // per-instance elements: the C++ fetch
    abi::FusedAttribute& f = st.attributes[st.attribute_count++];
    f.slot = attr.location * 4;
    f.binding = attr.binding;
    f.offset = attr.offset;
    f.stride = b.stride;
    if (const uint32_t n = word_components(*fi)) {
      f.fetch = abi::FusedFetch::kWords;
      f.words = uint8_t(n);
    } else if (attr.format == fmt::R8G8B8A8_UNORM || attr.format == fmt::B8G8R8A8_UNORM) {
      f.fetch = attr.format == fmt::R8G8B8A8_UNORM ? abi::FusedFetch::kRGBA8Unorm : abi::FusedFetch::kBGRA8Unorm;
    } else {
      return false;  // packed, 8/16-bit, 64-bit, scaled, compressed: decode_texel's
    }
    const TexelValue zero = zero_texel(*fi);
    for (int k = 0; k < 4; ++k) f.fill[k] = zero.u[k];
  }
  return true;
}

const abi::FusedVertex* fused_vertex(const DrawContext& c) {
  if (!c.fused_vertex_asked.load(std::memory_order_acquire)) {
    c.fused_vertex.store(c.state.vertex.fused_vertex(c.state.vertex.stage, &c.fused_vertex_state),
                         std::memory_order_relaxed);
    c.fused_vertex_asked.store(true, std::memory_order_release);
  }
  return c.fused_vertex.load(std::memory_order_relaxed);
}

int run_vertices_fused(const abi::FusedVertex& routine, const DrawContext& ctx, const DrawCall& c, uint32_t instance,
                       const VertexGroups& g) {
  const DrawState& s = ctx.state;
  abi::FusedVertexArgs a;
  a.vertex_ids = g.vertex_ids;
  a.vertex_count = g.count;
  a.group_count = g.cap / g.width;
  for (uint32_t i = 0; i < kMaxVertexBindings; ++i) {
    a.buffers[i] = c.vertex_buffers[i];
    a.buffer_sizes[i] = c.vertex_buffers[i] ? c.vertex_buffer_sizes[i] : 0;
  }
  a.instance_index = c.first_instance + instance;
  a.base_vertex = c.index_buffer ? uint32_t(c.vertex_offset) : c.first;
  a.base_instance = c.first_instance;
  a.draw_index = c.draw_index;
  a.view_index = s.view_index;
  a.input_slots = g.inputs;
  a.input_rows = g.input_rows;
  a.output_slots = g.outputs;
  a.output_list = g.output_list;
  a.output_base = g.output_base;
  a.output_count = g.output_count;
  return routine.run(&routine, s.resources, &a);
}

}  // namespace mosaic::raster::detail
