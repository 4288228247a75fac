// The one texture sampler (DESIGN §1: sampling is raster's). Plain structs,
// no Vulkan: the ICD fills a SampledImage per image view and a SamplerState per
// sampler, and compiled shaders reach the functions below through
// abi::ImageCallbacks, one call per SIMD group (never per texel).
//
// Exactness (DESIGN §2): only IEEE + - * / sqrt and bit manipulation are used,
// so the interpreter and any JIT get the same bits. LOD uses Mosaic's own log2
// (frexp-style exponent + odd series), linear weights are quantised to 1/256
// (subTexelPrecisionBits = 8), the mip fraction to 1/256 (mipmapPrecisionBits = 8).
//
// Cube maps are seamless: linear filtering and gathers read across face edges
// (corners: the average of the three texels there). Not yet: min/max reduction.
#pragma once
#include <cstdint>

#include "compiler/shader_abi.h"
#include "raster/format.h"
#include "raster/surface.h"

namespace mosaic::raster {

// Numerically equal to VkImageViewType.
enum class ViewType : uint8_t { k1D, k2D, k3D, kCube, k1DArray, k2DArray, kCubeArray };
// Numerically equal to VkComponentSwizzle.
enum class Swizzle : uint8_t { kIdentity, kZero, kOne, kR, kG, kB, kA };

constexpr uint32_t kMaxSampledLevels = 15;

// One image view as the sampler sees it: level[0] is the view's base mip level,
// each Surface already starts at the view's base array layer.
struct SampledImage {
  // First, so that the descriptor's handle points at it (abi::InlineImage);
  // set by inline_image() after the other fields, kNone until then.
  abi::InlineImage inline_image;
  const FormatInfo* format = nullptr;  // the plane format (depth plane for depth views)
  ViewType view_type = ViewType::k2D;
  uint32_t levels = 1;  // view's level count
  uint32_t layers = 1;  // view's layer count (cube: 6 per cube)
  Swizzle swizzle[4] = {Swizzle::kIdentity, Swizzle::kIdentity, Swizzle::kIdentity, Swizzle::kIdentity};
  bool depth = false;  // decode as depth (D, 0, 0, 1)
  Surface level[kMaxSampledLevels];
};

// Numerically equal to the Vulkan enums of the same names.
enum class FilterMode : uint8_t { kNearest, kLinear };
enum class MipmapMode : uint8_t { kNearest, kLinear };
enum class AddressMode : uint8_t { kRepeat, kMirroredRepeat, kClampToEdge, kClampToBorder, kMirrorClampToEdge };
// The six standard colours are numerically VkBorderColor; the custom ones
// (VK_EXT_custom_border_color) take SamplerState::custom_border.
enum class BorderColor : uint8_t {
  kFloatTransparentBlack, kIntTransparentBlack, kFloatOpaqueBlack, kIntOpaqueBlack, kFloatOpaqueWhite, kIntOpaqueWhite,
  kFloatCustom, kIntCustom
};
enum class DepthCompareOp : uint8_t { kNever, kLess, kEqual, kLessOrEqual, kGreater, kNotEqual, kGreaterOrEqual, kAlways };

struct SamplerState {
  abi::InlineSampler inline_sampler;  // first, as SampledImage's; set by inline_sampler()
  FilterMode mag_filter = FilterMode::kNearest, min_filter = FilterMode::kNearest;
  MipmapMode mipmap_mode = MipmapMode::kNearest;
  AddressMode address[3] = {AddressMode::kRepeat, AddressMode::kRepeat, AddressMode::kRepeat};
  float lod_bias = 0.0f, min_lod = 0.0f, max_lod = 1000.0f;
  bool unnormalized = false;
  bool compare_enable = false;
  DepthCompareOp compare_op = DepthCompareOp::kNever;
  BorderColor border = BorderColor::kFloatTransparentBlack;
  uint32_t custom_border[4] = {0, 0, 0, 0};  // kFloatCustom: float bits, kIntCustom: int bits (RGBA)
  float max_anisotropy = 1.0f;  // > 1: anisotropyEnable with this maxAnisotropy (at most kMaxAnisotropy)
};

constexpr float kMaxAnisotropy = 16.0f;  // maxSamplerAnisotropy

// What the JIT's inline sampler may do with this view / sampler (see
// abi::InlineImage): kNone where it must call sample_group. The ICD stores
// them in the structs' first members once it has filled the rest (a struct
// changed later must be given them again).
abi::InlineImage inline_image(const SampledImage& img);
abi::InlineSampler inline_sampler(const SamplerState& s);

// Mosaic's log2 for LOD: exact for powers of two, |error| < 1e-5 elsewhere.
// x <= 0 gives -inf-like -1000 (so LOD clamps to min_lod), inf gives +1000.
float lod_log2(float x);

// One lane's sample, for the single-lane entry point the callbacks and the tests use.
struct SampleRequest {
  float coord[4] = {0, 0, 0, 0};  // s, t, r, array layer (as the view type uses them)
  float lod = 0.0f;               // lambda from compute_lambda (bias and min/max LOD applied)
  int32_t offset[3] = {0, 0, 0};
  float dref = 0.0f;
  bool compare = false;
  // Anisotropic filtering (float-kind formats): the mean of `probes` samples
  // at lod, at coord + axis * (i / (probes + 1) - 1/2) for i = 1..probes;
  // axis is the derivative of coord (s, t, r) along the footprint's major axis.
  uint32_t probes = 1;
  float axis[3] = {0, 0, 0};
};
// Samples at r.lod: level selection, filtering, swizzle. Writes 4 words (float
// bits, or int bits for integer formats).
void sample_lane(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t out[4]);
// textureGather at the view's base level (r.lod is ignored): the 4 texels of
// the bilinear footprint, whatever the filter, one component each after the
// swizzle (r.compare: the comparison results), in the spec's order i0j1, i1j1,
// i1j0, i0j0. `offsets` (textureGatherOffsets, or nullptr): texel i is i0j0 of
// the footprint at r.coord + offsets[i] instead.
void gather_lane(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t component,
                 const int32_t (*offsets)[2], uint32_t out[4]);
// lambda' = lambda_base + clamp(sampler bias + shader bias), clamped to [min_lod, max_lod].
float compute_lambda(const SamplerState& s, float lambda_base, float shader_bias);
// lambda_base from the derivatives of the normalized coordinates (cube: of the
// face's s, t): log2(max(|d/dx|, |d/dy|)) with the vectors scaled by level 0's size.
float lambda_from_gradients(const SampledImage& img, const float dx[3], const float dy[3]);
// "Texel Anisotropic Filtering", the spec's example method: with rho_x, rho_y
// the lengths of the texel-scaled derivative vectors, eta = min(rho_max /
// rho_min, max_anisotropy) (rho_min = 0: max_anisotropy), lambda_base =
// log2(rho_max / eta), and ceil(eta) probes along x when rho_x > rho_y, else y.
struct AnisotropicLod {
  float lambda_base = 0.0f;
  uint32_t probes = 1;
  bool major_y = false;
};
AnisotropicLod anisotropic_lod(const SampledImage& img, const float dx[3], const float dy[3], float max_anisotropy);

// The sample callback's work for one (image, sampler) pair and the lanes of
// op.mask: LOD per quad or lane, then each block of four lanes through the
// 4-lane path (raster/sampler_quad.h) where it takes it, else sample_lane per
// lane. `quads` false: every lane through sample_lane (tests compare the two).
// Returns the number of lanes the 4-lane path sampled.
uint32_t sample_group(const SampledImage& img, const SamplerState& s, const abi::ImageOperands& op, bool quads);
// Whether the 4-lane path takes (img, s) with these abi::ImageOperands flags.
bool quad_path_accepts(const SampledImage& img, const SamplerState& s, uint32_t flags);

// The callbacks compiled shaders call (see abi::ImageCallbacks); read / write /
// atomic are raster/storage_image.h's.
const abi::ImageCallbacks& image_callbacks();

}  // namespace mosaic::raster
