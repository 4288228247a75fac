// Internal structures of the tiled renderer, shared by the front end
// (vertex_fetch, assembly, clip, setup, bin) and the back end (tile, rasterize,
// fragment, depth_stencil, blend). Not part of the engine's interface.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "raster/draw.h"

namespace mosaic::raster::detail {

// 64x64 pixel tiles; -DMOSAIC_TILE_SHIFT=5/7 builds 32/128 for measurements.
#ifndef MOSAIC_TILE_SHIFT
#define MOSAIC_TILE_SHIFT 6
#endif
inline constexpr int kTileShift = MOSAIC_TILE_SHIFT;
inline constexpr int kTileSize = 1 << kTileShift;
inline constexpr int kBlockSize = 8;  // hierarchical rasterization: tile -> 8x8 blocks -> 2x2 quads
inline constexpr int kBlocksPerTile = kTileSize / kBlockSize;
inline constexpr int kSubPixelBits = 8;
inline constexpr int64_t kSubPixel = 1 << kSubPixelBits;
// Guard band: snapped coordinates stay within +-2^kGuardBits pixels, so an edge
// function A*x + B*y + C fits comfortably in 64 bits (|A|,|B| < 2^29, |x| < 2^28).
inline constexpr int kGuardBits = 19;
inline constexpr uint32_t kMaxSamples = 4;

// Standard sample locations in 1/256 pixel (Vulkan "standard sample locations").
struct SampleOffset { int32_t x, y; };
inline constexpr SampleOffset kCenter = {128, 128};
inline constexpr SampleOffset kSamples4[4] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};

// Bump allocator over large blocks; reset between flushes. One per worker, so
// allocation in the hot paths never locks.
class Arena {
 public:
  Arena() = default;
  ~Arena();
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  void* alloc(size_t bytes, size_t align = 16);
  template <class T> T* alloc_array(size_t n) { return static_cast<T*>(alloc(sizeof(T) * (n ? n : 1), alignof(T) < 16 ? 16 : alignof(T))); }
  void reset();  // keeps the first block
  size_t bytes_used() const { return used_; }

 private:
  struct Block { Block* next; size_t size, top; };
  Block* head_ = nullptr;
  size_t used_ = 0;
};

// One viewport of a draw as clipping, setup and the fragment stage use it.
struct ViewportContext {
  Viewport vp;  // the viewport transform
  // Pixels a fragment may be produced in: scissor ∩ viewport ∩ render area ∩ attachments (inclusive-exclusive).
  int32_t clip_x0 = 0, clip_y0 = 0, clip_x1 = 0, clip_y1 = 0;
  float depth_min = 0, depth_max = 1;  // clamp range of fragment depth
};

// Per-draw derived state, immutable after draw() set it up; primitives point at it.
struct DrawContext {
  DrawState state;
  uint32_t samples = 1;
  // The viewports a primitive may pick (gl_ViewportIndex), at least one.
  ViewportContext viewports[kMaxViewports];
  uint32_t viewport_count = 1;
  bool has_fragment_shader = false;
  bool run_fragment_shader = false;  // something observable would come out of it
  bool early_tests = false;          // depth/stencil before shading
  bool hiz_reject_ok = false;        // occluded blocks may be rejected without any per-pixel work
  bool depth_test = false, depth_write = false, stencil_test = false;
  uint32_t varying_count = 0;
  uint32_t color_write[kMaxColorAttachments] = {};  // effective write mask per attachment (0: untouched)
  float depth_r = 0;                   // minimum resolvable difference of the depth format (fixed point)
  bool depth_float = false;
  float vp_min_x = 0, vp_min_y = 0, vp_max_x = 0, vp_max_y = 0;
  // Wherever it covers, every attachment ends up independent of what was there
  // (no blending, logic op, write masks, discard, stencil; depth ALWAYS and
  // written, or none): a tile it covers whole needs nothing drawn before.
  bool opaque = false;
  // Effects beyond the attachments (query counts, fragment stores): never skipped.
  bool must_run = false;
  // The fragment work as one compiled routine (raster/fragment_fused.cpp):
  // the draw meets its conditions, for this state; the routine is asked for
  // when the first quad is shaded (a draw whose fragments never run compiles
  // nothing), by whichever worker gets there (the stage's cache makes them agree).
  bool fused_possible = false;
  abi::FusedFragmentState fused_state;
  mutable std::atomic<const abi::FusedFragment*> fused{nullptr};
  mutable std::atomic<bool> fused_asked{false};
  // The vertex fetch and shader as one compiled routine (raster/vertex_fused.cpp),
  // likewise: the draw's vertex input state takes it; asked for by the first front-end task.
  bool fused_vertex_possible = false;
  abi::FusedVertexState fused_vertex_state;
  mutable std::atomic<const abi::FusedVertex*> fused_vertex{nullptr};
  mutable std::atomic<bool> fused_vertex_asked{false};
};

