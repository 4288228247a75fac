// Primitive assembly of triangle strips with adjacency (raster/assembly.h)
// against rows of the spec's table ("Triangle Strips With Adjacency") written
// out by hand in the geometry stage's order (1st, adjacent 1/2, 2nd, adjacent
// 2/3, 3rd, adjacent 3/1), with the provoking vertex (the 1st or the 3rd) in
// both modes, primitive restart, and a stream assembled in pieces.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "raster/assembly.h"

using namespace mosaic::raster;
using namespace mosaic::raster::detail;

namespace {

using Prim = std::array<uint32_t, 6>;

// Assembles positions [p0, p1) of `c` (segment starting at `seg`); per
// primitive its six positions (mapped through the indices when indexed) and
// its provoking vertex.
void assemble_range(const DrawCall& c, bool restart, bool last, uint32_t seg, uint32_t p0, uint32_t p1,
                    std::vector<Prim>& prims, std::vector<uint32_t>& provoking) {
  assemble(Topology::TriangleStripWithAdjacency, last, c, restart, seg, p0, p1, [&](const AssembledPrim& p) {
    ASSERT_EQ(p.count, 6);
    Prim q;
    for (int i = 0; i < 6; ++i) q[i] = c.index_buffer ? read_index(c, p.pos[i]) : p.pos[i];
    prims.push_back(q);
    provoking.push_back(c.index_buffer ? read_index(c, p.pos[p.provoking]) : p.pos[p.provoking]);
  });
}

DrawCall non_indexed(uint32_t n) {
  DrawCall c;
  c.count = n;
  return c;
}

}  // namespace

TEST(StripAdjacencyAssembly, TableRowsAndProvokingVertex) {
  struct Case {
    uint32_t n;
    std::vector<Prim> want;
  };
  const Case cases[] = {
      {4, {}},
      {5, {}},
      {6, {{0, 1, 2, 5, 4, 3}}},                                       // only
      {7, {{0, 1, 2, 5, 4, 3}}},                                       // only (vertex 6 unused)
      {9, {{0, 1, 2, 6, 4, 3}, {4, 0, 2, 5, 6, 7}}},                   // first; last, odd
      {10, {{0, 1, 2, 6, 4, 3}, {4, 0, 2, 5, 6, 8}, {4, 2, 6, 9, 8, 7}}},  // first; middle, odd; last, even
      {12, {{0, 1, 2, 6, 4, 3}, {4, 0, 2, 5, 6, 8}, {4, 2, 6, 10, 8, 7}, {8, 4, 6, 9, 10, 11}}},  // ... middle, even; last, odd
  };
  for (const Case& k : cases)
    for (bool last : {false, true}) {
      std::vector<Prim> got;
      std::vector<uint32_t> pv;
      assemble_range(non_indexed(k.n), false, last, 0, 0, k.n, got, pv);
      EXPECT_EQ(got, k.want) << "n = " << k.n;
      for (size_t i = 0; i < got.size() && i < pv.size(); ++i)
        EXPECT_EQ(pv[i], last ? k.want[i][4] : k.want[i][0]) << "n = " << k.n << " primitive " << i;
    }
}

TEST(StripAdjacencyAssembly, RestartAndPieces) {
  // Indices 100.. for a strip of 6, a restart, a strip of 9; assembled whole
  // and in pieces of every split point (the segment start carried over).
  std::vector<uint32_t> idx;
  for (uint32_t k = 0; k < 6; ++k) idx.push_back(100 + k);
  idx.push_back(0xffffffffu);
  for (uint32_t k = 0; k < 9; ++k) idx.push_back(200 + k);
  DrawCall c;
  c.index_buffer = reinterpret_cast<const uint8_t*>(idx.data());
  c.index_size = 4;
  c.count = uint32_t(idx.size());
  const std::vector<Prim> want = {{100, 101, 102, 105, 104, 103}, {200, 201, 202, 206, 204, 203},
                                  {204, 200, 202, 205, 206, 207}};
  std::vector<Prim> got;
  std::vector<uint32_t> pv;
  assemble_range(c, true, false, 0, 0, c.count, got, pv);
  EXPECT_EQ(got, want);
  for (uint32_t split = 1; split < c.count; ++split) {
    got.clear();
    uint32_t seg = 0;
    for (uint32_t k = 0; k < split; ++k)
      if (idx[k] == 0xffffffffu) seg = k + 1;
    assemble_range(c, true, false, 0, 0, split, got, pv);
    assemble_range(c, true, false, seg, split, c.count, got, pv);
    EXPECT_EQ(got, want) << "split at " << split;
  }
}
