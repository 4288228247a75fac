// Interpreter: image instructions, one call_image (compiler/image_call.h) per
// SIMD group of the L lockstep lanes.
#include "compiler/image_call.h"
#include "compiler/interp_state.h"

namespace mosaic::interp {
using namespace ir;

void exec_image(State& s, const Inst& in, const uint8_t* m) {
  const ImageInst& ii = s.p.images[in.imm];
  Reg regs[kImageOperandCount];
  image_operands(ii, regs);
  const uint32_t L = s.lanes, W = s.width;
  for (uint32_t base = 0; base < L; base += W) {
    const uint32_t n = L - base < W ? L - base : W;
    uint32_t mask = 0, helpers = 0;
    for (uint32_t l = 0; l < n; ++l) {
      if (m[base + l]) mask |= 1u << l;
      if (s.helper[base + l]) helpers |= 1u << l;
    }
    if (!mask) continue;
    ImageLanes lanes;
    for (uint32_t i = 0; i < kImageOperandCount; ++i)
      lanes.at[i] = s.reg(regs[i]) + (regs[i] == kNoReg ? 0 : base);
    call_image(s.p, ii, s.res, n, mask, lanes, helpers);
  }
}

}  // namespace mosaic::interp
