// The fused fragment routine (compiler/shader_abi.h): which draws take it, and
// the call for the live quads of one primitive. It replaces shade_quads'
// per-group loop for the common case (one sample, RGBA8/BGRA8 UNORM
// attachments written whole, blended or not, early or no depth tests) with one
// compiled function per state; the results are bit-identical to that loop,
// which stays the reference and runs everything else. MOSAIC_FUSED=0 turns it off.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstddef>
#include <cstring>

#include "raster/format_ids.h"
#include "raster/tile.h"

namespace mosaic::raster::detail {

static_assert(abi::kMaxFusedTargets == kMaxColorAttachments && abi::kMaxFusedInputs == kMaxVaryingComponents);
static_assert(uint8_t(Interpolation::Flat) == uint8_t(abi::FusedInterpolation::kFlat) &&
              uint8_t(Interpolation::NoPerspective) == uint8_t(abi::FusedInterpolation::kNoPerspective));
static_assert(kSubPixel == 256 && kCenter.x == 128 && kCenter.y == 128);  // the ABI's fixed point, at pixel centres
static_assert(uint8_t(BlendFactor::SrcAlphaSaturate) == 14 && uint8_t(BlendOp::Max) == 4);  // Vulkan's numbering
static_assert(uint8_t(CompareOp::Never) == 0 && uint8_t(CompareOp::Always) == 7);

bool fused_fragment_state(DrawContext& c, const ColorTarget* targets, FormatId depth_fmt, bool has_stencil) {
  const DrawState& s = c.state;
  const ShaderInterface& in = s.interface;
  if (!c.run_fragment_shader || !s.fragment.fused_fragment || c.samples != 1) return false;
  if (const char* e = std::getenv("MOSAIC_FUSED"); e && e[0] == '0') return false;
  // What only shade_quads' own loop does: per-sample shading, point coordinates,
  // coverage from alpha, logic ops, queries, late tests, exported depth.
  if (in.sample_shading || in.reads_point_coord || s.alpha_to_coverage || s.alpha_to_one || s.logic_op_enable ||
      s.query_slot != kNoQuerySlot)
    return false;
  const bool has_depth = depth_fmt != 0;
  const bool tests = (has_depth && (c.depth_test || s.depth_bounds_test)) || (has_stencil && c.stencil_test);
  if ((tests && !c.early_tests) || (in.fragment_writes_depth && has_depth)) return false;
  if (c.color_write[0] && uses_src1(s.blend[0])) return false;
  abi::FusedFragmentState& st = c.fused_state;
  st = abi::FusedFragmentState{};
  // The depth test alone (fragment.cpp's depth_only case) runs inside the routine.
  if (has_depth && c.depth_test && !c.stencil_test && !s.depth_bounds_test) {
    st.depth_format = depth_fmt == fmt::D16_UNORM           ? abi::FusedDepth::kD16
                      : depth_fmt == fmt::X8_D24_UNORM_PACK32 ? abi::FusedDepth::kX8D24
                      : depth_fmt == fmt::D32_SFLOAT          ? abi::FusedDepth::kD32F
                                                              : abi::FusedDepth::kNone;
    st.depth_compare = uint8_t(s.depth_compare);
    st.depth_write = c.depth_write ? 1 : 0;
  }
  st.simd_width = std::clamp<uint32_t>(s.fragment.simd_width, 4, abi::kMaxSimdWidth);
  st.input_count = c.varying_count;
  for (uint32_t i = 0; i < c.varying_count; ++i)
    st.interpolation[i] = abi::FusedInterpolation(uint8_t(in.varyings[i].interpolation));
  for (uint32_t a = 0; a < kMaxColorAttachments; ++a) {
    if (!c.color_write[a]) continue;
    const ColorTarget::Fast f = targets[a].fast;
    if (c.color_write[a] != 0xf || (f != ColorTarget::Fast::RGBA8Unorm && f != ColorTarget::Fast::BGRA8Unorm)) return false;
    st.target[a] = f == ColorTarget::Fast::RGBA8Unorm ? abi::FusedTarget::kRGBA8 : abi::FusedTarget::kBGRA8;
    const BlendAttachment& b = s.blend[a];
    if (b.enable)
      st.blend[a] = abi::FusedBlend{1, uint8_t(b.src_color), uint8_t(b.dst_color), uint8_t(b.color_op),
                                    uint8_t(b.src_alpha), uint8_t(b.dst_alpha), uint8_t(b.alpha_op), 0};
  }
  return true;
}

bool fused_untested(const TileCtx& tc, const TrianglePrim& t) {
  const DrawContext& ctx = *t.ctx;
  if (!ctx.fused_possible) return false;
  if (ctx.fused_state.depth_format != abi::FusedDepth::kNone) return true;
  // shade_quads_w's tests, which would then run before the routine.
  const DrawState& s = ctx.state;
  const bool has_depth = tc.depth_fmt != 0, has_stencil = !tc.tb->stencil.empty();
  return !((has_depth && (ctx.depth_test || s.depth_bounds_test)) || (has_stencil && ctx.stencil_test));
}

const abi::FusedFragment* fused_fragment(const DrawContext& c) {
  if (!c.fused_asked.load(std::memory_order_acquire)) {
    c.fused.store(c.state.fragment.fused_fragment(c.state.fragment.stage, &c.fused_state), std::memory_order_relaxed);
    c.fused_asked.store(true, std::memory_order_release);
  }
  return c.fused.load(std::memory_order_relaxed);
}

namespace {
// Whether every edge value at the pixel centres of [x0, x1] x [y0, y1] is below
// 2^53 in magnitude (affine: the extremes are at the corners).
bool edges_fit(const TrianglePrim& t, int64_t x0, int64_t x1, int64_t y0, int64_t y1) {
  bool fit = true;
  for (int i = 0; i < 3; ++i)
    for (int64_t x : {x0, x1})
      for (int64_t y : {y0, y1}) {
        const int64_t e = int64_t(t.edge_a[i]) * (x * kSubPixel + kCenter.x) + int64_t(t.edge_b[i]) * (y * kSubPixel + kCenter.y) + t.edge_c[i];
        fit &= e > -(int64_t(1) << 53) && e < (int64_t(1) << 53);
      }
  return fit;
}
// Whether every edge value at the tile origin (ox, oy) is below 2^52 in
// magnitude: the routine evaluates the edges relative to it in double.
bool origin_fits(const TrianglePrim& t, int32_t ox, int32_t oy) {
  bool fit = true;
  for (int i = 0; i < 3; ++i) {
    const int64_t e = int64_t(t.edge_a[i]) * (int64_t(ox) * kSubPixel) + int64_t(t.edge_b[i]) * (int64_t(oy) * kSubPixel) + t.edge_c[i];
    fit &= e > -(int64_t(1) << 52) && e < (int64_t(1) << 52);
  }
  return fit;
}
}  // namespace

static_assert(sizeof(Quad) == sizeof(abi::FusedQuad) && offsetof(Quad, y) == offsetof(abi::FusedQuad, y) &&
              offsetof(Quad, coverage) == offsetof(abi::FusedQuad, coverage));

bool shade_quads_fused(TileCtx& tc, const TrianglePrim& t, const Quad* quads, const uint32_t* live, uint32_t nlive,
                       const abi::FusedFragment& routine) {
  const DrawContext& ctx = *t.ctx;
  const DrawState& s = ctx.state;
  const ViewportContext& vpc = ctx.viewports[t.viewport];
  // The routine's arithmetic is exact for edge values below 2^53 (2^52 at the
  // tile origin): checked for the primitive's quads in the tile once, else (a
  // huge triangle) for these quads.
  if (tc.fit_prim != &t) {
    tc.fit_prim = &t;
    tc.fit_all = edges_fit(t, std::max(t.min_px, tc.x0) & ~1, std::min(t.max_px, tc.x1 - 1) | 1,
                           std::max(t.min_py, tc.y0) & ~1, std::min(t.max_py, tc.y1 - 1) | 1);
    tc.fit_origin = origin_fits(t, tc.ox, tc.oy);
  }
  if (!tc.fit_origin) return false;
  auto quad = [&](uint32_t i) -> const Quad& { return quads[live ? live[i] : i]; };
  if (!tc.fit_all) {
    int32_t x0 = quad(0).x, x1 = x0, y0 = quad(0).y, y1 = y0;
    for (uint32_t i = 1; i < nlive; ++i) {
      x0 = std::min(x0, quad(i).x), x1 = std::max(x1, quad(i).x);
      y0 = std::min(y0, quad(i).y), y1 = std::max(y1, quad(i).y);
    }
    if (!edges_fit(t, x0, int64_t(x1) + 1, y0, int64_t(y1) + 1)) return false;
  }
  // The live quads: the batch itself when all are (live[] is increasing).
  abi::FusedQuad fq[kMaxShadeQuads];
  abi::FusedFragmentArgs a;
  if (!live || live[nlive - 1] == nlive - 1) {
    a.quads = reinterpret_cast<const abi::FusedQuad*>(quads);
  } else {
    for (uint32_t i = 0; i < nlive; ++i) fq[i] = abi::FusedQuad{quads[live[i]].x, quads[live[i]].y, quads[live[i]].coverage};
    a.quads = fq;
  }
  a.quad_count = nlive;
  for (int i = 0; i < 3; ++i) {
    a.edge_a[i] = t.edge_a[i];
    a.edge_b[i] = t.edge_b[i];
    a.edge_c[i] = t.edge_c[i];
    a.inv_w[i] = t.inv_w[i];
  }
  a.inv_area2 = t.inv_area2;
  a.z0 = t.z0;
  a.dz1 = t.dz1;
  a.dz2 = t.dz2;
  a.depth_min = vpc.depth_min;
  a.depth_max = vpc.depth_max;
  a.inputs = t.varyings();
  FragmentScratch& fs = tc.w->frag;
  a.input_slots = fs.in_ptr;
  a.output_slots = fs.out_ptr;
  a.input_rows = fs.in[0];
  if (routine.reads_primitive_slots)
    for (uint32_t l = 0; l < abi::kMaxSimdWidth; ++l) {
      fs.layer[l] = t.layer;
      fs.primitive_id[l] = t.primitive_id;
      fs.viewport_index[l] = t.viewport;
    }
  a.front_facing = t.front_facing ? 1 : 0;
  a.view_index = s.view_index;
  for (uint32_t i = 0; i < kMaxColorAttachments; ++i)
    if (ctx.color_write[i]) {
      a.color[i] = tc.tb->color[i].data();
      a.color_pitch[i] = tc.tb->color_pitch[i];
    }
  a.origin_x = tc.ox;
  a.origin_y = tc.oy;
  for (int c = 0; c < 4; ++c) a.blend_constants[c] = std::clamp(s.blend_constants[c], 0.0f, 1.0f);
  uint32_t depth_killed = 0;
  if (ctx.fused_state.depth_format != abi::FusedDepth::kNone) {
    TileBuffers& tb = *tc.tb;
    a.depth = tb.depth.data();
    a.depth_pitch = tb.depth_pitch;
    a.block_zmin = tb.block_zmin;
    a.block_zmax = tb.block_zmax;
    a.block_dirty = tb.block_dirty;
    a.block_writes = tb.block_writes;
    a.blocks_per_row = kBlocksPerTile;
    a.depth_killed = &depth_killed;
  }
  const int rc = routine.run(&routine, s.resources, &a);
  if (rc != 0) {
    int expected = 0;
    tc.pass->status.compare_exchange_strong(expected, rc);
  }
  tc.w->stats.quads_early_killed += depth_killed;
  tc.w->stats.quads_shaded += nlive - depth_killed;
  tc.w->stats.quads_fused += nlive - depth_killed;
  return true;
}

}  // namespace mosaic::raster::detail
