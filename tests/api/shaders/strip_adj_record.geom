#version 450
// Records every input primitive: gl_PrimitiveIDIn and the vertex index of
// each of its six vertices, in a slot taken with an atomic (so primitives
// arriving twice or not at all show up); emits nothing.
layout(triangles_adjacency) in;
layout(points, max_vertices = 1) out;
layout(location = 0) flat in uint vid[];
layout(set = 0, binding = 0, std430) buffer Records {
  uint count;
  uint rec[];
};
void main() {
  uint slot = atomicAdd(count, 1u);
  if (slot >= 4096u) return;
  rec[slot * 8u] = uint(gl_PrimitiveIDIn);
  for (int i = 0; i < 6; ++i) rec[slot * 8u + 1u + uint(i)] = vid[i];
  rec[slot * 8u + 7u] = 0x5eedu;
}
