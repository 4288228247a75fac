#version 450
// robustBufferAccess2 / robustImageAccess2 / nullDescriptor: every kind of
// descriptor read at indices on both sides of its exact bounds, stores past a
// storage buffer's range, and size queries (robustness2_test.cpp).
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) readonly buffer S { uint s[]; };
layout(set = 0, binding = 1) uniform U { uvec4 u[4]; };
layout(set = 0, binding = 2) uniform usamplerBuffer utb;          // R32_UINT
layout(set = 0, binding = 3, rgba8) uniform readonly imageBuffer stb;  // R8G8B8A8_UNORM
layout(set = 0, binding = 4, r32f) uniform readonly image2D img;  // R32_SFLOAT
layout(set = 0, binding = 5) uniform sampler2D tex;               // R8G8_UNORM
layout(set = 0, binding = 6) writeonly buffer W { uint w[]; };
layout(set = 0, binding = 7) buffer Out { uvec4 o[]; };
void main() {
  uint i = gl_LocalInvocationID.x;
  int x = int(i) - 4;
  o[i * 6 + 0] = uvec4(s[i], s.length(), textureSize(utb), imageSize(img).x);
  o[i * 6 + 1] = u[i & 3u];
  o[i * 6 + 2] = texelFetch(utb, int(i));
  o[i * 6 + 3] = floatBitsToUint(imageLoad(stb, int(i)));
  o[i * 6 + 4] = floatBitsToUint(imageLoad(img, ivec2(x, 1)));
  o[i * 6 + 5] = floatBitsToUint(texelFetch(tex, ivec2(x, 1), 0));
  w[i] = 1000u + i;
}
