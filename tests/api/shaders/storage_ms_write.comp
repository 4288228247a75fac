#version 450
#extension GL_ARB_shader_texture_image_samples : require
// Multisampled storage images (8x4, 4 samples): invocation i of 256 (4
// workgroups) stores sample (i / 32) % 4 of pixel i % 32 (i < 128), and every
// invocation adds i + 1 to that sample of the r32ui image.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, rgba32f) uniform writeonly image2DMS img;
layout(set = 0, binding = 1, r32ui) uniform uimage2DMS counts;
layout(set = 0, binding = 2) buffer Out { int samples[2]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  ivec2 p = ivec2(i % 8u, (i / 8u) % 4u);
  int s = int((i / 32u) % 4u);
  if (i < 128u) imageStore(img, p, s, vec4(float(p.x) * 0.25 + float(s), float(p.y) * 0.5 - float(s), float(s) * 0.125, float(1 + p.x + 8 * p.y)));
  imageAtomicAdd(counts, p, s, i + 1u);
  if (i == 0u) {
    samples[0] = imageSamples(img);
    samples[1] = imageSamples(counts);
  }
}
