// The draw interface of the engine (DESIGN §2, steps 3-5): plain structs that
// the ICD fills from Vulkan state, and the Renderer that takes the draws of one
// render pass (or subpass), bins them, and rasterizes them tile by tile.
//
//   Renderer r(pool);
//   r.begin(target);                 // attachments, render area, load ops
//   r.draw(state, call);             // any number of draws, in API order
//   r.clear_attachments(...);        // vkCmdClearAttachments inside the pass
//   r.end();                         // flush: back-end over tiles, store ops
//
// Shaders are called through the shader ABI (compiler/shader_abi.h), one SIMD
// group of W lanes per call. Nothing here knows Vulkan or SPIR-V.
#pragma once
#include <cstdint>

#include "compiler/shader_abi.h"
#include "raster/format.h"
#include "raster/surface.h"
#include "raster/tessellator.h"
#include "raster/thread_pool.h"

namespace mosaic::raster {

inline constexpr uint32_t kMaxColorAttachments = 8;
inline constexpr uint32_t kMaxVertexAttributes = 32;
inline constexpr uint32_t kMaxVertexBindings = 32;
inline constexpr uint32_t kMaxVaryingComponents = 128;  // 32 locations x 4
inline constexpr uint32_t kMaxViewports = 16;  // maxViewports (multiViewport)
// gl_PointSize is clamped to [kMinPointSize, kMaxPointSize] (pointSizeRange).
inline constexpr float kMinPointSize = 1.0f, kMaxPointSize = 256.0f;
// Line widths are clamped to [kMinLineWidth, kMaxLineWidth] (lineWidthRange);
// half widths snap to 1/256 pixel, so the granularity is 1/128.
inline constexpr float kMinLineWidth = 1.0f, kMaxLineWidth = 255.0f, kLineWidthGranularity = 1.0f / 128.0f;

// ---- Attachments of a pass

enum class LoadOp : uint8_t { Load, Clear, DontCare };
enum class StoreOp : uint8_t { Store, DontCare };

struct Attachment {
  Surface surface;           // mip level / base layer already applied; surface.samples = sample count
  LoadOp load = LoadOp::Load;
  StoreOp store = StoreOp::Store;
  TexelValue clear{};        // colour clear (per the format's ValueKind)
  Surface resolve;           // single-sampled resolve target, base == nullptr if none
};

struct RenderTarget {
  uint32_t color_count = 0;
  Attachment color[kMaxColorAttachments];  // surface.base == nullptr: unused slot
  Attachment depth;                          // plane format D16/X8D24/D32F; base == nullptr: none
  Attachment stencil;                        // S8_UINT plane; base == nullptr: none
  float clear_depth = 1.0f;
  uint32_t clear_stencil = 0;
  int32_t area_x = 0, area_y = 0;            // render area
  uint32_t area_width = 0, area_height = 0;
  uint32_t samples = 1;                      // 1 or 4
  uint32_t layer = 0;                        // layer of every attachment (and resolve) drawn: the view of a multiview subpass
  // Layered rendering (framebuffer layers / VkRenderingInfo::layerCount > 1
  // without multiview): layers layer .. layer + layer_count - 1 are drawn,
  // each primitive into the one its gl_Layer names (out of range: the first).
  uint32_t layer_count = 1;
};

// ---- Fixed-function state of a draw (pipeline state with dynamic state applied)

enum class Topology : uint8_t {
  PointList, LineList, LineStrip, TriangleList, TriangleStrip, TriangleFan,
  // Numbered as VkPrimitiveTopology.
  LineListWithAdjacency, LineStripWithAdjacency, TriangleListWithAdjacency, TriangleStripWithAdjacency,  // only with a geometry stage
  PatchList,  // only with tessellation stages
};
enum class CullMode : uint8_t { None = 0, Front = 1, Back = 2, FrontAndBack = 3 };
enum class PolygonMode : uint8_t { Fill, Line, Point };
// VkLineRasterizationModeEXT: Default and Rectangular are the strict
// rectangle (strictLines); Bresenham the diamond-exit rule.
enum class LineMode : uint8_t { Default, Rectangular, Bresenham };
// Line rasterization state, one struct so that it can become dynamic as a
// whole (VK_EXT_line_rasterization, VK_EXT_extended_dynamic_state3).
struct LineState {
  LineMode mode = LineMode::Default;
  float width = 1.0f;  // clamped to the line width range at setup
  // Recorded (pipeline, vkCmdSetLineStippleEXT) but not applied: stippled
  // lines are not implemented, so no stippled* feature is reported and
  // stippledLineEnable cannot be VK_TRUE.
  uint32_t stipple_factor = 1;
  uint16_t stipple_pattern = 0xffff;
};
enum class CompareOp : uint8_t { Never, Less, Equal, LessOrEqual, Greater, NotEqual, GreaterOrEqual, Always };
enum class StencilOp : uint8_t { Keep, Zero, Replace, IncrementClamp, DecrementClamp, Invert, IncrementWrap, DecrementWrap };
// Numbered as VkBlendFactor / VkBlendOp / VkLogicOp so the ICD converts with a cast.
enum class BlendFactor : uint8_t {
  Zero, One, SrcColor, OneMinusSrcColor, DstColor, OneMinusDstColor, SrcAlpha, OneMinusSrcAlpha, DstAlpha,
  OneMinusDstAlpha, ConstantColor, OneMinusConstantColor, ConstantAlpha, OneMinusConstantAlpha, SrcAlphaSaturate,
  Src1Color, OneMinusSrc1Color, Src1Alpha, OneMinusSrc1Alpha,
};
enum class BlendOp : uint8_t { Add, Subtract, ReverseSubtract, Min, Max };
enum class LogicOp : uint8_t {
  Clear, And, AndReverse, Copy, AndInverted, NoOp, Xor, Or, Nor, Equivalent, Invert, OrReverse, CopyInverted,
  OrInverted, Nand, Set,
};
enum class Interpolation : uint8_t { Smooth, Flat, NoPerspective };
enum class InterpolationLocation : uint8_t { Center, Centroid, Sample };

struct Viewport {
  float x = 0, y = 0, width = 0, height = 0, min_depth = 0, max_depth = 1;
};
struct Rect {
  int32_t x = 0, y = 0;
  uint32_t width = 0, height = 0;
};

struct StencilFace {
  StencilOp fail = StencilOp::Keep, pass = StencilOp::Keep, depth_fail = StencilOp::Keep;
  CompareOp compare = CompareOp::Always;
  uint32_t compare_mask = 0xff, write_mask = 0xff, reference = 0;
};

struct BlendAttachment {
  bool enable = false;
  BlendFactor src_color = BlendFactor::One, dst_color = BlendFactor::Zero;
  BlendOp color_op = BlendOp::Add;
  BlendFactor src_alpha = BlendFactor::One, dst_alpha = BlendFactor::Zero;
  BlendOp alpha_op = BlendOp::Add;
  uint8_t write_mask = 0xf;  // R=1 G=2 B=4 A=8
};

struct VertexBinding {
  uint32_t stride = 0;
  bool per_instance = false;
  uint32_t divisor = 1;
};
struct VertexAttribute {
  uint32_t location = 0, binding = 0;
  FormatId format = 0;
  uint32_t offset = 0;
};

// Shader interface as the engine needs it (from the compiler's reflection).
struct Varying {
  Interpolation interpolation = Interpolation::Smooth;
  InterpolationLocation location = InterpolationLocation::Center;
};
struct ShaderInterface {
  // Last pre-rasterization stage's outputs = fragment inputs, as 32-bit
  // components [location * 4 + component].
  uint32_t varying_count = 0;  // highest used component + 1
  // With a geometry or tessellation stage: the vertex stage's outputs (their inputs), as
  // varying_count, and whether it writes gl_ClipDistance / gl_PointSize.
  uint32_t vertex_output_count = 0;
  bool vertex_writes_clip_distance = false;
  bool vertex_writes_point_size = false;
  Varying varyings[kMaxVaryingComponents];
  bool writes_point_size = false;    // gl_PointSize: point primitives' side (else 1)
  bool reads_point_coord = false;    // the fragment stage reads gl_PointCoord
  bool writes_clip_distance = false;  // gl_ClipDistance: its 8 slots (unwritten ones stay 0: inside)
  bool writes_cull_distance = false;  // gl_CullDistance: its 8 slots (unwritten ones stay 0: kept)
  bool writes_layer = false;          // gl_Layer (last pre-rasterization stage): the primitive's layer
  bool writes_viewport_index = false;  // gl_ViewportIndex (last pre-rasterization stage): its viewport and scissor
  bool writes_primitive_id = false;   // the geometry stage writes gl_PrimitiveID
  bool reads_primitive_id = false;    // the fragment stage reads gl_PrimitiveID
  // Fragment shader properties that decide early tests and skipping.
  bool fragment_discards = false;     // OpKill / demote
  bool fragment_writes_depth = false;
  bool fragment_has_side_effects = false;  // stores / atomics
  bool early_fragment_tests = false;  // EarlyFragmentTests execution mode
  bool sample_shading = false;        // reads SampleId / SamplePosition, or sample-rate shading requested
  uint32_t color_outputs = 0;         // bit per output location written
};

// A geometry stage: its entry and execution modes (compiler reflection).
enum class GeometryStrip : uint8_t { Points, LineStrip, TriangleStrip };
struct GeometryState {
  abi::StageEntry entry;
  uint32_t input_vertices = 1;  // 1, 2, 3, 4 (lines with adjacency) or 6 (triangles with adjacency)
  GeometryStrip output = GeometryStrip::Points;
  uint32_t max_vertices = 1;    // per invocation (OutputVertices)
  uint32_t invocations = 1;
  // Bit per user output slot (location * 4 + component) the stage declares:
  // only those are kept per emitted vertex, so the vertex lists are bounded
  // by maxGeometryTotalOutputComponents, not OutputVertices x the highest slot.
  uint32_t output_mask[kMaxVaryingComponents / 32] = {};
};

// Tessellation stages: both entries, the patch size and the merged execution
// modes of the two shaders (compiler reflection).
struct TessellationState {
  abi::StageEntry control, evaluation;  // control.run_simd_group == nullptr: no tessellation
  uint32_t patch_control_points = 3;    // input vertices per patch (VkPipelineTessellationStateCreateInfo)
  uint32_t output_vertices = 3;         // control invocations and output vertices per patch (OutputVertices)
  TessMode mode;
  // The evaluation stage's outputs when a geometry stage follows (else the
  // ShaderInterface's varyings): user slots, gl_ClipDistance, gl_PointSize.
  uint32_t evaluation_output_count = 0;
  bool evaluation_writes_clip_distance = false;
  bool evaluation_writes_point_size = false;
};

// Counters of the draws that share a query slot (DrawState::query_slot), for
// the ICD's occlusion and pipeline-statistics queries. Each worker keeps its
// own per slot; end() sums them.
inline constexpr uint32_t kNoQuerySlot = ~0u;
struct QueryCounters {
  uint64_t samples_passed = 0;                 // samples that passed every per-fragment test
  uint64_t ia_vertices = 0, ia_primitives = 0;  // input assembly (restart indices not counted)
  uint64_t vs_invocations = 0;                 // vertices shaded (the post-transform cache shades each once per chunk)
  uint64_t clip_invocations = 0;               // primitives reaching clipping (none under rasterizer discard)
  uint64_t clip_primitives = 0;                // primitives left after clipping, one per input primitive
  uint64_t fs_invocations = 0;                 // fragment shader lanes run that are not helpers
  uint64_t gs_invocations = 0;                 // geometry lanes run (input primitives x invocations)
  uint64_t gs_primitives = 0;                  // points, lines and triangles assembled from the geometry strips
  uint64_t tcs_patches = 0;                    // patches the tessellation control stage ran for
  uint64_t tes_invocations = 0;                // domain points the evaluation stage shaded
  void add(const QueryCounters& o);
};

struct DrawState {
  // Query slot whose counters this draw adds to, or kNoQuerySlot.
  uint32_t query_slot = kNoQuerySlot;
  // ViewIndex of both stages: the view of a multiview subpass this draw renders (else 0).
  uint32_t view_index = 0;
  // Shaders (vertex required; fragment may be absent: depth-only passes).
  abi::StageEntry vertex;
  abi::StageEntry fragment;
  GeometryState geometry;  // geometry.entry.run_simd_group == nullptr: no geometry stage
  TessellationState tessellation;  // with topology PatchList
  const abi::Resources* resources = nullptr;  // descriptors and push constants of the draw
  ShaderInterface interface;

