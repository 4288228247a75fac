#include "compiler/image_call.h"

namespace mosaic {
using namespace ir;

const abi::Descriptor* descriptor_element(const Program& p, const abi::Resources& res, uint32_t slot,
                                          uint32_t index) {
  if (slot >= p.bindings.size() || !res.sets) return nullptr;
  const Binding& b = p.bindings[slot];
  if (b.set >= res.set_count) return nullptr;
  const abi::DescriptorSet& set = res.sets[b.set];
  if (b.binding >= set.binding_count || !set.bindings) return nullptr;
  const abi::DescriptorBinding& db = set.bindings[b.binding];
  if (index >= db.count || !db.elements) return nullptr;
  return &db.elements[index];
}

namespace {
void zero_results(const abi::ImageOperands& op, uint32_t n, uint32_t lanes) {
  for (uint32_t l = 0; l < n; ++l)
    if ((lanes >> l) & 1u)
      for (int k = 0; k < 4; ++k) op.result[k][l] = 0;
}
}  // namespace

void call_image(const Program& p, const ImageInst& ii, const abi::Resources& res, uint32_t n, uint32_t mask,
                const ImageLanes& lanes, uint32_t helpers) {
  const uint32_t* const* at = lanes.at;
  const uint32_t* img_idx = at[kOperandImageIndex];
  const uint32_t* smp_idx = at[kOperandSamplerIndex];
  abi::ImageOperands op;
  op.lane_count = n;
  op.flags = ii.flags;
  for (int k = 0; k < 4; ++k) {
    op.coord[k] = at[kOperandCoord + k];
    op.result[k] = lanes.at[kOperandResult + k];
    op.texel[k] = at[kOperandTexel + k];
  }
  for (int k = 0; k < 3; ++k) {
    op.grad_x[k] = at[kOperandGradX + k];
    op.grad_y[k] = at[kOperandGradY + k];
    op.offset[k] = at[kOperandOffset + k];
  }
  op.lod = at[kOperandLod];
  op.dref = at[kOperandDref];
  op.atomic = static_cast<uint32_t>(ii.atomic);
  op.component = ii.component;
  if (ii.flags & abi::kImageGatherOffsets)
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) op.gather_offsets[i][k] = ii.gather_offsets[i][k];
  uint32_t pending = mask & (n >= 32 ? ~0u : (1u << n) - 1);
  if (image_op_writes(ii.kind) && (pending & helpers)) {
    zero_results(op, n, pending & helpers);
    pending &= ~helpers;
  }
  while (pending) {
    const uint32_t first = static_cast<uint32_t>(__builtin_ctz(pending));
    const uint32_t ia = img_idx[first], sa = smp_idx[first];
    // Constant indices (no index registers, the usual case): one descriptor pair for the group.
    uint32_t same = pending;
    if (ii.image_index != kNoReg || ii.sampler_index != kNoReg) {
      same = 0;
      for (uint32_t l = first; l < n; ++l)
        if (((pending >> l) & 1u) && img_idx[l] == ia && smp_idx[l] == sa) same |= 1u << l;
    }
    pending &= ~same;
    op.mask = same;
    abi::ImageDescriptor d;
    const abi::Descriptor* e = descriptor_element(p, res, ii.image_slot, ia);
    if (e) d.image = e->image.image;
    if (ii.sampler_slot != ~0u) {
      const abi::Descriptor* se = descriptor_element(p, res, ii.sampler_slot, sa);
      d.sampler = se ? se->image.sampler : nullptr;
    }
    const abi::ImageCallbacks* cb = res.images;
    const bool sampled = ii.kind == ImageOpKind::kSample || ii.kind == ImageOpKind::kGather;
    bool ok = cb && e && d.image && (!sampled || d.sampler);
    // Callback tables from before storage images may lack these: zeros, no writes.
    if (ii.kind == ImageOpKind::kRead) ok = ok && cb->read;
    if (ii.kind == ImageOpKind::kWrite) ok = ok && cb->write;
    if (ii.kind == ImageOpKind::kAtomic) ok = ok && cb->atomic;
    if (ii.kind == ImageOpKind::kGather) ok = ok && cb->gather;
    if (ok && ii.kind == ImageOpKind::kSample) cb->sample(&d, &op);
    else if (ok && ii.kind == ImageOpKind::kFetch) cb->fetch(&d, &op);
    else if (ok && ii.kind == ImageOpKind::kQuerySize) cb->query(&d, abi::ImageQuery::kSize, &op);
    else if (ok && ii.kind == ImageOpKind::kQueryLevels) cb->query(&d, abi::ImageQuery::kLevels, &op);
    else if (ok && ii.kind == ImageOpKind::kQuerySamples) cb->query(&d, abi::ImageQuery::kSamples, &op);
    else if (ok && ii.kind == ImageOpKind::kRead) cb->read(&d, &op);
    else if (ok && ii.kind == ImageOpKind::kWrite) cb->write(&d, &op);
    else if (ok && ii.kind == ImageOpKind::kAtomic) cb->atomic(&d, &op);
    else if (ok && ii.kind == ImageOpKind::kGather) cb->gather(&d, &op);
    else zero_results(op, n, same);  // no descriptor or no sampler: zeros, never a crash
  }
}

}  // namespace mosaic
