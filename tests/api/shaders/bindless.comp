#version 450
// Descriptor indexing: each invocation indexes arrays of uniform buffers,
// sampled images and a runtime-sized (variable-count) array of storage
// buffers with its own index (nonuniformEXT), loads, stores and lengths
// (descriptor_indexing_test.cpp).
#extension GL_EXT_nonuniform_qualifier : require
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform U { uint k; } ubos[4];
layout(set = 0, binding = 2) uniform usampler2D texs[6];  // partially bound: 0..3 written
layout(set = 0, binding = 3) buffer S { uint v[]; } ssbos[];
void main() {
  uint i = gl_LocalInvocationID.x;
  uint b = (i * 7u) % 5u;
  uint t = (i * 3u + 1u) % 4u;
  o[i * 4 + 0] = ssbos[nonuniformEXT(b)].v[i];
  o[i * 4 + 1] = ubos[nonuniformEXT(t)].k;
  o[i * 4 + 2] = texelFetch(texs[nonuniformEXT(t)], ivec2(0), 0).r;
  o[i * 4 + 3] = uint(ssbos[nonuniformEXT(b)].v.length());
  ssbos[nonuniformEXT(b)].v[16 + i] = i * 10u + b;
}