  // Vertex input.
  uint32_t binding_count = 0, attribute_count = 0;
  VertexBinding bindings[kMaxVertexBindings];
  VertexAttribute attributes[kMaxVertexAttributes];

  // Input assembly.
  Topology topology = Topology::TriangleList;
  bool primitive_restart = false;

  // Viewports and scissors: a primitive uses viewport and scissor i, i its
  // provoking vertex's gl_ViewportIndex (0 when not written; out of range,
  // which the spec leaves undefined, also 0). min(viewport_count,
  // scissor_count) of them are used (the spec requires the two to match).
  Viewport viewports[kMaxViewports];
  Rect scissors[kMaxViewports];
  uint32_t viewport_count = 1, scissor_count = 1;
  // Rasterization.
  bool rasterizer_discard = false;
  bool depth_clamp = false;
  bool depth_clip = true;   // near/far clipping (VK_EXT_depth_clip_enable; Vulkan's default is !depth_clamp)
  // No VK_EXT_depth_clip_enable state: clipping is !depth_clamp of the draw
  // (whose clamp may be dynamic), not depth_clip.
  bool depth_clip_follows_clamp = false;
  PolygonMode polygon_mode = PolygonMode::Fill;
  CullMode cull_mode = CullMode::None;
  bool front_face_clockwise = false;  // VK_FRONT_FACE_CLOCKWISE
  bool depth_bias_enable = false;
  float depth_bias_constant = 0, depth_bias_clamp = 0, depth_bias_slope = 0;
  LineState line;
  bool provoking_vertex_last = false;