enum class PrimKind : uint8_t { Triangle, ClearColor, ClearDepthStencil };

// The coverage of a line primitive (clip.cpp, line_setup.cpp): a convex
// quadrilateral as four edge functions E_i(p) = a*px + b*py + c, inside where
// E_i > 0 and on the edge where bit i of `owns` is set (the top-left rule);
// `center_only`: every sample takes the pixel centre's coverage (Bresenham).
// The TrianglePrim it hangs off then only interpolates (line_setup.cpp).
struct LineCoverage {
  int64_t a[4], b[4], c[4];
  uint8_t owns;
  bool center_only;
};

// A set-up triangle as the back end needs it. Followed in memory by
// varying_count * 3 words: per component v0 (bits), d1 = v1 - v0, d2 = v2 - v0
// (floats; flat components keep the provoking vertex's bits in v0).
struct TrianglePrim {
  PrimKind kind;
  bool front_facing;
  uint8_t top_left;      // bit i: edge i is a top or left edge (owns samples on it)
  uint8_t viewport;      // its ctx->viewports entry: gl_ViewportIndex, the depth clamp range
  const DrawContext* ctx;
  int32_t x[3], y[3];    // fixed point, 8 sub-pixel bits, oriented so that area2 > 0
  int64_t area2;         // twice the area in fixed point units
  int32_t min_px, min_py, max_px, max_py;  // inclusive pixel bounds, within ctx clip rect
  float inv_area2;
  float z0, dz1, dz2;    // depth plane from barycentrics (bias included in z0)
  float zmin, zmax;      // range of the primitive's (clamped) depth, for hierarchical depth
  float inv_w[3];
  int32_t edge_a[3], edge_b[3];  // E_i(p) = A*px + B*py + C, exact
  int64_t edge_c[3];
  // Point sprites: centre (pixels) and 1 / size, for gl_PointCoord; 0 otherwise.
  float point_x, point_y, point_inv_size;
  uint32_t layer, primitive_id;  // fragment inputs gl_Layer and gl_PrimitiveID
  // Lines: the coverage; the triangle's vertices are the segment's ends a, b
  // and a + (b - a) turned by 90 degrees with a's values, so that its
  // barycentrics give the spec's t = (p - a).(b - a) / |b - a|^2. Null for triangles.
  const LineCoverage* line;
  uint32_t* varyings() { return reinterpret_cast<uint32_t*>(this + 1); }
  const uint32_t* varyings() const { return reinterpret_cast<const uint32_t*>(this + 1); }
};

// Clears inside a pass, binned like primitives so they keep API order.
struct ClearPrim {
  PrimKind kind;
  bool depth, stencil;
  uint8_t pad;
  uint32_t attachment;
  int32_t x0, y0, x1, y1;  // exclusive
  TexelValue value;
  float depth_value;
  uint32_t stencil_value;
};

// Bin lists: per tile, per worker, a chain of blocks of entries. A worker runs
// its tasks in increasing order, so each chain is sorted by task; the back end
// merges the workers' chains of a tile by task index to recover API order.
enum BinFlags : uint8_t {
  kCoversTile = 1,              // an opaque primitive covering every sample of the tile
  kCoversTileWithPrevious = 2,  // ... together with the chain's previous entry (sharing an edge)
  kMustRun = 4,                 // DrawContext::must_run
};
struct BinEntry {
  uint32_t task;
  uint8_t flags;  // BinFlags
  const void* prim;
};
struct BinBlock {
  static constexpr uint32_t kEntries = 31;
  BinBlock* next;
  uint32_t count;
  BinEntry entries[kEntries];
};
struct BinList {
  BinBlock* head = nullptr;
  BinBlock* tail = nullptr;
};

