#version 450
// Descriptor indexing over storage images (descriptor_indexing_images_test.cpp):
// each invocation picks its own image of a partially bound array with a
// non-uniform index, loads a texel, stores one and adds to a counter texel.
#extension GL_EXT_nonuniform_qualifier : require
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1, r32ui) uniform uimage2D imgs[6];  // 0..3 written, 4 and 5 never accessed
void main() {
  uint i = gl_LocalInvocationID.x;
  uint k = (i * 3u + 1u) % 4u;
  o[i * 3 + 0] = imageLoad(imgs[nonuniformEXT(k)], ivec2(i, 0)).r;
  imageStore(imgs[nonuniformEXT(k)], ivec2(i, 1), uvec4(i * 100u + k));
  o[i * 3 + 1] = imageAtomicAdd(imgs[nonuniformEXT(k)], ivec2(0, 2), i + 1u);
  o[i * 3 + 2] = uint(imageSize(imgs[nonuniformEXT(k)]).x);
}