  // Multisampling. rasterization_samples is the pipeline's (or dynamic) count;
  // the engine rasterizes at RenderTarget::samples, which the spec requires to
  // equal it when the pass has attachments.
  uint32_t rasterization_samples = 1;
  uint32_t sample_mask = 0xffffffffu;
  bool alpha_to_coverage = false, alpha_to_one = false;
  float min_sample_shading = 0;  // > 0 with sample_shading_enable: per-sample shading
  bool sample_shading_enable = false;

  // Depth and stencil.
  bool depth_test = false, depth_write = false;
  CompareOp depth_compare = CompareOp::Less;
  bool depth_bounds_test = false;
  float min_depth_bounds = 0, max_depth_bounds = 1;
  bool stencil_test = false;
  StencilFace front, back;

  // Colour blending.
  bool logic_op_enable = false;
  LogicOp logic_op = LogicOp::Copy;
  BlendAttachment blend[kMaxColorAttachments];
  float blend_constants[4] = {0, 0, 0, 0};
};

// One draw call's data: vertex buffers (per binding, offset applied) and indices.
struct DrawCall {
  const uint8_t* vertex_buffers[kMaxVertexBindings] = {};
  uint64_t vertex_buffer_sizes[kMaxVertexBindings] = {};  // bytes from the pointer; reads beyond give zero_texel
  const uint8_t* index_buffer = nullptr;  // offset applied; null: non-indexed draw
  uint32_t index_size = 4;                // 1, 2 or 4 bytes
  uint32_t count = 0;                     // vertices or indices
  uint32_t instance_count = 1;
  uint32_t first = 0;                     // first vertex or first index
  int32_t vertex_offset = 0;              // indexed draws
  uint32_t first_instance = 0;
  uint32_t draw_index = 0;                // DrawIndex of this draw in a multi-draw
};

// What the engine did and skipped (DESIGN §5), summed over a flush.
struct RenderStats {
  uint64_t primitives_in = 0, primitives_culled = 0, primitives_clipped = 0;
  uint64_t tiles_touched = 0, tiles_skipped = 0;
  uint64_t quads_rasterized = 0, quads_early_killed = 0, quads_shaded = 0;
  uint64_t quads_fused = 0;  // of quads_shaded: by the fused fragment routine
  uint64_t blocks_depth_rejected = 0;  // 8x8 blocks a primitive skipped by hierarchical depth
  uint64_t vertices_shaded = 0;
  uint64_t vertices_fused = 0;  // of vertices_shaded: by the fused vertex routine
  // Attachment tiles copied from memory (LoadOp LOAD, or a later flush of the
  // pass) and to memory (StoreOp STORE, resolves, between flushes).
  uint64_t tile_loads = 0, tile_stores = 0;
  // Bin entries not drawn because a later opaque primitive covers their whole tile.
  uint64_t prims_overwritten = 0;
  double front_end_ms = 0, back_end_ms = 0;
  void add(const RenderStats& o);
};

class Renderer {
 public:
  explicit Renderer(ThreadPool& pool);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Starts a pass. `target` must stay valid until end().
  void begin(const RenderTarget& target);
  // Records a draw: the front end runs (vertex shading, clipping, setup,
  // binning); `state` and `call` are copied as needed and need not outlive it,
  // but what they point to for fragment shading does: `state.resources`, the
  // fragment stage's CompiledStage (and, for vertex shading, the buffers only
  // during this call) must stay valid until end(), which runs the fragment shaders.
  void draw(const DrawState& state, const DrawCall& call);
  // vkCmdClearAttachments: clears a rectangle of some attachments, in API order
  // with the draws around it, in `layer_count` layers from `base_layer`
  // (relative to RenderTarget::layer; layers past layer_count are ignored).
  void clear_color(uint32_t attachment, const TexelValue& value, const Rect& rect, uint32_t base_layer = 0,
                   uint32_t layer_count = 1);
  void clear_depth_stencil(bool depth, float depth_value, bool stencil, uint32_t stencil_value, const Rect& rect,
                           uint32_t base_layer = 0, uint32_t layer_count = 1);
  // Flushes: the back end over all tiles, then the store ops and resolves.
  void end();

  const RenderStats& stats() const;
  // The counters of a query slot summed over the pass (zeros for a slot no
  // draw used); valid after end().
  QueryCounters query_counters(uint32_t slot) const;
  // 0, or the first non-zero value a shader entry point returned during the
  // pass (a mosaic::StatusCode); valid after end().
  int status() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace mosaic::raster
