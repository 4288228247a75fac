// The fixed-function tessellator (Vulkan "Tessellation Primitive Generation"):
// from a patch's tessellation levels and the domain's execution modes, the
// domain points (gl_TessCoord) and the triangles, lines or points over them.
// Pure and deterministic: the same levels always give the same points and
// primitives in the same order. Knows neither Vulkan nor SPIR-V.
#pragma once
#include <cstdint>
#include <vector>

namespace mosaic::raster {

enum class TessDomain : uint8_t { Triangles, Quads, Isolines };
enum class TessSpacing : uint8_t { Equal, FractionalEven, FractionalOdd };

// maxTessellationGenerationLevel.
inline constexpr float kMaxTessLevel = 64.0f;

struct TessMode {
  TessDomain domain = TessDomain::Triangles;
  TessSpacing spacing = TessSpacing::Equal;
  bool ccw = true;                  // VertexOrderCcw (else VertexOrderCw)
  bool point_mode = false;          // PointMode
  bool lower_left_origin = false;   // VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT (default: upper left)
};

// Reused across patches: the vectors keep their capacity, so a worker
// allocates only while its largest patch grows.
struct Tessellation {
  std::vector<float> coord;     // 3 floats per domain point: (u, v, w); w = 0 for quads and isolines
  std::vector<uint32_t> index;  // prim_vertices point indices per primitive
  uint32_t prim_vertices = 3;   // 3 triangles, 2 lines (isolines), 1 points (point mode)
  uint32_t point_count() const { return uint32_t(coord.size() / 3); }
  uint32_t prim_count() const { return uint32_t(index.size() / prim_vertices); }
};

// The clamped and rounded level (spec "Tessellator Spacing"): equal spacing
// clamps to [1, 64] and rounds up to an integer, fractional even to [2, 64]
// and the next even integer, fractional odd to [1, 63] and the next odd
// integer. `clamped` receives the clamped (unrounded) level; NaN counts as
// the low end. Returns the number of segments.
uint32_t tess_segments(float level, TessSpacing spacing, float* clamped = nullptr);

// The n + 1 parameters in [0, 1] of an edge subdivided for a clamped level
// `f` into `n` segments: equal lengths when f == n (or Equal spacing); else
// n - 2 equal segments and two equal shorter ones of relative length
// (f - n + 2) / 2, placed symmetrically (even n: the two beside the middle
// point; odd n: on both sides of the middle segment). p[0] = 0, p[n] = 1 and
// p[i] = 1 - p[n - i] exactly, so an edge shared by two patches gets the same
// points whichever way it is walked.
void tess_subdivide(float f, uint32_t n, TessSpacing spacing, float* p);

// Tessellates one patch. outer[4] / inner[2] are the TCS's gl_TessLevelOuter /
// gl_TessLevelInner (unused entries ignored). A patch whose relevant outer
// level is <= 0 or NaN is discarded: out is left empty.
void tessellate(const TessMode& mode, const float outer[4], const float inner[2], Tessellation& out);

}  // namespace mosaic::raster
