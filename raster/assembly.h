// Primitive assembly (Vulkan "Primitive Topologies"): which vertex positions of
// the index/vertex stream form each primitive, with primitive restart.
#pragma once
#include <cstdint>

#include "raster/draw.h"

namespace mosaic::raster::detail {

struct AssembledPrim {
  uint32_t pos[3];     // stream positions (0 = DrawCall::first)
  uint8_t count;       // 1 point, 2 line, 3 triangle
  uint8_t provoking;   // index into pos
};

inline uint32_t restart_value(uint32_t index_size) {
  return index_size == 1 ? 0xffu : index_size == 2 ? 0xffffu : 0xffffffffu;
}

inline uint32_t read_index(const DrawCall& c, uint64_t pos) {
  const uint8_t* p = c.index_buffer + (uint64_t(c.first) + pos) * c.index_size;
  if (c.index_size == 1) return p[0];
  if (c.index_size == 2) return uint32_t(p[0]) | uint32_t(p[1]) << 8;
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// Positions per primitive step, used to size chunks.
inline uint32_t positions_per_primitive(Topology t) {
  return t == Topology::TriangleList ? 3 : t == Topology::LineList ? 2 : 1;
}

// Calls emit(prim) for every primitive whose last vertex lies in [p0, p1),
// given the position where the current restart segment starts (<= p0).
template <class Emit>
void assemble(Topology topo, bool last_provoking, const DrawCall& c, bool restart, uint32_t seg, uint32_t p0,
              uint32_t p1, Emit&& emit) {
  uint32_t rv = restart_value(c.index_size);
  for (uint32_t k = p0; k < p1; ++k) {
    if (restart && read_index(c, k) == rv) {
      seg = k + 1;
      continue;
    }
    uint32_t r = k - seg;
    AssembledPrim p{};
    switch (topo) {
      case Topology::PointList:
        p = {{k, 0, 0}, 1, 0};
        break;
      case Topology::LineList:
        if (r % 2 != 1) continue;
        p = {{k - 1, k, 0}, 2, uint8_t(last_provoking ? 1 : 0)};
        break;
      case Topology::LineStrip:
        if (r < 1) continue;
        p = {{k - 1, k, 0}, 2, uint8_t(last_provoking ? 1 : 0)};
        break;
      case Topology::TriangleList:
        if (r % 3 != 2) continue;
        p = {{k - 2, k - 1, k}, 3, uint8_t(last_provoking ? 2 : 0)};
        break;
      case Topology::TriangleStrip:
        if (r < 2) continue;
        // Primitive i: v_i, v_i+(1+i%2), v_i+(2-i%2); provoking v_i or v_i+2.
        if ((r - 2) % 2 == 0) p = {{k - 2, k - 1, k}, 3, uint8_t(last_provoking ? 2 : 0)};
        else p = {{k - 2, k, k - 1}, 3, uint8_t(last_provoking ? 1 : 0)};
        break;
      case Topology::TriangleFan:
        if (r < 2) continue;
        // Primitive i: v_i+1, v_i+2, v_0; provoking v_i+1 or v_i+2.
        p = {{k - 1, k, seg}, 3, uint8_t(last_provoking ? 1 : 0)};
        break;
    }
    emit(p);
  }
}

}  // namespace mosaic::raster::detail
