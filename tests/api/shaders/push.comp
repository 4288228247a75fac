#version 450
// Push descriptors: v = v * 2 + add, with both buffers pushed (set 1) and
// re-pushed between dispatches (push_descriptor_test.cpp); * 2 makes the order show.
layout(local_size_x = 8) in;
layout(set = 1, binding = 0) uniform Add { uint add; };
layout(set = 1, binding = 1) buffer V { uint v[8]; };
void main() {
  uint i = gl_LocalInvocationID.x;
  v[i] = v[i] * 2u + add + i;
}
