// Interpreter: image instructions, one call_image (compiler/image_call.h) per
// SIMD group of the L lockstep lanes.
#include "compiler/image_call.h"
#include "compiler/interp_state.h"

namespace mosaic::interp {
using namespace ir;

namespace {
struct GroupRegs {
  State* s;
  uint32_t base;
};
uint32_t* group_reg(void* ctx, Reg r) {
  auto* g = static_cast<GroupRegs*>(ctx);
  return g->s->reg(r) + (r == kNoReg ? 0 : g->base);
}
}  // namespace

void exec_image(State& s, const Inst& in, const uint8_t* m) {
  const ImageInst& ii = s.p.images[in.imm];
  const uint32_t L = s.lanes, W = s.width;
  for (uint32_t base = 0; base < L; base += W) {
    const uint32_t n = L - base < W ? L - base : W;
    uint32_t mask = 0, helpers = 0;
    for (uint32_t l = 0; l < n; ++l) {
      if (m[base + l]) mask |= 1u << l;
      if (s.helper[base + l]) helpers |= 1u << l;
    }
    if (!mask) continue;
    GroupRegs g{&s, base};
    call_image(s.p, ii, s.res, n, mask, RegLanes{group_reg, &g}, helpers);
  }
}

}  // namespace mosaic::interp