struct WorkerState;

// Tile grid of the pass.
struct TileGrid {
  int32_t x0 = 0, y0 = 0;  // pixel of tile (0,0) (aligned down from the render area)
  uint32_t cols = 0, rows = 0;
  uint32_t layers = 1;     // layered rendering: bins are [layer][row][col]
  int32_t area_x0 = 0, area_y0 = 0, area_x1 = 0, area_y1 = 0;
};

// The front end's output path: what a chunk task needs to bin primitives.
struct BinSink {
  const TileGrid* grid;
  BinList* lists;  // [tile * workers + worker]
  unsigned workers;
  unsigned worker;
  uint32_t task;
  Arena* arena;
  RenderStats* stats;
  QueryCounters* query;  // the draw's query slot on this worker, or null
  // The primitive being set up: its gl_Layer and gl_PrimitiveID, and the bin
  // offset of its layer (set_primitive).
  uint32_t layer = 0, primitive_id = 0;
  uint32_t layer_tiles = 0;
  uint32_t viewport = 0;  // its viewport (set_viewport), always < the draw's viewport_count
  void set_primitive(uint32_t layer_value, uint32_t id) {
    layer = layer_value;
    primitive_id = id;
    layer_tiles = (layer_value < grid->layers ? layer_value : 0) * grid->cols * grid->rows;
  }
  // gl_ViewportIndex of the primitive; out of range (undefined in the spec) picks viewport 0.
  void set_viewport(const DrawContext& ctx, uint32_t index) { viewport = index < ctx.viewport_count ? index : 0; }
  void append(uint32_t tile, const void* prim, uint8_t flags = 0);  // tile of the primitive's layer
  // The prim of the tile's (in the primitive's layer) last entry from this worker, or null.
  const void* last_prim(uint32_t tile) const;
};

// ---- Front end pieces

// Reads the attributes of `count` vertices into SoA words [location*4+c][i].
void fetch_vertices(const DrawState& s, const DrawCall& c, const uint32_t* vertex_ids, uint32_t instance,
                    uint32_t count, uint32_t* const* inputs, uint32_t input_components);

// The count n when format `f` is n 32-bit components R, G, B, A (in that
// order, SFLOAT / UINT / SINT) that decode to their own bits; else 0.
uint32_t word_components(const FormatInfo& f);
// The fused vertex routine (vertex_fused.cpp): whether the draw takes it
// (fills c.fused_vertex_state), and the routine, compiled at the first call
// (nullptr: the backend has none; fetch_vertices and the group calls run).
bool fused_vertex_state(DrawContext& c);
const abi::FusedVertex* fused_vertex(const DrawContext& c);
// A front-end task's vertex SIMD groups: `cap` (a multiple of `width`) vertex
// ids, `count` of them live; the shader's SimdGroup tables of input and
// output slots, the input rows the routine fetches into (slot s at
// input_rows + s * abi::kMaxSimdWidth), and output slot output_list[j] of
// group g at output_base[j] + g * width.
struct VertexGroups {
  const uint32_t* vertex_ids;
  uint32_t count, cap, width;
  const uint32_t* const* inputs;
  uint32_t* input_rows;
  uint32_t** outputs;
  const uint32_t* output_list;
  uint32_t* const* output_base;
  uint32_t output_count;
};
// Fetches and shades the groups with the routine; 0 or the first failing group's status.
int run_vertices_fused(const abi::FusedVertex& routine, const DrawContext& ctx, const DrawCall& c, uint32_t instance,
                       const VertexGroups& g);

