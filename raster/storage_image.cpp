// Storage image and texel buffer access (see storage_image.h).
#include "raster/storage_image.h"

#include <atomic>
#include <cstdint>

#include "raster/format_ids.h"
#include "raster/sampler.h"

namespace mosaic::raster {

namespace {

// `subpass`: an input attachment read, where the depth or stencil plane of a
// depth/stencil attachment is read too (its view has one aspect).
const SampledImage* storage_of(const abi::ImageDescriptor* d, bool subpass = false) {
  const auto* img = static_cast<const SampledImage*>(d->image);
  // Only plain colour formats are storage formats; anything else reads as unbound.
  if (!img || !img->format || img->format->compression != Compression::None || img->format->multi_planar ||
      ((img->format->has_depth || img->format->has_stencil) && !subpass))
    return nullptr;
  return img;
}

// The texel lane l addresses, or nullptr when it is outside the view. Input
// attachments of several samples read sample coord[3], multisampled storage
// images the sample in `lod`.
uint8_t* texel_of(const SampledImage& img, const abi::ImageOperands* op, uint32_t l) {
  const Surface& s = img.level[0];
  const uint32_t c0 = op->coord[0][l], c1 = op->coord[1][l], c2 = op->coord[2][l];
  uint32_t x = c0, y = 0, z = 0, layer = 0;
  switch (img.view_type) {
    case ViewType::k1D: break;
    case ViewType::k1DArray: layer = c1; break;
    case ViewType::k2D: y = c1; break;
    case ViewType::k3D: y = c1; z = c2; break;
    case ViewType::k2DArray: case ViewType::kCube: case ViewType::kCubeArray: y = c1; layer = c2; break;
  }
  // Multisampled images (2D only): the sample index; an invalid one reads 0
  // and drops writes, like coordinates outside the view.
  const uint32_t sample = (op->flags & abi::kImageSample)                         ? op->lod[l]
                          : (op->flags & abi::kImageSubpass) && s.samples > 1 ? op->coord[3][l]
                                                                               : 0u;
  // Negative coordinates wrap to huge unsigned values, so one compare each.
  if (x >= s.width || y >= s.height || z >= s.depth || layer >= img.layers || sample >= s.samples) return nullptr;
  const FormatInfo& f = *img.format;
  return texel_address(s, f.block_bytes, 1, 1, x, y, z, layer, sample);
}

bool active(const abi::ImageOperands* op, uint32_t l) { return (op->mask >> l) & 1u; }

uint32_t apply(abi::ImageAtomicOp a, uint32_t old, uint32_t v, uint32_t cmp) {
  using A = abi::ImageAtomicOp;
  const int32_t so = static_cast<int32_t>(old), sv = static_cast<int32_t>(v);
  switch (a) {
    case A::kAdd: return old + v;
    case A::kSub: return old - v;
    case A::kSMin: return sv < so ? v : old;
    case A::kSMax: return sv > so ? v : old;
    case A::kUMin: return v < old ? v : old;
    case A::kUMax: return v > old ? v : old;
    case A::kAnd: return old & v;
    case A::kOr: return old | v;
    case A::kXor: return old ^ v;
    case A::kExchange: case A::kStore: return v;
    case A::kCompareExchange: return old == cmp ? v : old;
    case A::kLoad: return old;
  }
  return old;
}

}  // namespace

bool storage_atomic_format(FormatId id) { return id == fmt::R32_UINT || id == fmt::R32_SINT; }

void storage_read(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  const SampledImage* img = storage_of(d, op->flags & abi::kImageSubpass);
  for (uint32_t l = 0; l < op->lane_count; ++l) {
    if (!active(op, l)) continue;
    const uint8_t* p = img ? texel_of(*img, op, l) : nullptr;
    TexelValue v;
    v.u[0] = v.u[1] = v.u[2] = v.u[3] = 0;  // null descriptor (nullDescriptor): (0, 0, 0, 0)
    if (p) decode_texel(*img->format, p, &v);
    else if (img) v = zero_texel(*img->format);  // outside the view (robustImageAccess2)
    for (uint32_t k = 0; k < 4; ++k) op->result[k][l] = v.u[k];
  }
}

void storage_write(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  const SampledImage* img = storage_of(d);
  if (!img) return;
  for (uint32_t l = 0; l < op->lane_count; ++l) {
    if (!active(op, l)) continue;
    uint8_t* p = texel_of(*img, op, l);
    if (!p) continue;
    TexelValue v;
    for (uint32_t k = 0; k < 4; ++k) v.u[k] = op->texel[k][l];
    encode_texel(*img->format, v, p);
  }
}

void storage_atomic(const abi::ImageDescriptor* d, const abi::ImageOperands* op) {
  const SampledImage* img = storage_of(d);
  const bool ok = img && storage_atomic_format(img->format->id);
  const auto a = static_cast<abi::ImageAtomicOp>(op->atomic);
  for (uint32_t l = 0; l < op->lane_count; ++l) {
    if (!active(op, l)) continue;
    uint8_t* p = ok ? texel_of(*img, op, l) : nullptr;
    uint32_t old = 0;
    // A texel buffer at an offset breaking minTexelBufferOffsetAlignment could
    // leave the texel unaligned; atomic_ref needs alignment, so it is dropped.
    if (p && (reinterpret_cast<uintptr_t>(p) & 3u) == 0) {
      std::atomic_ref<uint32_t> t(*reinterpret_cast<uint32_t*>(p));
      const uint32_t v = op->texel[0][l], cmp = op->texel[1][l];
      if (a == abi::ImageAtomicOp::kLoad) {
        old = t.load();
      } else if (a == abi::ImageAtomicOp::kStore) {
        t.store(v);
      } else {
        old = t.load(std::memory_order_relaxed);
        while (!t.compare_exchange_weak(old, apply(a, old, v, cmp))) {
        }
      }
    }
    op->result[0][l] = old;
    op->result[1][l] = op->result[2][l] = op->result[3][l] = 0;
  }
}

}  // namespace mosaic::raster
