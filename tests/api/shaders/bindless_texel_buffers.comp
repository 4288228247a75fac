#version 450
// Descriptor indexing over texel buffers (descriptor_indexing_images_test.cpp):
// each invocation picks its own uniform texel buffer and its own storage
// texel buffer of a variable-count, partially bound runtime array (elements
// 1 and 3 are holes no invocation accesses) with non-uniform indices.
#extension GL_EXT_nonuniform_qualifier : require
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1) uniform usamplerBuffer utbs[3];  // R32_UINT
layout(set = 0, binding = 2, r32ui) uniform uimageBuffer stbs[];
void main() {
  uint i = gl_LocalInvocationID.x;
  uint u = (i * 5u + 2u) % 3u;
  uint s = (i % 3u) * 2u;  // 0, 2 or 4
  o[i * 5 + 0] = texelFetch(utbs[nonuniformEXT(u)], int(i)).r;
  o[i * 5 + 1] = uint(textureSize(utbs[nonuniformEXT(u)]));
  o[i * 5 + 2] = imageLoad(stbs[nonuniformEXT(s)], int(i)).r;
  imageStore(stbs[nonuniformEXT(s)], int(16 + i), uvec4(i * 7u + s));
  o[i * 5 + 3] = imageAtomicOr(stbs[nonuniformEXT(s)], 40, 1u << i);
  o[i * 5 + 4] = uint(imageSize(stbs[nonuniformEXT(s)]));
}