// A vertex in framebuffer space: x, y in pixels, z in depth units, 1/w.
struct ScreenVertex {
  double x, y, z, inv_w;
  const uint32_t* var;  // varying words (floats for interpolated components)
};
// The per-vertex part of clipping and setup, done once per vertex of a task
// (project_vertices): `inside` when the vertex needs no clipping (finite,
// inside the view volume of a viewport well inside the guard band), then its
// projection and snapped x, y (fixed point).
struct ProjectedVertex {
  ScreenVertex sv;
  int32_t x, y;
  bool inside;
};
// A primitive's vertices as the vertex stage left them: clip-space position
// (x, y, z, w) and varying words, API order; `provoking` indexes them.
struct PrimInput {
  const float* pos[3];
  const uint32_t* var[3];
  const float* clip[3];  // kMaxClipDistances clip distances per vertex, or null
  uint32_t provoking;
  float point_size[3] = {1.0f, 1.0f, 1.0f};  // gl_PointSize of each vertex: polygon mode POINT
  // The vertices' project_vertices results in the primitive's viewport, or null.
  const ProjectedVertex* projected[3] = {nullptr, nullptr, nullptr};
};
constexpr uint32_t kMaxClipDistances = 8;
// Projects `count` vertices (positions pos[4 * i], varyings var + i * vc)
// for viewport `vp`; the result is what process_triangle computes for them.
void project_vertices(const DrawContext& ctx, const Viewport& vp, const float* pos, const uint32_t* var, uint32_t vc,
                      uint32_t count, ProjectedVertex* out);
// process_triangle of a fill-mode triangle without clip distances whose
// vertices project_vertices found inside (pv, in the primitive's viewport;
// flat: the provoking vertex's varyings); false, doing nothing, when one is not.
bool process_projected_triangle(const DrawContext& ctx, const ProjectedVertex* const pv[3], const uint32_t* flat,
                                BinSink& sink);
// Clip, cull, project and set up (and bin) one primitive (clip.cpp).
void process_triangle(const DrawContext& ctx, const PrimInput& in, BinSink& sink);
void process_line(const DrawContext& ctx, const float* const pos[2], const uint32_t* const var[2],
                  const float* const clip[2], uint32_t provoking, BinSink& sink);
// `size`: gl_PointSize of the vertex (clamped here to the point size range).
void process_point(const DrawContext& ctx, const float* pos, const uint32_t* var, const float* clip, float size,
                   BinSink& sink);

// Snaps, culls (zero area; faces when cull_faces), sets up and bins a triangle.
// facing: -1 from the winding, 0 back, 1 front. Flat components come from
// flat_var (the provoking vertex). Returns false when nothing was binned.
// Depth bias applies to polygons only (also in polygon modes Line/Point), not
// to line and point primitives: `polygon` says which.
// `point`: centre x, y and 1 / size of the point sprite the triangle is half
// of (TrianglePrim::point_*), or null.
bool setup_triangle(const DrawContext& ctx, const ScreenVertex v[3], const uint32_t* flat_var, int facing,
                    bool cull_faces, bool polygon, BinSink& sink, const float* point = nullptr);
// setup_triangle of vertices already snapped to x, y.
bool setup_snapped_triangle(const DrawContext& ctx, const ScreenVertex* const v[3], const int32_t x[3],
                            const int32_t y[3], const uint32_t* flat_var, int facing, bool cull_faces, bool polygon,
                            BinSink& sink, const float* point = nullptr);
// Snaps, sets up and bins the line segment a-b in ctx.state.line's mode and
// width (line_setup.cpp). facing 0 back, 1 front (polygon-mode edges); false
// when nothing was binned.
bool setup_line(const DrawContext& ctx, const ScreenVertex& a, const ScreenVertex& b, const uint32_t* flat_var,
                int facing, bool polygon, BinSink& sink);
// The common part of triangle and line setup: the triangle x, y (fixed point,
// area2 = d > 0 in this vertex order) with values v, its pixel bounds
// (inclusive) and the line coverage or null.
bool setup_prim(const DrawContext& ctx, const int32_t x[3], const int32_t y[3], int64_t d, const ScreenVertex* const v[3],
                const uint32_t* flat_var, bool front, bool polygon, BinSink& sink, const float* point,
                const int64_t bounds[4], const LineCoverage* line);
// Fixed-point snapping of a framebuffer coordinate (1/256 pixel, nearest even,
// clamped to the guard band).
int32_t snap_coord(double v);

}  // namespace mosaic::raster::detail
