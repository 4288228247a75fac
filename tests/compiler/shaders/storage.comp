#version 450
#extension GL_EXT_shader_image_load_formatted : require
// Storage images and texel buffers: imageLoad/imageStore (with and without a
// format), every integer image atomic with all lanes on one texel, texel
// buffers (uniform: texelFetch; storage: load/store/atomics), imageSize and
// out-of-range accesses.
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) buffer Out { uint o[]; };
layout(set = 0, binding = 1, rgba32f) uniform image2D img;          // 4x4
layout(set = 0, binding = 2, r32ui) uniform uimage2D counters;      // 8x1, one texel per atomic
layout(set = 0, binding = 3) uniform writeonly image2DArray nofmt;  // 4x4, 2 layers, no format
layout(set = 0, binding = 4) uniform samplerBuffer tb;
layout(set = 0, binding = 5, r32i) uniform iimageBuffer sb;
layout(set = 0, binding = 6) uniform readonly image3D nofmt3d;      // 2x2x2, no format

void main() {
  uint i = gl_LocalInvocationIndex;
  ivec2 p = ivec2(i % 4u, i / 4u);
  vec4 v = imageLoad(img, p);
  imageStore(img, p, v * 2.0 + vec4(float(i)));
  o[i * 4u + 0u] = floatBitsToUint(v.x);
  o[i * 4u + 1u] = floatBitsToUint(v.y);
  o[i * 4u + 2u] = floatBitsToUint(v.z);
  o[i * 4u + 3u] = floatBitsToUint(v.w);
  o[64u + i] = imageAtomicAdd(counters, ivec2(0, 0), i + 1u);
  o[80u + i] = imageAtomicMin(counters, ivec2(1, 0), (i * 7u) % 16u + 3u);
  o[96u + i] = imageAtomicMax(counters, ivec2(2, 0), (i * 5u) % 16u);
  o[112u + i] = imageAtomicAnd(counters, ivec2(3, 0), ~(1u << i));
  o[128u + i] = imageAtomicOr(counters, ivec2(4, 0), 1u << (i + 8u));
  o[144u + i] = imageAtomicXor(counters, ivec2(5, 0), i * 0x01010101u);
  o[160u + i] = imageAtomicExchange(counters, ivec2(6, 0), i + 100u);
  o[176u + i] = imageAtomicCompSwap(counters, ivec2(7, 0), 42u, i + 200u);
  imageStore(nofmt, ivec3(p, 1), vec4(float(p.x) / 3.0, float(p.y) / 3.0, 0.5, 1.0));
  o[192u + i] = floatBitsToUint(texelFetch(tb, int(i) - 2).y);
  o[208u + i] = uint(imageAtomicAdd(sb, int(i % 4u), 10));
  o[224u + i] = uint(imageLoad(sb, int(i) + 4).x);
  barrier();
  imageStore(sb, int(i) + 4, ivec4(-int(i)));
  o[240u + i] = floatBitsToUint(imageLoad(nofmt3d, ivec3(i & 1u, (i >> 1) & 1u, (i >> 2) & 3u)).x);
  if (i == 0u) {
    ivec2 s = imageSize(img);
    ivec3 a = imageSize(nofmt);
    o[256] = uint(s.x); o[257] = uint(s.y);
    o[258] = uint(a.x); o[259] = uint(a.y); o[260] = uint(a.z);
    o[261] = uint(textureSize(tb)); o[262] = uint(imageSize(sb));
    o[263] = floatBitsToUint(imageLoad(img, ivec2(4, 0)).x + imageLoad(img, ivec2(-1, 0)).w);
    imageStore(img, ivec2(0, 4), vec4(9.0));
    o[264] = imageAtomicAdd(counters, ivec2(8, 0), 1u) + 1u;
  }
}
