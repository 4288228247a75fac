#version 450
// Arrays of uniform and storage buffer descriptors indexed with dynamically
// uniform values (a permutation from push constants, inside a loop).
layout(local_size_x = 4) in;
layout(set = 0, binding = 0) uniform U { uvec4 v; } u[3];
layout(set = 0, binding = 1) buffer S { uint x[4]; } s[3];
layout(set = 0, binding = 2) buffer O { uint o[]; };
layout(push_constant) uniform P { uint perm[3]; } p;
void main() {
  uint k = gl_LocalInvocationID.x;
  for (uint i = 0; i < 3; ++i) {
    uint a = p.perm[i], b = p.perm[(i + 1) % 3];
    o[i * 4 + k] = u[a].v[k] * 1000u + s[b].x[k];
    s[b].x[k] += 1u;  // stores through a dynamically indexed descriptor
  }
}
