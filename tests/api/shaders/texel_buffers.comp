#version 450
// Texel buffers: texelFetch from a uniform texel buffer, atomics and
// load/store on storage texel buffers, and their sizes; invocations past a
// buffer's end read 0 and write nothing.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform samplerBuffer utb;           // RGBA8 UNORM
layout(set = 0, binding = 1, r32ui) uniform uimageBuffer counts;  // R32_UINT
layout(set = 0, binding = 2, rgba32f) uniform imageBuffer vecs;   // RGBA32F
layout(set = 0, binding = 3) buffer Out { vec4 fetched[128]; uint sizes[4]; };
void main() {
  int i = int(gl_GlobalInvocationID.x);
  fetched[i] = texelFetch(utb, i);
  imageAtomicAdd(counts, i % 5, uint(i));
  vec4 v = imageLoad(vecs, i);
  imageStore(vecs, i, v * 3.0 + 1.0);
  if (i == 0) {
    sizes[0] = uint(textureSize(utb));
    sizes[1] = uint(imageSize(counts));
    sizes[2] = uint(imageSize(vecs));
  }
}
