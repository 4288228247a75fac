#version 450
#extension GL_EXT_samplerless_texture_functions : require
// texelFetch of every sample of storage_ms_write.comp's multisampled colour
// image, through a sampled-image descriptor (pixel = invocation, 32 of them),
// and textureSamples; an out-of-range sample reads zero.
layout(local_size_x = 32) in;
layout(set = 0, binding = 0) uniform texture2DMS img;
layout(set = 0, binding = 1) buffer Out { vec4 colour[128]; vec4 outside[32]; int samples; };
void main() {
  uint i = gl_LocalInvocationID.x;
  ivec2 p = ivec2(i % 8u, i / 8u);
  for (int s = 0; s < 4; ++s) colour[i * 4u + uint(s)] = texelFetch(img, p, s);
  outside[i] = texelFetch(img, p, 4 + int(i));
  if (i == 0u) samples = textureSamples(img);
}
