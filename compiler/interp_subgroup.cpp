// Interpreter: subgroup instructions, one subgroup_apply (compiler/subgroup.h)
// per SIMD group of the L lockstep lanes.
#include "compiler/interp_state.h"
#include "compiler/subgroup.h"

namespace mosaic::interp {
using namespace ir;

void exec_subgroup(State& s, const Inst& in, const uint8_t* m) {
  const uint32_t L = s.lanes, W = s.width;
  const uint32_t* a = s.reg(in.src[0]);
  const uint32_t* b = s.reg(in.src[1]);
  uint32_t* d = s.reg(in.dst);
  uint32_t out[abi::kMaxSimdWidth];
  for (uint32_t base = 0; base < L; base += W) {
    const uint32_t n = L - base < W ? L - base : W;
    uint32_t mask = 0;
    for (uint32_t l = 0; l < n; ++l)
      if (m[base + l]) mask |= 1u << l;
    if (!mask) continue;
    subgroup_apply(in.imm, in.imm2, n, mask, out, a + base, b + base);
    for (uint32_t l = 0; l < n; ++l)
      if ((mask >> l) & 1u) d[base + l] = out[l];
  }
}

}  // namespace mosaic::interp
