#version 450
// Counts its invocations: 4 x 2 per workgroup.
layout(local_size_x = 4, local_size_y = 2) in;
layout(set = 0, binding = 0) buffer Count { uint n; };
void main() { atomicAdd(n, 1u); }
