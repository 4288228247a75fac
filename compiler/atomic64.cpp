// 64-bit integer atomics: the one implementation both backends call.
#include "compiler/atomic64.h"

#include <atomic>
#include <cstring>

#include "compiler/image_call.h"
#include "compiler/ir_eval.h"

namespace mosaic::ir {

uint64_t atomic64_apply(Op kind, uint64_t old, uint64_t v, uint64_t cmp) {
  auto s = [](uint64_t x) { return static_cast<int64_t>(x); };
  switch (kind) {
    case Op::kAtomicAdd: return old + v;
    case Op::kAtomicSub: return old - v;
    case Op::kAtomicSMin: return s(v) < s(old) ? v : old;
    case Op::kAtomicSMax: return s(v) > s(old) ? v : old;
    case Op::kAtomicUMin: return v < old ? v : old;
    case Op::kAtomicUMax: return v > old ? v : old;
    case Op::kAtomicAnd: return old & v;
    case Op::kAtomicOr: return old | v;
    case Op::kAtomicXor: return old ^ v;
    case Op::kAtomicExchange: case Op::kStore: return v;
    case Op::kAtomicCompareExchange: return old == cmp ? v : old;
    default: return old;  // kLoad
  }
}

void atomic64_lane(const Program& p, const Inst& in, const abi::Resources& res, uint8_t* shared, uint64_t shared_size,
                   bool helper, uint32_t off, uint32_t desc, const uint32_t value[2], const uint32_t cmp[2],
                   uint32_t result[2]) {
  const Op kind = in.imm2 < p.atomics64.size() ? p.atomics64[in.imm2].op : Op::kLoad;
  uint8_t* at = nullptr;
  switch (in.space) {
    case Space::kStorageBuffer: {
      const abi::Descriptor* d = descriptor_element(p, res, in.imm, desc);
      if (d && d->buffer.data && uint64_t(off) + 8 <= d->buffer.size) at = d->buffer.data + off;
      break;
    }
    case Space::kWorkgroup:
      if (shared && uint64_t(off) + 8 <= shared_size) at = shared + off;
      break;
    case Space::kPhysical: {  // both words inside the device's device-address buffers
      const uint64_t addr = eval::W64(off, desc);
      uint8_t* lo = eval::physical_word(res, addr);
      if (lo && addr <= ~uint64_t(0) - 8 && eval::physical_word(res, addr + 4)) at = lo;
      break;
    }
    default: break;
  }
  const bool writes = kind != Op::kLoad;
  if (!at || (writes && helper)) {
    if (kind != Op::kStore) result[0] = result[1] = 0;
    return;
  }
  const uint64_t v = eval::W64(value[0], value[1]), c = eval::W64(cmp[0], cmp[1]);
  uint64_t old;
  if (in.space != Space::kWorkgroup && (reinterpret_cast<uintptr_t>(at) & 7) == 0) {
    std::atomic_ref<uint64_t> cell(*reinterpret_cast<uint64_t*>(at));
    if (kind == Op::kLoad) {
      old = cell.load();
    } else if (kind == Op::kStore || kind == Op::kAtomicExchange) {
      old = cell.exchange(v);
    } else {
      old = cell.load();
      while (!cell.compare_exchange_weak(old, atomic64_apply(kind, old, v, c))) {
      }
    }
  } else {  // workgroup memory (one thread), or an unaligned buffer address (the spec requires 8)
    std::memcpy(&old, at, 8);
    if (writes) {
      const uint64_t nv = atomic64_apply(kind, old, v, c);
      std::memcpy(at, &nv, 8);
    }
  }
  if (kind != Op::kStore) {
    result[0] = eval::lo32(old);
    result[1] = eval::hi32(old);
  }
}

}  // namespace mosaic::ir
