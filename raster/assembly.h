// Primitive assembly (Vulkan "Primitive Topologies"): which vertex positions of
// the index/vertex stream form each primitive, with primitive restart.
#pragma once
#include <cstdint>

#include "raster/draw.h"

namespace mosaic::raster::detail {

constexpr uint32_t kMaxPrimVertices = 6;  // triangles with adjacency (geometry input)

struct AssembledPrim {
  uint32_t pos[kMaxPrimVertices];  // stream positions (0 = DrawCall::first)
  uint8_t count;       // 1 point, 2 line, 3 triangle; 4 / 6: lines / triangles with adjacency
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
  switch (t) {
    case Topology::TriangleList: return 3;
    case Topology::LineList: return 2;
    case Topology::LineListWithAdjacency: return 4;
    case Topology::TriangleListWithAdjacency: return 6;
    case Topology::TriangleStripWithAdjacency: return 2;
    default: return 1;
  }
}

// Triangle strips with adjacency (spec "Triangle Strips With Adjacency"):
// primitive i of a strip is completed by relative position 2i + 5 and is the
// last one unless position 2i + 7 exists (`more`: positions k + 1 and k + 2
// are in the same segment). In the geometry stage's order (v0, adj 0-1, v1,
// adj 1-2, v2, adj 2-0), relative to b = 2i, the spec's table reads
//   even i: b, first ? 1 : b-2, b+2, last ? b+5 : b+6, b+4, b+3
//   odd i:  b+2, b-2, b, b+3, b+4, last ? b+5 : b+6
// (so a strip of 6 or 7 vertices is the "only" row: 0 1 2 5 4 3). The
// provoking vertex is the first or last of v0, v1, v2.
inline bool strip_adjacency_at(bool last_provoking, uint32_t k, uint32_t seg, bool more, AssembledPrim& p) {
  const uint32_t r = k - seg;
  if (r < 5 || r % 2 == 0) return false;
  const uint32_t i = (r - 5) / 2, b = seg + 2 * i;
  const bool first = i == 0, last = !more;
  if (i % 2 == 0) p = {{b, first ? b + 1 : b - 2, b + 2, last ? b + 5 : b + 6, b + 4, b + 3}, 6, 0};
  else p = {{b + 2, b - 2, b, b + 3, b + 4, last ? b + 5 : b + 6}, 6, 0};
  p.provoking = uint8_t(last_provoking ? 4 : 0);
  return true;
}

// The primitive that position k completes, in a restart segment (or geometry
// output strip) that began at position seg; false when k completes none.
// `more` only matters for triangle strips with adjacency (strip_adjacency_at).
inline bool primitive_at(Topology topo, bool last_provoking, uint32_t k, uint32_t seg, AssembledPrim& p,
                         bool more = false) {
  uint32_t r = k - seg;
  switch (topo) {
    case Topology::PointList:
      p = {{k}, 1, 0};
      return true;
    case Topology::LineList:
      if (r % 2 != 1) return false;
      p = {{k - 1, k}, 2, uint8_t(last_provoking ? 1 : 0)};
      return true;
    case Topology::LineStrip:
      if (r < 1) return false;
      p = {{k - 1, k}, 2, uint8_t(last_provoking ? 1 : 0)};
      return true;
    case Topology::TriangleList:
      if (r % 3 != 2) return false;
      p = {{k - 2, k - 1, k}, 3, uint8_t(last_provoking ? 2 : 0)};
      return true;
    case Topology::TriangleStrip:
      if (r < 2) return false;
      // Primitive i: v_i, v_i+(1+i%2), v_i+(2-i%2); provoking v_i or v_i+2.
      if ((r - 2) % 2 == 0) p = {{k - 2, k - 1, k}, 3, uint8_t(last_provoking ? 2 : 0)};
      else p = {{k - 2, k, k - 1}, 3, uint8_t(last_provoking ? 1 : 0)};
      return true;
    case Topology::TriangleFan:
      if (r < 2) return false;
      // Primitive i: v_i+1, v_i+2, v_0; provoking v_i+1 or v_i+2.
      p = {{k - 1, k, seg}, 3, uint8_t(last_provoking ? 1 : 0)};
      return true;
    // Adjacency: the geometry stage sees every vertex in stream order
    // (lines: v1-v2 with neighbours v0, v3; triangles: v0, v2, v4 with v1, v3, v5).
    case Topology::LineListWithAdjacency:
      if (r % 4 != 3) return false;
      p = {{k - 3, k - 2, k - 1, k}, 4, uint8_t(last_provoking ? 2 : 1)};
      return true;
    case Topology::LineStripWithAdjacency:
      if (r < 3) return false;
      p = {{k - 3, k - 2, k - 1, k}, 4, uint8_t(last_provoking ? 2 : 1)};
      return true;
    case Topology::TriangleListWithAdjacency:
      if (r % 6 != 5) return false;
      p = {{k - 5, k - 4, k - 3, k - 2, k - 1, k}, 6, uint8_t(last_provoking ? 4 : 0)};
      return true;
    case Topology::TriangleStripWithAdjacency:
      return strip_adjacency_at(last_provoking, k, seg, more, p);
    case Topology::PatchList:  // patches are gathered by the front end, not assembled
      return false;
  }
  return false;
}

// Without a geometry stage an adjacency primitive is drawn as its main line
// (v1, v2) or triangle (v0, v2, v4); the adjacent vertices are only a geometry
// shader's inputs. Compacts `slots` (one per pos) the same way.
inline AssembledPrim main_primitive(const AssembledPrim& a, uint32_t* slots) {
  AssembledPrim m{};
  const uint32_t step = a.count == 4 ? 1 : 2, first = a.count == 4 ? 1 : 0;
  m.count = a.count == 4 ? 2 : 3;
  for (uint32_t i = 0; i < m.count; ++i) {
    m.pos[i] = a.pos[first + i * step];
    slots[i] = slots[first + i * step];
  }
  m.provoking = uint8_t((a.provoking - first) / step);
  return m;
}

// Calls emit(prim) for every primitive completed by a position in [p0, p1),
// given the position where the current restart segment starts (<= p0). A
// triangle strip with adjacency looks up to two positions past p1 (the
// primitive's last vertex may be k + 1).
template <class Emit>
void assemble(Topology topo, bool last_provoking, const DrawCall& c, bool restart, uint32_t seg, uint32_t p0,
              uint32_t p1, Emit&& emit) {
  if (topo == Topology::TriangleList && !restart) {
    // The common case without the per-position tests: the positions k with
    // (k - seg) % 3 == 2, each completing {k - 2, k - 1, k}.
    const uint8_t provoking = uint8_t(last_provoking ? 2 : 0);
    for (uint32_t k = p0 + (2 + 3 - (p0 - seg) % 3) % 3; k < p1; k += 3) emit(AssembledPrim{{k - 2, k - 1, k}, 3, provoking});
    return;
  }
  uint32_t rv = restart_value(c.index_size);
  auto in_segment = [&](uint32_t k) { return k < c.count && !(restart && read_index(c, k) == rv); };
  for (uint32_t k = p0; k < p1; ++k) {
    if (restart && read_index(c, k) == rv) {
      seg = k + 1;
      continue;
    }
    AssembledPrim p{};
    const bool more = topo == Topology::TriangleStripWithAdjacency && in_segment(k + 1) && in_segment(k + 2);
    if (!primitive_at(topo, last_provoking, k, seg, p, more)) continue;
    emit(p);
  }
}

}  // namespace mosaic::raster::detail
