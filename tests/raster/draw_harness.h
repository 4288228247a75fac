// Test scaffolding for the tiled renderer: C++ "shaders" with the SIMD-group
// ABI, vertex buffers of vec4 positions (+ vec4 attributes), and a scene
// builder that fills DrawState / DrawCall / RenderTarget.
#pragma once
#include <cstring>
#include <memory>
#include <vector>

#include "raster/draw.h"
#include "raster/format_ids.h"
#include "test_image.h"

namespace mosaic::raster::test {

// What the test shaders do; passed as the opaque CompiledStage.
struct TestStage {
  enum Kind {
    kPassThrough,  // vertex: location 0 -> position, locations 1.. -> varyings
    kVaryings,     // fragment: output 0 = varyings 0..3
    kConstant,     // fragment: output 0 = color (as words)
    kDiscardLeft,  // fragment: like kVaryings, but kills lanes whose frag_coord.x < discard_x
    kFragDepth,    // fragment: kVaryings, and frag_depth = varying 0
    kFragCoord,    // fragment: output 0 = frag_coord
  } kind = kPassThrough;
  uint32_t varyings = 4;
  uint32_t color[4] = {};
  float discard_x = 0;
  uint32_t outputs = 1;  // colour locations written
};

inline const TestStage* ts(const abi::CompiledStage* s) { return reinterpret_cast<const TestStage*>(s); }

inline int test_vertex(const abi::CompiledStage* st, const abi::Resources*, abi::SimdGroup* g) {
  const TestStage& t = *ts(st);
  for (uint32_t l = 0; l < g->lane_count; ++l) {
    if (!((g->exec_mask >> l) & 1)) continue;
    for (int k = 0; k < 4; ++k) g->outputs[abi::kSlotPosition + k][l] = g->inputs[k][l];
    for (uint32_t c = 0; c < t.varyings; ++c) g->outputs[c][l] = g->inputs[4 + c][l];
  }
  return 0;
}

inline int test_fragment(const abi::CompiledStage* st, const abi::Resources*, abi::SimdGroup* g) {
  const TestStage& t = *ts(st);
  for (uint32_t l = 0; l < g->lane_count; ++l) {
    if (!((g->exec_mask >> l) & 1)) continue;
    for (uint32_t o = 0; o < t.outputs; ++o)
      for (int c = 0; c < 4; ++c) {
        uint32_t v = 0;
        switch (t.kind) {
          case TestStage::kConstant: v = t.color[c]; break;
          case TestStage::kFragCoord: std::memcpy(&v, &g->frag_coord[c][l], 4); break;
          default: v = g->inputs[c][l]; break;
        }
        g->outputs[o * 4 + c][l] = v;
      }
    if (t.kind == TestStage::kDiscardLeft && g->frag_coord[0][l] < t.discard_x) g->killed_mask |= 1u << l;
    if (t.kind == TestStage::kFragDepth) g->outputs[abi::kSlotFragDepth][l] = g->inputs[0][l];
  }
  return 0;
}

inline uint32_t fbits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline float bitsf(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

struct Vtx {
  float pos[4];
  float attr[4];
};

// A draw with its own vertex (and index) memory.
struct TestDraw {
  TestStage vs, fs;
  DrawState state;
  DrawCall call;
  std::vector<Vtx> verts;
  std::vector<uint32_t> indices;

  explicit TestDraw(uint32_t width, uint32_t height) {
    vs.kind = TestStage::kPassThrough;
    fs.kind = TestStage::kVaryings;
    state.vertex = abi::StageEntry{reinterpret_cast<const abi::CompiledStage*>(&vs), 8, nullptr, test_vertex};
    state.fragment = abi::StageEntry{reinterpret_cast<const abi::CompiledStage*>(&fs), 8, nullptr, test_fragment};
    state.interface.varying_count = 4;
    state.interface.color_outputs = 1;
    state.binding_count = 1;
    state.bindings[0].stride = sizeof(Vtx);
    state.attribute_count = 2;
    state.attributes[0] = VertexAttribute{0, 0, fmt::R32G32B32A32_SFLOAT, 0};
    state.attributes[1] = VertexAttribute{1, 0, fmt::R32G32B32A32_SFLOAT, 16};
    state.viewports[0] = Viewport{0, 0, float(width), float(height), 0, 1};
    state.scissors[0] = Rect{0, 0, width, height};
  }
  // Vertex at framebuffer position (x, y) in pixels (exact when x*256 is an
  // integer and the viewport width/height are powers of two), depth z, w.
  void add(double x, double y, float z, float w, float a0 = 0, float a1 = 0, float a2 = 0, float a3 = 1) {
    const Viewport& vp = state.viewports[0];
    float nx = float((x - vp.x) / vp.width * 2.0 - 1.0), ny = float((y - vp.y) / vp.height * 2.0 - 1.0);
    verts.push_back(Vtx{{nx * w, ny * w, z * w, w}, {a0, a1, a2, a3}});
  }
  void add_clip(float x, float y, float z, float w, float a0 = 0, float a1 = 0, float a2 = 0, float a3 = 1) {
    verts.push_back(Vtx{{x, y, z, w}, {a0, a1, a2, a3}});
  }
  // Finalises the DrawCall (call before drawing; the vectors must not change afterwards).
  DrawCall& finish() {
    call.vertex_buffers[0] = reinterpret_cast<const uint8_t*>(verts.data());
    call.vertex_buffer_sizes[0] = verts.size() * sizeof(Vtx);
    if (!indices.empty()) {
      call.index_buffer = reinterpret_cast<const uint8_t*>(indices.data());
      call.index_size = 4;
      call.count = uint32_t(indices.size());
    } else {
      call.count = uint32_t(verts.size());
    }
    return call;
  }
};

// A colour (+ optional depth/stencil) target.
struct TestTarget {
  std::unique_ptr<TestImage> color, depth, stencil, resolve;
  RenderTarget rt;
  TestTarget(FormatId cf, uint32_t w, uint32_t h, FormatId df = 0, bool stencil_plane = false, uint32_t samples = 1) {
    rt.area_width = w;
    rt.area_height = h;
    rt.samples = samples;
    if (cf) {
      color = std::make_unique<TestImage>(cf, w, h, 1, 1, samples, 0);
      rt.color_count = 1;
      rt.color[0].surface = color->s;
      rt.color[0].load = LoadOp::Load;
    }
    if (df) {
      depth = std::make_unique<TestImage>(df, w, h, 1, 1, samples, 0);
      rt.depth.surface = depth->s;
      rt.depth.load = LoadOp::Clear;
    }
    if (stencil_plane) {
      stencil = std::make_unique<TestImage>(fmt::S8_UINT, w, h, 1, 1, samples, 0);
      rt.stencil.surface = stencil->s;
      rt.stencil.load = LoadOp::Clear;
    }
  }
  void add_resolve() {
    resolve = std::make_unique<TestImage>(rt.color[0].surface.format, color->s.width, color->s.height, 1, 1, 1, 0);
    rt.color[0].resolve = resolve->s;
  }
  uint32_t u32(uint32_t x, uint32_t y, uint32_t s = 0) {
    uint32_t v;
    std::memcpy(&v, color->at(x, y, 0, 0, s), 4);
    return v;
  }
  float f32(uint32_t x, uint32_t y, uint32_t s = 0) { return bitsf(u32(x, y, s)); }
  TexelValue texel(uint32_t x, uint32_t y, uint32_t s = 0) {
    TexelValue v;
    decode_texel(*color->f, color->at(x, y, 0, 0, s), &v);
    return v;
  }
};

// Renders draws into a target in one pass (with a Renderer kept per pool:
// passes reuse its memory, as the ICD's would).
inline RenderStats render(ThreadPool& pool, TestTarget& t, std::vector<TestDraw*> draws) {
  static thread_local ThreadPool* last_pool = nullptr;
  static thread_local std::unique_ptr<Renderer> r;
  if (!r || last_pool != &pool) {
    r.reset();
    r = std::make_unique<Renderer>(pool);
    last_pool = &pool;
  }
  r->begin(t.rt);
  for (TestDraw* d : draws) r->draw(d->state, d->finish());
  r->end();
  return r->stats();
}

}  // namespace mosaic::raster::test
