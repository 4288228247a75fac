#version 450
// An inline uniform block written after its set was bound (update after bind),
// copied to a storage buffer (descriptor_indexing_images_test.cpp).
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) uniform A { uvec4 v; } a;
layout(set = 0, binding = 1) buffer O { uvec4 o; };
void main() { o = a.v; }
