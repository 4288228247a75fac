#version 450
// Out-of-bounds accesses (robustBufferAccess): invocation i reads element i of
// a storage and a uniform block bound with 16-element ranges, and stores to
// element i of another 16-element storage range.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) buffer In { uint a[]; } in_;
layout(set = 0, binding = 1) uniform U { uvec4 v[16]; } u;  // larger than the bound range
layout(set = 0, binding = 2) buffer W { uint w[]; } out_w;
layout(set = 0, binding = 3) buffer O { uint o[]; };
void main() {
  uint i = gl_LocalInvocationID.x;
  o[i] = in_.a[i];
  o[64 + i] = u.v[i / 4][i % 4];
  out_w.w[i] = 1000u + i;
}
