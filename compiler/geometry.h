// EmitVertex / EndPrimitive of a geometry SIMD group, shared by every backend:
// the interpreter (interp_memory.cpp) and the JIT (mosaic_jit_emit) hand over
// the output slot table and the active lanes, and geometry_emit records the
// vertices in abi::GeometryOutput. One lane is one input primitive x
// invocation; its vertices stay in emission order, strips cut where
// EndPrimitive was called (stream 0 only: no geometry streams).
#pragma once
#include <cstdint>

#include "compiler/shader_abi.h"

namespace mosaic {

// kind 0 (EmitVertex): for every lane l < lane_count in `mask`, appends
// outputs[g.slots[k]][l] (0 where the slot or its table entry is absent) as
// the lane's next vertex, unless it already has g.max_vertices. kind 1
// (EndPrimitive): the lane's next vertex begins a new strip. No-op when g is null.
void geometry_emit(abi::GeometryOutput* g, uint32_t* const* outputs, uint32_t kind, uint32_t lane_count,
                   uint32_t mask);

}  // namespace mosaic
