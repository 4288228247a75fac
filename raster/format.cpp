// Table access, plane formats and capabilities. The table is generated from vk.xml
// (raster/gen/gen_formats.py) and sorted by FormatId.
#include "raster/format.h"

#include <algorithm>
#include <iterator>

#include "raster/bc_decode.h"
#include "raster/format_ids.h"
#include "raster/storage_image.h"

namespace mosaic::raster {
namespace {

constexpr FormatInfo kFormats[] = {
#include "format_table.inc"
};
constexpr int kCount = int(std::size(kFormats));

constexpr bool sorted() {
  for (int i = 1; i < kCount; ++i)
    if (kFormats[i - 1].id >= kFormats[i].id) return false;
  return true;
}
static_assert(sorted(), "format table must be sorted by id");
// Core formats 1..184 sit at index id - 1, so the common lookup is direct.
static_assert(kFormats[0].id == 1 && kFormats[183].id == 184);

bool has_64bit_component(const FormatInfo& f) {
  for (int i = 0; i < f.component_count; ++i)
    if (f.components[i].bits == 64) return true;
  return false;
}

// Storage image formats: the spec's required formats (Required Format Support,
// STORAGE_IMAGE_BIT) plus the shaderStorageImageExtendedFormats list; each is
// round-tripped through imageLoad/imageStore in tests/api/storage_image_test.cpp.
bool storage_format(FormatId id) {
  switch (id) {
    case fmt::R8G8B8A8_UNORM: case fmt::R8G8B8A8_SNORM: case fmt::R8G8B8A8_UINT: case fmt::R8G8B8A8_SINT:
    case fmt::R16G16B16A16_UINT: case fmt::R16G16B16A16_SINT: case fmt::R16G16B16A16_SFLOAT:
    case fmt::R32_UINT: case fmt::R32_SINT: case fmt::R32_SFLOAT:
    case fmt::R32G32_UINT: case fmt::R32G32_SINT: case fmt::R32G32_SFLOAT:
    case fmt::R32G32B32A32_UINT: case fmt::R32G32B32A32_SINT: case fmt::R32G32B32A32_SFLOAT:
    // shaderStorageImageExtendedFormats
    case fmt::R16G16_SFLOAT: case fmt::B10G11R11_UFLOAT_PACK32: case fmt::R16_SFLOAT:
    case fmt::R16G16B16A16_UNORM: case fmt::A2B10G10R10_UNORM_PACK32: case fmt::R16G16_UNORM:
    case fmt::R8G8_UNORM: case fmt::R16_UNORM: case fmt::R8_UNORM:
    case fmt::R16G16B16A16_SNORM: case fmt::R16G16_SNORM: case fmt::R8G8_SNORM: case fmt::R16_SNORM:
    case fmt::R8_SNORM: case fmt::R16G16_SINT: case fmt::R8G8_SINT: case fmt::R16_SINT: case fmt::R8_SINT:
    case fmt::A2B10G10R10_UINT_PACK32: case fmt::R16G16_UINT: case fmt::R8G8_UINT: case fmt::R16_UINT:
    case fmt::R8_UINT:
      return true;
    default:
      return false;
  }
}

}  // namespace

const FormatInfo* format_info(FormatId id) {
  if (id >= 1 && id <= 184) return &kFormats[id - 1];
  auto it = std::lower_bound(std::begin(kFormats), std::end(kFormats), id,
                             [](const FormatInfo& f, FormatId v) { return f.id < v; });
  return it != std::end(kFormats) && it->id == id ? &*it : nullptr;
}

FormatId depth_plane_format(FormatId id) {
  switch (id) {
    case fmt::D16_UNORM: case fmt::D16_UNORM_S8_UINT: return fmt::D16_UNORM;
    case fmt::X8_D24_UNORM_PACK32: case fmt::D24_UNORM_S8_UINT: return fmt::X8_D24_UNORM_PACK32;
    case fmt::D32_SFLOAT: case fmt::D32_SFLOAT_S8_UINT: return fmt::D32_SFLOAT;
    default: return fmt::UNDEFINED;
  }
}

FormatId stencil_plane_format(FormatId id) {
  switch (id) {
    case fmt::S8_UINT: case fmt::D16_UNORM_S8_UINT: case fmt::D24_UNORM_S8_UINT:
    case fmt::D32_SFLOAT_S8_UINT: return fmt::S8_UINT;
    default: return fmt::UNDEFINED;
  }
}

FormatCaps format_caps(FormatId id, bool linear_tiling) {
  FormatCaps caps{};
  const FormatInfo* f = format_info(id);
  if (!f || f->multi_planar) return caps;
  const bool ds = f->has_depth || f->has_stencil;
  const bool compressed = f->compression != Compression::None;
  // Linear tiling: colour formats only, as most drivers report.
  if (linear_tiling && (ds || compressed)) return caps;
  caps.transfer = true;
  // Compressed: block copies; the sampler decodes the BC formats bc_decode
  // covers (optimal tiling), with linear filtering (they decode to float).
  if (compressed) {
    caps.sampled = caps.sampled_linear = f->compression == Compression::BC && bc_decodable(id);
    caps.blit_src = caps.sampled;  // raster/blit.cpp decodes BC sources (textureCompressionBC requires BLIT_SRC)
    caps.blit_linear = caps.sampled;
    return caps;
  }
  // The renderer's tile buffers load and store depth/stencil planes directly.
  caps.depth_stencil_attachment = ds;
  // 64-bit components do not fit TexelValue's 32-bit lanes without loss, so they
  // get copies only (the spec requires no blits for them).
  if (has_64bit_component(*f)) return caps;
  caps.blit_src = caps.blit_dst = true;
  caps.blit_linear = !ds && f->kind == ValueKind::Float;
  // The sampler (raster/sampler.cpp) reads every format decode_texel covers,
  // with optimal tiling (linear-tiled sampling is untested). Depth is sampled
  // nearest only (with or without compare); stencil-only images are not sampled.
  if (!linear_tiling) {
    caps.sampled = !ds || f->has_depth;
    caps.sampled_linear = !ds && f->kind == ValueKind::Float;
  }
  if (ds) return caps;
  // Colour attachments go through encode_texel/decode_texel, so every colour
  // format the conversions cover renders; shared-exponent is not renderable in
  // Vulkan. Blending works in float, so it needs a float-kind format.
  caps.color_attachment = id != fmt::E5B9G9R9_UFLOAT_PACK32;
  caps.color_blend = caps.color_attachment && f->kind == ValueKind::Float;
  // Vertex fetch decodes attributes with the same conversions.
  caps.vertex_buffer = true;
  // Storage images and texel buffers (raster/storage_image.cpp) convert with
  // decode_texel / encode_texel; uniform texel buffers are fetched by the
  // sampler's fetch (the sampled formats' decoding, tested for every format in
  // tests/raster/sampler_test.cpp); atomics need a 32-bit
  // integer texel.
  // Images: optimal tiling only (linear-tiled storage is untested).
  caps.storage = !linear_tiling && storage_format(id);
  caps.storage_atomic = caps.storage && storage_atomic_format(id);
  caps.storage_texel_buffer = storage_format(id);
  caps.uniform_texel_buffer = !f->srgb;  // texel buffers do no sRGB decoding
  return caps;
}

int format_count() { return kCount; }
const FormatInfo& format_at(int index) { return kFormats[index]; }

}  // namespace mosaic::raster
