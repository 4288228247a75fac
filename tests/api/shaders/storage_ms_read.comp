#version 450
// Reads back every sample of the two multisampled storage images of
// storage_ms_write.comp: pixel = invocation (32), one vec4 and one uint per sample.
layout(local_size_x = 32) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2DMS img;
layout(set = 0, binding = 1, r32ui) uniform uimage2DMS counts;
layout(set = 0, binding = 2) buffer Out { vec4 colour[128]; uint count[128]; };
void main() {
  uint i = gl_LocalInvocationID.x;
  ivec2 p = ivec2(i % 8u, i / 8u);
  for (int s = 0; s < 4; ++s) {
    colour[i * 4u + uint(s)] = imageLoad(img, p, s);
    count[i * 4u + uint(s)] = imageLoad(counts, p, s).x;
  }
}
