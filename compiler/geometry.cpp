#include "compiler/geometry.h"

#include <cstddef>

namespace mosaic {

void geometry_emit(abi::GeometryOutput* g, uint32_t* const* outputs, uint32_t kind, uint32_t lane_count,
                   uint32_t mask) {
  if (!g) return;
  for (uint32_t l = 0; l < lane_count && l < abi::kMaxSimdWidth; ++l) {
    if (!((mask >> l) & 1u)) continue;
    if (kind != 0) {
      g->cut[l] = 1;
      continue;
    }
    const uint32_t v = g->count[l];
    if (v >= g->max_vertices) continue;  // beyond OutputVertices: undefined in the spec, dropped here
    const size_t at = size_t(l) * g->max_vertices + v;
    uint32_t* dst = g->vertices + at * g->slot_count;
    for (uint32_t k = 0; k < g->slot_count; ++k) {
      const uint32_t slot = g->slots[k];
      const uint32_t* src = slot < abi::kSlotCount && outputs ? outputs[slot] : nullptr;
      dst[k] = src ? src[l] : 0u;
    }
    g->strip_start[at] = v == 0 || g->cut[l];
    g->cut[l] = 0;
    g->count[l] = v + 1;
  }
}

}  // namespace mosaic
