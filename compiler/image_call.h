// One Image instruction for one SIMD group, shared by every backend: the
// interpreter and the JIT hand over where each register's lanes are, and this
// calls raster's ImageCallbacks once per distinct (image, sampler) descriptor
// pair among the active lanes. Keeping the dispatch in one place means a new
// image operation is added once, for all backends.
#pragma once
#include <cstdint>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"

namespace mosaic {

// Where the lanes of a register are for this call: `at(ctx, r)` returns an
// array of at least `lane_count` words (writable for result registers); it is
// only asked about registers the instruction names (ImageInst::for_each_src
// and result[]), and kNoReg must give an array of zeros.
struct RegLanes {
  uint32_t* (*at)(void* ctx, ir::Reg r) = nullptr;
  void* ctx = nullptr;
};

// lane_count <= abi::kMaxSimdWidth; lanes whose bit is clear in `mask` are
// neither read nor written. Lanes set in `helpers` (fragment helper
// invocations) take part in reads but not in image writes and atomics, whose
// results for them are 0.
void call_image(const ir::Program& p, const ir::ImageInst& ii, const abi::Resources& res,
                uint32_t lane_count, uint32_t mask, const RegLanes& regs, uint32_t helpers = 0);

// The descriptor of `slot`'s element `index`, or nullptr when unbound/out of range.
const abi::Descriptor* descriptor_element(const ir::Program& p, const abi::Resources& res, uint32_t slot,
                                          uint32_t index);

}  // namespace mosaic
