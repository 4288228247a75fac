// The one format table (DESIGN §1): texel layout, block size and the conversion of
// every core Vulkan format to and from float / int / uint. The table itself is
// generated from the <formats> section of vk.xml; conversions are written here.
#pragma once
#include <cstdint>

namespace mosaic::raster {

// Numerically equal to VkFormat, so the ICD converts with a cast; raster/ never
// includes a Vulkan header.
using FormatId = uint32_t;

enum class NumericType : uint8_t { None, Unorm, Snorm, Uscaled, Sscaled, Uint, Sint, Ufloat, Sfloat, Srgb };
enum class Channel : uint8_t { R, G, B, A, D, S };

// How a texel reads back in a shader or a clear value: as float, int32 or uint32.
enum class ValueKind : uint8_t { Float, Sint, Uint };

enum class Compression : uint8_t { None, BC, ETC2, EAC, ASTC };

struct FormatComponent {
  Channel channel;
  uint8_t bits;       // 0 for compressed formats
  uint16_t bit_offset;  // from the least significant bit of the packed word, or from byte 0
  NumericType type;
};

struct FormatInfo {
  FormatId id;
  const char* name;         // "VK_FORMAT_R8G8B8A8_UNORM"
  uint8_t block_bytes;      // bytes of one texel block (as stored in memory and in buffers)
  uint8_t block_width, block_height, block_depth;
  uint8_t packed_bits;      // 8/16/32 for packed formats, else 0
  uint8_t component_count;
  FormatComponent components[4];  // in the order the format name lists them
  Compression compression;
  ValueKind kind;
  bool has_depth, has_stencil;
  bool srgb;
  bool multi_planar;        // YCbCr formats: listed but not supported
  const char* compat_class; // vk.xml's format class ("32-bit", "BC1_RGB", "D24S8"):
                            // formats of one class are view- and copy-compatible
};

// nullptr for VK_FORMAT_UNDEFINED and for formats not in the table.
const FormatInfo* format_info(FormatId id);

// Depth/stencil images are stored planar: a depth plane and a stencil plane. These
// name the format of each plane, which is also the layout of the depth or stencil
// aspect in buffer copies: D16 -> D16_UNORM, D24 -> X8_D24_UNORM_PACK32,
// D32 -> D32_SFLOAT, stencil -> S8_UINT. 0 (UNDEFINED) when the aspect is absent.
FormatId depth_plane_format(FormatId id);
FormatId stencil_plane_format(FormatId id);

// A texel value in RGBA order. Components a format lacks read as 0, 0, 0 and 1
// (1 as float or as integer per the kind).
struct TexelValue {
  union {
    float f[4];
    int32_t i[4];
    uint32_t u[4];
  };
};

// Uncompressed colour formats, and the depth/stencil plane formats (D16_UNORM,
// X8_D24_UNORM_PACK32, D32_SFLOAT read depth into lane 0 as float; S8_UINT reads
// stencil into lane 0 as uint); not compressed or multi-planar formats. Decoding
// gives floats for UNORM/SNORM/SRGB (sRGB decoded to linear; alpha stays linear)/
// SCALED/FLOAT formats, int32 for SINT and uint32 for UINT. 64-bit integer
// components clamp into the 32-bit lanes, 64-bit floats round to float.
// Constants for the ids are generated into "raster/format_ids.h" (fmt::R8_UNORM, ...).
void decode_texel(const FormatInfo& f, const void* src, TexelValue* out);
// What a texel whose stored components are all zero reads as: 0 in the
// components the format has, (0, 0, 1) for missing G, B, A. Out-of-bounds reads
// under robustBufferAccess2 / robustImageAccess2 and vertex attributes from
// null or too-short vertex buffers give this (the spec's component substitution).
// Any format, compressed ones too.
TexelValue zero_texel(const FormatInfo& f);
// Encoding rounds to nearest (ties away from zero for UNORM/SNORM/SCALED), clamps
// to the format's range (integers too: a uint32 of 300 writes 255 to R8_UINT), and
// for sRGB encodes linear to sRGB, correctly rounded. Floats to 16/11/10-bit
// floats round to nearest even; 11/10-bit floats follow the spec (negative -> 0,
// finite overflow -> largest finite, NaN -> NaN), E5B9G9R9 the spec's shared
// exponent algorithm. A clear colour's block for fill_texels is encode_texel's output.
void encode_texel(const FormatInfo& f, const TexelValue& v, void* dst);

// Depth planes (D16_UNORM, X8_D24_UNORM_PACK32, D32_SFLOAT).
float decode_depth(FormatId plane, const void* src);
void encode_depth(FormatId plane, float depth, void* dst);

// What raster/ implements for a format; the ICD derives the Vulkan format
// properties from this and nothing else. Grows as the engine does. Now: transfer
// for every non-multi-planar format (compressed: block copies); blit src/dst for
// uncompressed colour and depth/stencil formats except those with 64-bit
// components (they would lose bits in TexelValue; the spec requires no blits for
// them); blit_linear for float-kind colour formats. Linear tiling: colour
// formats only (no depth/stencil, no compressed). sampled: optimal tiling, the
// uncompressed formats blits take plus depth formats and the BC formats
// raster/bc_decode.h decodes; sampled_linear: float-kind colour formats and
// those BC formats. storage (optimal tiling) and storage_texel_buffer: the spec's
// required storage formats plus the extended ones; storage_atomic: R32_UINT /
// R32_SINT; uniform_texel_buffer: the colour formats blits take, except sRGB.
struct FormatCaps {
  bool transfer;          // copies, clears
  bool blit_src, blit_dst;
  bool blit_linear;       // linear filter as blit source
  bool sampled, sampled_linear, storage, storage_atomic;
  bool color_attachment, color_blend, depth_stencil_attachment;
  bool vertex_buffer, uniform_texel_buffer, storage_texel_buffer;
};
FormatCaps format_caps(FormatId id, bool linear_tiling);

// Iteration over the table (for tests and for the format-property queries).
int format_count();
const FormatInfo& format_at(int index);

}  // namespace mosaic::raster
