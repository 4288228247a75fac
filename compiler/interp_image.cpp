// Interpreter: image instructions. Each SIMD group of W lanes calls raster's
// callbacks once per distinct (image, sampler) descriptor pair among its active
// lanes, so non-uniform descriptor indexing costs a call per distinct pair.
#include "compiler/interp_state.h"

namespace mosaic::interp {
using namespace ir;

namespace {

const abi::Descriptor* element(State& s, uint32_t slot, uint32_t index) {
  if (slot >= s.p.bindings.size() || !s.res.sets) return nullptr;
  const Binding& b = s.p.bindings[slot];
  if (b.set >= s.res.set_count) return nullptr;
  const abi::DescriptorSet& set = s.res.sets[b.set];
  if (b.binding >= set.binding_count || !set.bindings) return nullptr;
  const abi::DescriptorBinding& db = set.bindings[b.binding];
  if (index >= db.count || !db.elements) return nullptr;
  return &db.elements[index];
}

}  // namespace

void exec_image(State& s, const Inst& in, const uint8_t* m) {
  const ImageInst& ii = s.p.images[in.imm];
  const uint32_t L = s.lanes, W = s.width;
  const uint32_t* img_idx = s.reg(ii.image_index);
  const uint32_t* smp_idx = s.reg(ii.sampler_index);
  for (uint32_t base = 0; base < L; base += W) {
    const uint32_t n = L - base < W ? L - base : W;
    abi::ImageOperands op;
    op.lane_count = n;
    op.flags = ii.flags;
    for (int k = 0; k < 4; ++k) {
      op.coord[k] = s.reg(ii.coord[k]) + base;
      op.result[k] = s.reg(ii.result[k]) + base;
    }
    for (int k = 0; k < 3; ++k) {
      op.grad_x[k] = s.reg(ii.grad_x[k]) + base;
      op.grad_y[k] = s.reg(ii.grad_y[k]) + base;
      op.offset[k] = s.reg(ii.offset[k]) + base;
    }
    op.lod = s.reg(ii.lod) + base;
    op.dref = s.reg(ii.dref) + base;
    uint32_t pending = 0;
    for (uint32_t l = 0; l < n; ++l)
      if (m[base + l]) pending |= 1u << l;
    while (pending) {
      const uint32_t first = static_cast<uint32_t>(__builtin_ctz(pending));
      const uint32_t ia = img_idx[base + first], sa = smp_idx[base + first];
      uint32_t same = 0;
      for (uint32_t l = first; l < n; ++l)
        if (((pending >> l) & 1u) && img_idx[base + l] == ia && smp_idx[base + l] == sa) same |= 1u << l;
      pending &= ~same;
      op.mask = same;
      abi::ImageDescriptor d;
      const abi::Descriptor* e = element(s, ii.image_slot, ia);
      if (e) d.image = e->image.image;
      if (ii.sampler_slot != ~0u) {
        const abi::Descriptor* se = element(s, ii.sampler_slot, sa);
        d.sampler = se ? se->image.sampler : nullptr;
      }
      const abi::ImageCallbacks* cb = s.res.images;
      bool ok = cb && e && d.image && (ii.kind != ImageOpKind::kSample || d.sampler);
      if (ok && ii.kind == ImageOpKind::kSample) cb->sample(&d, &op);
      else if (ok && ii.kind == ImageOpKind::kFetch) cb->fetch(&d, &op);
      else if (ok && ii.kind == ImageOpKind::kQuerySize) cb->query(&d, abi::ImageQuery::kSize, &op);
      else if (ok && ii.kind == ImageOpKind::kQueryLevels) cb->query(&d, abi::ImageQuery::kLevels, &op);
      else if (ok && ii.kind == ImageOpKind::kQuerySamples) cb->query(&d, abi::ImageQuery::kSamples, &op);
      else
        for (uint32_t l = 0; l < n; ++l)  // no descriptor or no sampler: zeros, never a crash
          if ((same >> l) & 1u)
            for (int k = 0; k < 4; ++k) op.result[k][l] = 0;
    }
  }
}

}  // namespace mosaic::interp
