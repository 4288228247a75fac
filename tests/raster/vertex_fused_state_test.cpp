// Which vertex input states the fused vertex routine takes
// (raster/vertex_fused.cpp: fused_vertex_state) and what it is told about
// them: per-vertex bindings with 32-bit word and 8-bit RGBA/BGRA UNORM
// formats, in the fetch's order, with the words an out-of-range element reads
// (zero, and (0, 0, 1) for a missing G, B, A: 1.0f or integer 1). Per-instance
// bindings and other formats keep the front end's own fetch.
#include <gtest/gtest.h>

#include <cstring>

#include "raster/draw_internal.h"
#include "raster/format_ids.h"


using namespace mosaic::raster;
using namespace mosaic::raster::detail;

namespace {

const mosaic::abi::FusedVertex* no_routine(const mosaic::abi::CompiledStage*, const mosaic::abi::FusedVertexState*) { return nullptr; }
int no_group(const mosaic::abi::CompiledStage*, const mosaic::abi::Resources*, mosaic::abi::SimdGroup*) { return 0; }

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

struct Ctx {
  DrawContext c;
  Ctx() {
    c.state.vertex.run_simd_group = &no_group;
    c.state.vertex.fused_vertex = &no_routine;
    c.state.vertex.simd_width = 16;
    c.state.bindings[0].stride = 36;
    c.state.bindings[2].stride = 12;
  }
  void add(uint32_t location, uint32_t binding, FormatId format, uint32_t offset) {
    c.state.attributes[c.state.attribute_count++] = VertexAttribute{location, binding, format, offset};
  }
};

}  // namespace

TEST(FusedVertexState, TakesWordAndUnorm8FormatsWithTheirFillWords) {
  Ctx x;
  x.add(0, 0, fmt::R32G32B32_SFLOAT, 0);
  x.add(3, 2, fmt::R32_UINT, 4);
  x.add(1, 0, fmt::B8G8R8A8_UNORM, 12);
  ASSERT_TRUE(fused_vertex_state(x.c));
  const mosaic::abi::FusedVertexState& st = x.c.fused_vertex_state;
  EXPECT_EQ(st.simd_width, 16u);
  ASSERT_EQ(st.attribute_count, 3u);
  const mosaic::abi::FusedAttribute& p = st.attributes[0];
  EXPECT_EQ(p.slot, 0u);
  EXPECT_EQ(p.binding, 0u);
  EXPECT_EQ(p.offset, 0u);
  EXPECT_EQ(p.stride, 36u);
  EXPECT_EQ(p.fetch, mosaic::abi::FusedFetch::kWords);
  EXPECT_EQ(p.words, 3u);
  EXPECT_EQ(p.fill[0], 0u);
  EXPECT_EQ(p.fill[2], 0u);
  EXPECT_EQ(p.fill[3], bits(1.0f));  // the missing A of a float format
  const mosaic::abi::FusedAttribute& u = st.attributes[1];
  EXPECT_EQ(u.slot, 12u);
  EXPECT_EQ(u.binding, 2u);
  EXPECT_EQ(u.offset, 4u);
  EXPECT_EQ(u.stride, 12u);
  EXPECT_EQ(u.words, 1u);
  EXPECT_EQ(u.fill[1], 0u);
  EXPECT_EQ(u.fill[3], 1u);  // integer 1 for an integer format
  const mosaic::abi::FusedAttribute& c = st.attributes[2];
  EXPECT_EQ(c.slot, 4u);
  EXPECT_EQ(c.fetch, mosaic::abi::FusedFetch::kBGRA8Unorm);
  for (uint32_t k = 0; k < 4; ++k) EXPECT_EQ(c.fill[k], 0u) << k;  // every component present: all zero
}

TEST(FusedVertexState, RefusesWhatTheFrontEndFetchesItself) {
  for (FormatId f : {fmt::R16G16_SFLOAT, fmt::R8G8B8A8_SNORM, fmt::A2B10G10R10_UNORM_PACK32, fmt::R64_SFLOAT}) {
    Ctx x;
    x.add(0, 0, fmt::R32G32B32A32_SFLOAT, 0);
    x.add(1, 0, f, 16);
    EXPECT_FALSE(fused_vertex_state(x.c)) << "format " << f;
  }
  Ctx inst;  // a per-instance binding
  inst.add(0, 0, fmt::R32G32B32A32_SFLOAT, 0);
  inst.add(1, 2, fmt::R32G32_SFLOAT, 0);
  inst.c.state.bindings[2].per_instance = true;
  EXPECT_FALSE(fused_vertex_state(inst.c));
  Ctx none;  // a backend without fused routines
  none.add(0, 0, fmt::R32G32B32A32_SFLOAT, 0);
  none.c.state.vertex.fused_vertex = nullptr;
  EXPECT_FALSE(fused_vertex_state(none.c));
  Ctx off;  // MOSAIC_FUSED=0
  off.add(0, 0, fmt::R32G32B32A32_SFLOAT, 0);
  setenv("MOSAIC_FUSED", "0", 1);
  EXPECT_FALSE(fused_vertex_state(off.c));
  unsetenv("MOSAIC_FUSED");
  EXPECT_TRUE(fused_vertex_state(off.c));
}
