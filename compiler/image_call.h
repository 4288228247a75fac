// One Image instruction for one SIMD group, shared by every backend: the
// interpreter and the JIT hand over where each operand's lanes are, and this
// calls raster's ImageCallbacks once per distinct (image, sampler) descriptor
// pair among the active lanes. Keeping the dispatch in one place means a new
// image operation is added once, for all backends.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"

namespace mosaic {

// The register operands of an ImageInst by position, the order in which
// backends hand over their lanes (the JIT spills operand i to slot i of its
// image area, so the runtime finds every operand without a search).
enum ImageOperand : uint32_t {
  kOperandImageIndex,
  kOperandSamplerIndex,
  kOperandCoord,                    // 4
  kOperandLod = kOperandCoord + 4,
  kOperandGradX,                    // 3
  kOperandGradY = kOperandGradX + 3,
  kOperandOffset = kOperandGradY + 3,
  kOperandDref = kOperandOffset + 3,
  kOperandTexel,                    // 4
  kOperandResult = kOperandTexel + 4,
  kImageOperandCount = kOperandResult + 4,  // the results are last
};
// The ImageInst's operand registers in ImageOperand order: its Reg fields
// from image_index to result[] are declared in that order, so one copy.
inline void image_operands(const ir::ImageInst& ii, ir::Reg out[kImageOperandCount]) {
  using ir::ImageInst;
  static_assert(offsetof(ImageInst, result) - offsetof(ImageInst, image_index) ==
                kOperandResult * sizeof(ir::Reg), "ImageInst's operand fields moved");
  static_assert(offsetof(ImageInst, coord) - offsetof(ImageInst, image_index) == kOperandCoord * sizeof(ir::Reg) &&
                offsetof(ImageInst, lod) - offsetof(ImageInst, image_index) == kOperandLod * sizeof(ir::Reg) &&
                offsetof(ImageInst, grad_x) - offsetof(ImageInst, image_index) == kOperandGradX * sizeof(ir::Reg) &&
                offsetof(ImageInst, grad_y) - offsetof(ImageInst, image_index) == kOperandGradY * sizeof(ir::Reg) &&
                offsetof(ImageInst, offset) - offsetof(ImageInst, image_index) == kOperandOffset * sizeof(ir::Reg) &&
                offsetof(ImageInst, dref) - offsetof(ImageInst, image_index) == kOperandDref * sizeof(ir::Reg) &&
                offsetof(ImageInst, texel) - offsetof(ImageInst, image_index) == kOperandTexel * sizeof(ir::Reg) &&
                offsetof(ImageInst, sampler_index) - offsetof(ImageInst, image_index) == sizeof(ir::Reg),
                "ImageInst's operand fields are not in ImageOperand order");
  std::memcpy(out, &ii.image_index, kImageOperandCount * sizeof(ir::Reg));
}

// Where each operand's lanes are for this call: at[i] is an array of at least
// `lane_count` words for operand i (writable for the results); an operand
// that is kNoReg must point at zeros. Backends set every entry (no zeroing first).
struct ImageLanes {
  uint32_t* at[kImageOperandCount];
};

// lane_count <= abi::kMaxSimdWidth; lanes whose bit is clear in `mask` are
// neither read nor written. Lanes set in `helpers` (fragment helper
// invocations) take part in reads but not in image writes and atomics, whose
// results for them are 0.
void call_image(const ir::Program& p, const ir::ImageInst& ii, const abi::Resources& res,
                uint32_t lane_count, uint32_t mask, const ImageLanes& lanes, uint32_t helpers = 0);

// The descriptor of `slot`'s element `index`, or nullptr when unbound/out of range.
const abi::Descriptor* descriptor_element(const ir::Program& p, const abi::Resources& res, uint32_t slot,
                                          uint32_t index);

}  // namespace mosaic
