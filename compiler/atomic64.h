// 64-bit integer atomics (shaderBufferInt64Atomics, shaderSharedInt64Atomics).
// A SPIR-V atomic on a 64-bit integer is one Atomic64 instruction; its value,
// comparator and result register pairs live in Program::atomics64 (ir.h), as
// an image instruction's operands live in Program::images. Both backends run
// it through atomic64_lane, so the memory rule is one implementation: storage
// buffer and physical accesses are sequentially consistent 8-byte hardware
// atomics (std::atomic_ref<uint64_t>), as the 32-bit ones are (ir_eval.h
// atomic_buffer_word); workgroup memory belongs to one worker thread, which
// runs the workgroup's invocations in order, so a plain read-modify-write is
// atomic there.
#pragma once
#include <cstdint>

#include "compiler/ir.h"
#include "compiler/shader_abi.h"

namespace mosaic::ir {

// The new value of a 64-bit atomic from the old one (Atomic* kinds; kLoad
// keeps it, kStore stores `v`).
uint64_t atomic64_apply(Op kind, uint64_t old, uint64_t v, uint64_t cmp);

// One lane of an Atomic64 instruction. `off`/`desc` are the lane's offset and
// descriptor index (kPhysical: the address words); out-of-bounds accesses
// read 0 and write nothing, helper lanes do not write. `result` gets the old
// value's words (not for kStore).
void atomic64_lane(const Program& p, const Inst& in, const abi::Resources& res, uint8_t* shared, uint64_t shared_size,
                   bool helper, uint32_t off, uint32_t desc, const uint32_t value[2], const uint32_t cmp[2],
                   uint32_t result[2]);

}  // namespace mosaic::ir
