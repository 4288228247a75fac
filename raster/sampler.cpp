// Texel filtering per the Vulkan spec's "Texel Filtering", "Texel Coordinate
// Systems" and "Image Level(s) Selection" sections. See sampler.h for what is
// exact and what is not implemented yet.
#include "raster/sampler.h"

#include <cmath>
#include <cstring>

#include "raster/bc_decode.h"
#include "raster/sampler_lanes.h"
#include "raster/sampler_quad.h"
#include "raster/storage_image.h"

// tools/layout_bench compiles this file a second time with a tiled address
// function to measure the texel layout; the engine's images are linear
// (raster/README.md, "Texel layout").
// The 4-lane path addresses texels linearly, so that build takes none of it.
#ifndef MOSAIC_SAMPLER_TEXEL_ADDRESS
#define MOSAIC_SAMPLER_TEXEL_ADDRESS texel_address
constexpr bool kQuadPath = true;
#else
constexpr bool kQuadPath = false;
#endif

namespace mosaic::raster {

namespace {

float as_float(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint32_t as_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// floor() is exact in IEEE arithmetic, so it is the same everywhere; the int
// conversion is clamped so huge or NaN coordinates stay defined.
using lanes::floor_int;
using lanes::quantise8;
using lanes::wrap;

using lanes::round_even_int;

bool is_array(ViewType v) { return v == ViewType::k1DArray || v == ViewType::k2DArray || v == ViewType::kCubeArray; }
bool is_cube(ViewType v) { return v == ViewType::kCube || v == ViewType::kCubeArray; }
// Coordinates that address texels within a level (cube: the face's s, t).
uint32_t spatial_dims(ViewType v) {
  switch (v) {
    case ViewType::k1D: case ViewType::k1DArray: return 1;
    case ViewType::k3D: return 3;
    default: return 2;
  }
}
// Index of the layer coordinate in the shader's coordinate vector.
uint32_t layer_coord(ViewType v) { return v == ViewType::k1DArray ? 1 : v == ViewType::k2DArray ? 2 : 3; }

// Per face: which direction component gives sc, tc and ma, and their signs
// (spec table "Cube map face selection"), indexed by face (+X, -X, +Y, -Y, +Z, -Z).
struct FaceAxes {
  int sc, tc, ma;
  int sign_sc, sign_tc, sign_ma;
};
constexpr FaceAxes kFaceAxes[6] = {
    {2, 1, 0, -1, -1, 1}, {2, 1, 0, 1, -1, -1}, {0, 2, 1, 1, 1, 1},
    {0, 2, 1, 1, -1, -1}, {0, 1, 2, 1, -1, 1},  {0, 1, 2, -1, -1, -1},
};

// Major axis and face coordinates of a direction.
struct Face {
  uint32_t face;
  float sc, tc, ma;
  int axis_sc, axis_tc, axis_ma;
  float sign_sc, sign_tc;
};
Face select_face(const float r[3]) {
  float ax = std::fabs(r[0]), ay = std::fabs(r[1]), az = std::fabs(r[2]);
  uint32_t face = ax >= ay && ax >= az ? (r[0] >= 0.0f ? 0u : 1u) : ay >= az ? (r[1] >= 0.0f ? 2u : 3u)
                                                                             : (r[2] >= 0.0f ? 4u : 5u);
  const FaceAxes& a = kFaceAxes[face];
  Face f{face, 0, 0, 0, a.sc, a.tc, a.ma, float(a.sign_sc), float(a.sign_tc)};
  f.sc = f.sign_sc * r[a.sc];
  f.tc = f.sign_tc * r[a.tc];
  f.ma = r[a.ma];
  return f;
}

// Seamless cube edges (spec "Cube Map Edge Handling"): a texel one step past
// an edge of `face` (exactly one of x, y is -1 or size) is the adjacent face's
// edge texel. On the cube [-size, size]^3, texel centres sit at odd offsets
// 2i + 1 - size, so in integers: the coordinate past the edge becomes the new
// face's plane (+-size) and the old plane coordinate the first row of texel
// centres in from the edge (+-(size - 1)); the new face is the one whose
// major axis is the coordinate that went past.
void cube_fold(int32_t size, uint32_t& face, int32_t& x, int32_t& y) {
  const FaceAxes& a = kFaceAxes[face];
  int32_t p[3];
  p[a.ma] = a.sign_ma * (size - 1);
  p[a.sc] = a.sign_sc * (2 * x + 1 - size);
  p[a.tc] = a.sign_tc * (2 * y + 1 - size);
  const int over = (x < 0 || x >= size) ? a.sc : a.tc;
  p[over] = p[over] < 0 ? -size : size;
  face = uint32_t(2 * over + (p[over] < 0 ? 1 : 0));
  const FaceAxes& b = kFaceAxes[face];
  x = (b.sign_sc * p[b.sc] + size - 1) / 2;
  y = (b.sign_tc * p[b.tc] + size - 1) / 2;
}

// s = 0.5 * sc / |ma| + 0.5 and its derivative by the quotient rule.
float face_coord(float c, float ma) { return 0.5f * (c / std::fabs(ma)) + 0.5f; }
float face_deriv(float c, float dc, float ma, float dma) {
  float am = std::fabs(ma), dam = ma < 0.0f ? -dma : dma;
  return 0.5f * (dc * am - c * dam) / (am * am);
}
void project_gradient(const Face& f, const float d[3], float out[3]) {
  out[0] = face_deriv(f.sc, f.sign_sc * d[f.axis_sc], f.ma, d[f.axis_ma]);
  out[1] = face_deriv(f.tc, f.sign_tc * d[f.axis_tc], f.ma, d[f.axis_ma]);
  out[2] = 0.0f;
}

// Texel (x, y, z) of a level, in range: block-compressed formats decode their
// texel of the block (raster/bc_decode.h), the others decode_texel.
void load_texel(const FormatInfo& f, const Surface& surf, uint32_t x, uint32_t y, uint32_t z, uint32_t layer,
                TexelValue* v, uint32_t sample = 0) {
  const uint8_t* p =
      MOSAIC_SAMPLER_TEXEL_ADDRESS(surf, f.block_bytes, f.block_width, f.block_height, x, y, z, layer, sample);
  if (f.compression == Compression::BC) decode_bc_texel(f, p, x, y, v);
  else decode_texel(f, p, v);
}

// One texel of a level, after wrapping (coordinates < 0: border), with the
// depth comparison applied per texel as the spec orders it.
TexelValue texel(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t level, int32_t x,
                 int32_t y, int32_t z, uint32_t layer) {
  TexelValue v;
  if (x < 0 || y < 0 || z < 0) {
    v = lanes::border_value(img, s);
  } else {
    load_texel(*img.format, img.level[level], uint32_t(x), uint32_t(y), uint32_t(z), layer, &v);
    if (img.depth) {
      v.f[1] = v.f[2] = 0.0f;
      v.f[3] = 1.0f;
    }
  }
  if (r.compare) v = lanes::compare_texel(s.compare_op, lanes::depth_reference(img, r.dref), v);
  return v;
}

int32_t clamp_int(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : v > hi ? hi : v; }

// Texel (x, y) of a cube face (layer = face + 6 * cube), the edges seamless.
// Corner texels do not exist: as the spec recommends, they are the average of
// the three texels that meet there (integer formats: the face's own).
TexelValue cube_texel(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t level,
                      uint32_t layer, int32_t x, int32_t y) {
  const int32_t n = int32_t(img.level[level].width);
  x = clamp_int(x, -1, n);
  y = clamp_int(y, -1, n);
  const bool out_x = x < 0 || x >= n, out_y = y < 0 || y >= n;
  const uint32_t cube = layer - layer % 6;
  auto neighbour = [&](int32_t nx, int32_t ny) {
    uint32_t face = layer % 6;
    cube_fold(n, face, nx, ny);
    return texel(img, s, r, level, nx, ny, 0, cube + face);
  };
  if (!out_x && !out_y) return texel(img, s, r, level, x, y, 0, layer);
  if (out_x && out_y) {
    const int32_t cx = clamp_int(x, 0, n - 1), cy = clamp_int(y, 0, n - 1);
    TexelValue own = texel(img, s, r, level, cx, cy, 0, layer);
    if (img.format->kind != ValueKind::Float) return own;
    TexelValue a = neighbour(x, cy), b = neighbour(cx, y);
    for (int j = 0; j < 4; ++j) own.f[j] = (own.f[j] + a.f[j] + b.f[j]) * (1.0f / 3.0f);
    return own;
  }
  return neighbour(x, y);
}

// The texels the linear filter reads in each dimension (spec "Texel Coordinate
// Systems": i0 = floor(u - 0.5), i1 = i0 + 1) and the weight of i1, wrapped per
// address mode; cube faces are left unwrapped for cube_texel.
struct Footprint {
  int32_t i0[3] = {0, 0, 0}, i1[3] = {0, 0, 0};
  float w[3] = {0, 0, 0};
};
Footprint linear_footprint(const SampledImage& img, const SamplerState& s, const float* st, const int32_t* offset,
                           uint32_t level) {
  const Surface& surf = img.level[level];
  const int32_t size[3] = {int32_t(surf.width), int32_t(surf.height), int32_t(surf.depth)};
  const bool cube = is_cube(img.view_type);
  Footprint fp;
  for (uint32_t k = 0; k < spatial_dims(img.view_type); ++k)
    lanes::linear_texels(st[k], size[k], offset[k], s.unnormalized, s.address[k], !cube, fp.i0[k], fp.i1[k], fp.w[k]);
  return fp;
}

TexelValue footprint_texel(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t level,
                           uint32_t layer, const int32_t xyz[3]) {
  if (is_cube(img.view_type)) return cube_texel(img, s, r, level, layer, xyz[0], xyz[1]);
  return texel(img, s, r, level, xyz[0], xyz[1], xyz[2], layer);
}

// Filters one level: nearest or (bi/tri)linear within the level.
TexelValue sample_level(const SampledImage& img, const SamplerState& s, const SampleRequest& r, const float* st,
                        uint32_t layer, uint32_t level, FilterMode filter) {
  const uint32_t dims = spatial_dims(img.view_type);
  const bool linear = filter == FilterMode::kLinear && img.format->kind == ValueKind::Float;
  if (!linear) {
    const Surface& surf = img.level[level];
    const int32_t size[3] = {int32_t(surf.width), int32_t(surf.height), int32_t(surf.depth)};
    AddressMode mode[3] = {s.address[0], s.address[1], s.address[2]};
    if (is_cube(img.view_type)) mode[0] = mode[1] = AddressMode::kClampToEdge;  // nearest stays on its face
    int32_t i[3] = {0, 0, 0};
    for (uint32_t k = 0; k < dims; ++k) i[k] = lanes::nearest_texel(st[k], size[k], r.offset[k], s.unnormalized, mode[k]);
    return texel(img, s, r, level, i[0], i[1], i[2], layer);
  }
  const Footprint fp = linear_footprint(img, s, st, r.offset, level);
  return lanes::linear_sum<TexelValue>(dims, fp.w, [&](uint32_t c) {
    int32_t xyz[3] = {0, 0, 0};
    for (uint32_t k = 0; k < dims; ++k) xyz[k] = ((c >> k) & 1u) ? fp.i1[k] : fp.i0[k];
    return footprint_texel(img, s, r, level, layer, xyz);
  });
}

using lanes::swizzled;
using lanes::write_result;

}  // namespace

float lod_log2(float x) {
  if (!(x > 0.0f)) return -1000.0f;
  if (x > 3.0e38f) return 1000.0f;
  uint32_t b = as_bits(x);
  int32_t e = static_cast<int32_t>((b >> 23) & 0xffu);
  if (e == 0) {  // denormal: scale into the normal range first
    b = as_bits(x * 8388608.0f);
    e = static_cast<int32_t>((b >> 23) & 0xffu) - 23;
  }
  e -= 127;
  float m = as_float((b & 0x7fffffu) | 0x3f800000u);  // [1, 2)
  if (m > 1.41421356f) {
    m *= 0.5f;
    e += 1;
  }
  // ln(m) = 2 atanh(z), z = (m-1)/(m+1), |z| < 0.172: four odd terms are enough.
  float z = (m - 1.0f) / (m + 1.0f), z2 = z * z;
  float ln = z * (2.0f + z2 * (2.0f / 3.0f + z2 * (2.0f / 5.0f + z2 * (2.0f / 7.0f))));
  return static_cast<float>(e) + ln * 1.44269504f;
}

float compute_lambda(const SamplerState& s, float lambda_base, float shader_bias) {
  float bias = s.lod_bias + shader_bias;
  bias = bias < -16.0f ? -16.0f : bias > 16.0f ? 16.0f : bias;  // maxSamplerLodBias
  float l = lambda_base + bias;
  if (!(l >= s.min_lod)) l = s.min_lod;
  if (l > s.max_lod) l = s.max_lod;
  return l;
}

namespace {
// Squared lengths of the derivative vectors scaled by level 0's size.
void scaled_lengths(const SampledImage& img, const float dx[3], const float dy[3], float& rx, float& ry) {
  const uint32_t dims = spatial_dims(img.view_type);
  const float size[3] = {float(img.level[0].width), float(img.level[0].height), float(img.level[0].depth)};
  rx = 0.0f;
  ry = 0.0f;
  for (uint32_t k = 0; k < dims; ++k) {
    float a = dx[k] * size[k], b = dy[k] * size[k];
    rx += a * a;
    ry += b * b;
  }
}
}  // namespace

float lambda_from_gradients(const SampledImage& img, const float dx[3], const float dy[3]) {
  float rx, ry;
  scaled_lengths(img, dx, dy, rx, ry);
  // log2(max(sqrt(rx), sqrt(ry))) = 0.5 * log2(max(rx, ry)): no square root needed.
  return 0.5f * lod_log2(rx > ry ? rx : ry);
}

AnisotropicLod anisotropic_lod(const SampledImage& img, const float dx[3], const float dy[3], float max_anisotropy) {
  float rx, ry;
  scaled_lengths(img, dx, dy, rx, ry);
  AnisotropicLod a;
  a.major_y = !(rx > ry);
  const float rmax = a.major_y ? ry : rx, rmin = a.major_y ? rx : ry;
  // eta from the squared lengths; a NaN ratio (infinite or NaN derivatives)
  // takes the limit, so the probe count stays bounded.
  float eta = 1.0f;
  if (rmax > 0.0f) {
    const float ratio = std::sqrt(rmax / rmin);  // rmin = 0: +inf
    eta = ratio < max_anisotropy ? ratio : max_anisotropy;
    if (!(eta >= 1.0f)) eta = 1.0f;
  }
  a.probes = static_cast<uint32_t>(std::ceil(eta));
  // log2(rho_max / eta) = 0.5 * log2(rho_max^2 / eta^2).
  a.lambda_base = 0.5f * lod_log2(rmax / (eta * eta));
  return a;
}

namespace {
// Coordinates within a level (cube: the face's s, t) and the layer (cube:
// face + 6 * cube) of a request.
uint32_t lane_coords(const SampledImage& img, const SampleRequest& r, float st[3]) {
  st[0] = r.coord[0];
  st[1] = r.coord[1];
  st[2] = r.coord[2];
  uint32_t layer = 0;
  const ViewType vt = img.view_type;
  if (is_cube(vt)) {
    Face f = select_face(r.coord);
    st[0] = face_coord(f.sc, f.ma);
    st[1] = face_coord(f.tc, f.ma);
    layer = f.face;
  }
  if (is_array(vt)) {
    int32_t a = round_even_int(r.coord[layer_coord(vt)]);
    int32_t count = int32_t(is_cube(vt) ? img.layers / 6 : img.layers);
    a = a < 0 ? 0 : a >= count ? count - 1 : a;
    layer += uint32_t(a) * (is_cube(vt) ? 6u : 1u);
  }
  return layer;
}
}  // namespace

namespace {
// One isotropic sample at r.lod, before the swizzle. Inlined into both
// callers so that the isotropic path's code stays what it was before
// anisotropy existed (a shared call is one more frame per lane).
[[gnu::always_inline]] inline TexelValue filter_lane(const SampledImage& img, const SamplerState& s, const SampleRequest& r) {
  float st[3];
  const uint32_t layer = lane_coords(img, r, st);
  const lanes::LevelPick pick = lanes::pick_levels(img, s, r.lod);
  return lanes::filter_levels<TexelValue>(
      pick, [&](uint32_t level) { return sample_level(img, s, r, st, layer, level, pick.filter); });
}

// The mean of r.probes isotropic samples along r.axis (sampler.h), summed in
// probe order so every backend gets the same bits.
TexelValue filter_anisotropic(const SampledImage& img, const SamplerState& s, const SampleRequest& r) {
  const uint32_t dims = is_cube(img.view_type) ? 3 : spatial_dims(img.view_type);
  SampleRequest p = r;
  return lanes::anisotropic_mean<TexelValue>(r.probes, dims, r.coord, r.axis, [&](const float* c) {
    for (uint32_t k = 0; k < dims; ++k) p.coord[k] = c[k];
    return filter_lane(img, s, p);
  });
}
}  // namespace

void sample_lane(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t out[4]) {
  if (r.probes > 1 && img.format->kind == ValueKind::Float && !s.unnormalized)
    write_result(img, filter_anisotropic(img, s, r), out);
  else
    write_result(img, filter_lane(img, s, r), out);
}

void gather_lane(const SampledImage& img, const SamplerState& s, const SampleRequest& r, uint32_t component,
                 const int32_t (*offsets)[2], uint32_t out[4]) {
  float st[3];
  const uint32_t layer = lane_coords(img, r, st);
  // Result i is texel i of the footprint in the order i0j1, i1j1, i1j0, i0j0;
  // with four offsets it is texel i0j0 of the footprint at offsets[i].
  static constexpr bool kHiX[4] = {false, true, true, false}, kHiY[4] = {true, true, false, false};
  const uint32_t k = r.compare ? 0u : component & 3u;
  Footprint fp = linear_footprint(img, s, st, r.offset, 0);
  for (uint32_t i = 0; i < 4; ++i) {
    int32_t xyz[3];
    if (offsets) {
      const int32_t off[3] = {offsets[i][0], offsets[i][1], 0};
      fp = linear_footprint(img, s, st, off, 0);
      xyz[0] = fp.i0[0];
      xyz[1] = fp.i0[1];
    } else {
      xyz[0] = kHiX[i] ? fp.i1[0] : fp.i0[0];
      xyz[1] = kHiY[i] ? fp.i1[1] : fp.i0[1];
    }
    xyz[2] = 0;
    out[i] = swizzled(img, footprint_texel(img, s, r, 0, layer, xyz), k);
  }
}

// ---- SIMD group callbacks ---------------------------------------------------------

namespace {

struct Pair {
  const SampledImage* img;
  const SamplerState* smp;
};
Pair unpack(const abi::ImageDescriptor* d) {
  return {static_cast<const SampledImage*>(d->image), static_cast<const SamplerState*>(d->sampler)};
}

float lane_f(const uint32_t* a, uint32_t l) { return as_float(a[l]); }

void zero_lanes(const abi::ImageOperands* op) {
  for (uint32_t l = 0; l < op->lane_count; ++l)
    if ((op->mask >> l) & 1u)
      for (uint32_t k = 0; k < 4; ++k) op->result[k][l] = 0;
}

// The LOD of lane l, from explicit gradients or from the quad's lanes, and
// with anisotropy its probes and their axis (the coordinate derivative along
// the major axis; cube maps: of the direction, LOD from the face's s, t).
struct LaneLod {
  float base = 0.0f;
  uint32_t probes = 1;
  float axis[3] = {0, 0, 0};
};
LaneLod lane_lod(const SampledImage& img, float max_anisotropy, const abi::ImageOperands* op, uint32_t l) {
  LaneLod out;
  float dx[3] = {0, 0, 0}, dy[3] = {0, 0, 0}, c[3] = {0, 0, 0};
  uint32_t at = l;
  if (op->flags & abi::kImageGrad) {
    for (uint32_t k = 0; k < 3; ++k) {
      dx[k] = lane_f(op->grad_x[k], l);
      dy[k] = lane_f(op->grad_y[k], l);
    }
  } else {
    // Coarse derivatives, once per quad: lanes 4q+1 - 4q (x) and 4q+2 - 4q (y).
    at = l & ~3u;
    if (at + 2 >= op->lane_count) return out;
    for (uint32_t k = 0; k < 3; ++k) {
      dx[k] = lane_f(op->coord[k], at + 1) - lane_f(op->coord[k], at);
      dy[k] = lane_f(op->coord[k], at + 2) - lane_f(op->coord[k], at);
    }
  }
  float px[3] = {dx[0], dx[1], dx[2]}, py[3] = {dy[0], dy[1], dy[2]};
  if (is_cube(img.view_type)) {
    for (uint32_t k = 0; k < 3; ++k) c[k] = lane_f(op->coord[k], at);
    Face f = select_face(c);
    project_gradient(f, dx, px);
    project_gradient(f, dy, py);
  }
  if (!(max_anisotropy > 1.0f)) {
    out.base = lambda_from_gradients(img, px, py);
    return out;
  }
  const AnisotropicLod a = anisotropic_lod(img, px, py, max_anisotropy);
  out.base = a.lambda_base;
  out.probes = a.probes;
  const float* d = a.major_y ? dy : dx;
  // Only the coordinates that address texels move (not an array layer).
  const uint32_t dims = is_cube(img.view_type) ? 3 : spatial_dims(img.view_type);
  for (uint32_t k = 0; k < dims; ++k) out.axis[k] = d[k];
  return out;
}

}  // namespace

namespace {
// What a SIMD group's requests share: which LOD source applies.
struct GroupLod {
  float aniso = 1.0f;
  bool lod_matters = false, implicit = false, grad = false, lod = false, bias = false;
  GroupLod(const SampledImage& img, const SamplerState& s, uint32_t flags) {
    // With one level and one filter for magnification and minification,
    // lambda changes nothing: skip the derivatives (unless anisotropy needs them).
    aniso = s.unnormalized ? 1.0f : s.max_anisotropy;
    lod_matters = img.levels > 1 || s.min_filter != s.mag_filter || aniso > 1.0f;
    implicit = lod_matters && (flags & abi::kImageImplicitLod) != 0 && !s.unnormalized;
    lod = (flags & abi::kImageLod) != 0;
    grad = !lod && lod_matters && (flags & abi::kImageGrad) && !s.unnormalized;
    bias = (flags & abi::kImageBias) != 0;
  }
  // Whether every lane of a quad gets the same LOD (from the quad's coordinates).
  bool per_quad() const { return !lod && !grad && !bias; }
};

// Lane l's lambda (bias and min/max LOD applied), probes and axis; `quad` is
// lane_lod of l's quad, computed when implicit LOD needs it.
struct LaneLambda {
  float lod = 0.0f;
  uint32_t probes = 1;
  const float* axis = nullptr;  // 3 floats, or nullptr (0, 0, 0)
};
LaneLambda lane_lambda(const SampledImage& img, const SamplerState& s, const GroupLod& g, const abi::ImageOperands* op,
                       uint32_t l, const LaneLod& quad, LaneLod& own) {
  LaneLambda out;
  float base = 0.0f;
  if (g.lod) {
    base = lane_f(op->lod, l);  // explicit LOD: isotropic
  } else if (g.grad) {
    own = lane_lod(img, g.aniso, op, l);
    base = own.base;
    out.probes = own.probes;
    out.axis = own.axis;
  } else if (g.implicit) {
    base = quad.base;
    out.probes = quad.probes;
    out.axis = quad.axis;
  }
  out.lod = compute_lambda(s, base, g.bias ? lane_f(op->lod, l) : 0.0f);
  return out;
}

// Lane l's request for sample_lane.
void lane_request(const abi::ImageOperands* op, uint32_t l, const LaneLambda& lambda, SampleRequest& r) {
  for (uint32_t k = 0; k < 4; ++k) r.coord[k] = lane_f(op->coord[k], l);
  if (op->flags & abi::kImageOffset)
    for (uint32_t k = 0; k < 3; ++k) r.offset[k] = static_cast<int32_t>(op->offset[k][l]);
  r.compare = (op->flags & abi::kImageDref) != 0;
  r.dref = lane_f(op->dref, l);
  r.lod = lambda.lod;
  r.probes = lambda.probes;
  if (lambda.axis)
    for (uint32_t k = 0; k < 3; ++k) r.axis[k] = lambda.axis[k];
}

// The 4-lane path's request for lanes b..b+3 (inactive lanes take the first
// active lane's values); false when the lanes' LODs or probes differ.
bool quad_request(const SampledImage& img, const SamplerState& s, const GroupLod& g, const abi::ImageOperands* op,
                  uint32_t b, uint32_t active, const LaneLod& quad, QuadRequest& q) {
  const uint32_t first = b + uint32_t(__builtin_ctz(active));
  LaneLod own;
  const LaneLambda f = lane_lambda(img, s, g, op, first, quad, own);
  q.lod = f.lod;
  q.probes = f.probes;
  for (uint32_t k = 0; k < 3; ++k) q.axis[k] = f.axis ? f.axis[k] : 0.0f;
  if (!g.per_quad()) {
    for (uint32_t l = first + 1; l < b + 4; ++l) {
      if (!((active >> (l - b)) & 1u)) continue;
      LaneLod other;
      const LaneLambda o = lane_lambda(img, s, g, op, l, quad, other);
      if (std::memcmp(&o.lod, &f.lod, 4) != 0 || o.probes != f.probes) return false;
      if (f.probes > 1 && std::memcmp(o.axis, f.axis, 3 * sizeof(float)) != 0) return false;
    }
  }
  const bool offsets = (op->flags & abi::kImageOffset) != 0;
  if (active == 0xfu) {  // the lanes' operands are contiguous
    for (int k = 0; k < 3; ++k) std::memcpy(&q.coord[k], op->coord[k] + b, 16);
    for (int k = 0; k < 2; ++k) {
      if (offsets) std::memcpy(&q.offset[k], op->offset[k] + b, 16);
      else q.offset[k] = lanes::I4{};
    }
    std::memcpy(&q.dref, op->dref + b, 16);
    return true;
  }
  for (uint32_t i = 0; i < 4; ++i) {
    const uint32_t l = ((active >> i) & 1u) ? b + i : first;
    for (int k = 0; k < 3; ++k) q.coord[k][i] = lane_f(op->coord[k], l);
    for (int k = 0; k < 2; ++k) q.offset[k][i] = offsets ? static_cast<int32_t>(op->offset[k][l]) : 0;
    q.dref[i] = lane_f(op->dref, l);
  }
  return true;
}
}  // namespace

uint32_t sample_group(const SampledImage& img, const SamplerState& smp, const abi::ImageOperands& ops, bool quads) {
  const abi::ImageOperands* op = &ops;
  const GroupLod g(img, smp, op->flags);
  const uint32_t n = op->lane_count < abi::kMaxSimdWidth ? op->lane_count : abi::kMaxSimdWidth;
  const uint32_t lanes_mask = op->mask & (n >= 32 ? ~0u : (1u << n) - 1u);
  // Blocks of four lanes (a quad) through the 4-lane path where it takes
  // them, the other lanes one by one; implicit LOD once per quad.
  QuadSampler quad_path;
  const bool use_quads = kQuadPath && quads && quad_path.init(img, smp, op->flags);
  uint32_t taken = 0;  // lanes of the 4-lane path
  for (uint32_t b = 0; b < n; b += 4) {
    const uint32_t active = (lanes_mask >> b) & 0xfu;
    if (!active) continue;
    LaneLod quad_lod;
    if (g.implicit && !g.lod && !g.grad) quad_lod = lane_lod(img, g.aniso, op, b);
    QuadRequest q;
    if (use_quads && quad_request(img, smp, g, op, b, active, quad_lod, q) &&
        quad_path.sample(q, active, op->result, b)) {
      taken |= active << b;
      continue;
    }
    for (uint32_t l = b; l < b + 4; ++l) {
      if (!((active >> (l - b)) & 1u)) continue;
      LaneLod own;
      SampleRequest r;
      lane_request(op, l, lane_lambda(img, smp, g, op, l, quad_lod, own), r);
      uint32_t out[4];
      sample_lane(img, smp, r, out);
      for (uint32_t k = 0; k < 4; ++k) op->result[k][l] = out[k];
    }
  }
  return uint32_t(__builtin_popcount(taken));
}

bool quad_path_accepts(const SampledImage& img, const SamplerState& s, uint32_t flags) {
  QuadSampler q;
  return q.init(img, s, flags);
}

namespace {

void cb_sample(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  Pair p = unpack(d);
  if (!p.img || !p.smp || !p.img->format) return zero_lanes(op);
  sample_group(*p.img, *p.smp, *op, true);
}

void cb_gather(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  Pair p = unpack(d);
  if (!p.img || !p.smp || !p.img->format) return zero_lanes(op);
  const bool multi = (op->flags & abi::kImageGatherOffsets) != 0;
  for (uint32_t l = 0; l < op->lane_count; ++l) {
    if (!((op->mask >> l) & 1u)) continue;
    SampleRequest r;
    for (uint32_t k = 0; k < 4; ++k) r.coord[k] = lane_f(op->coord[k], l);
    if (op->flags & abi::kImageOffset)
      for (uint32_t k = 0; k < 2; ++k) r.offset[k] = static_cast<int32_t>(op->offset[k][l]);
    r.compare = (op->flags & abi::kImageDref) != 0;
    r.dref = lane_f(op->dref, l);
    uint32_t out[4];
    gather_lane(*p.img, *p.smp, r, op->component, multi ? op->gather_offsets : nullptr, out);
    for (uint32_t k = 0; k < 4; ++k) op->result[k][l] = out[k];
  }
}

void cb_fetch(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  const SampledImage* img = static_cast<const SampledImage*>(d->image);
  if (!img || !img->format) return zero_lanes(op);
  const uint32_t dims = img->view_type == ViewType::kCube || img->view_type == ViewType::kCubeArray
                            ? 2 : spatial_dims(img->view_type);
  const bool arrayed = is_array(img->view_type) || is_cube(img->view_type);
  for (uint32_t l = 0; l < op->lane_count; ++l) {
    if (!((op->mask >> l) & 1u)) continue;
    int32_t c[3] = {0, 0, 0};
    // Multisampled images (texelFetch of a sampler2DMS): `lod` is the sample, the level 0.
    const bool ms = op->flags & abi::kImageSample;
    int32_t level = !ms && (op->flags & abi::kImageLod) ? static_cast<int32_t>(op->lod[l]) : 0;
    const uint32_t sample = ms ? op->lod[l] : 0u;
    bool ok = level >= 0 && uint32_t(level) < img->levels && sample < img->level[0].samples;
    for (uint32_t k = 0; k < dims; ++k) {
      c[k] = static_cast<int32_t>(op->coord[k][l]);
      if (op->flags & abi::kImageOffset) c[k] += static_cast<int32_t>(op->offset[k][l]);
    }
    int32_t layer = arrayed ? static_cast<int32_t>(op->coord[dims][l]) : 0;
    TexelValue v;
    v.u[0] = v.u[1] = v.u[2] = v.u[3] = 0;
    if (ok) {
      const Surface& s = img->level[level];
      const int32_t size[3] = {int32_t(s.width), int32_t(s.height), int32_t(s.depth)};
      for (uint32_t k = 0; k < dims; ++k) ok = ok && c[k] >= 0 && c[k] < size[k];
      ok = ok && layer >= 0 && uint32_t(layer) < img->layers;
      if (ok) {
        load_texel(*img->format, s, uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2]), uint32_t(layer), &v, sample);
        if (img->depth) {
          v.f[1] = v.f[2] = 0.0f;
          v.f[3] = 1.0f;
        }
      }
    }
    // Outside the view (robustImageAccess2, robustBufferAccess2 for texel
    // buffers): zero with the format's missing components substituted.
    if (!ok) v = zero_texel(*img->format);  // depth planes: (0, 0, 0, 1)
    uint32_t out[4];
    write_result(*img, v, out);
    for (uint32_t k = 0; k < 4; ++k) op->result[k][l] = out[k];
  }
}

void cb_query(const abi::ImageDescriptor* d, abi::ImageQuery q, const abi::ImageOperands* op) {
  const SampledImage* img = static_cast<const SampledImage*>(d->image);
  if (!img || !img->format) return zero_lanes(op);
  for (uint32_t l = 0; l < op->lane_count; ++l) {
    if (!((op->mask >> l) & 1u)) continue;
    uint32_t out[4] = {0, 0, 0, 0};
    if (q == abi::ImageQuery::kLevels) {
      out[0] = img->levels;
    } else if (q == abi::ImageQuery::kSamples) {
      out[0] = img->level[0].samples;
    } else {
      uint32_t level = (op->flags & abi::kImageLod) ? op->lod[l] : 0;
      if (level < img->levels) {
        const Surface& s = img->level[level];
        const uint32_t layers = is_cube(img->view_type) ? img->layers / 6 : img->layers;
        switch (img->view_type) {
          case ViewType::k1D: out[0] = s.width; break;
          case ViewType::k1DArray: out[0] = s.width; out[1] = layers; break;
          case ViewType::k2D: case ViewType::kCube: out[0] = s.width; out[1] = s.height; break;
          case ViewType::k2DArray: case ViewType::kCubeArray: out[0] = s.width; out[1] = s.height; out[2] = layers; break;
          case ViewType::k3D: out[0] = s.width; out[1] = s.height; out[2] = s.depth; break;
        }
      }
    }
    for (uint32_t k = 0; k < 4; ++k) op->result[k][l] = out[k];
  }
}

const abi::ImageCallbacks kCallbacks = {cb_sample, cb_fetch, cb_query, storage_read, storage_write, storage_atomic,
                                        cb_gather};

}  // namespace

const abi::ImageCallbacks& image_callbacks() { return kCallbacks; }

}  // namespace mosaic::raster
