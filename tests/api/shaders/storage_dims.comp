#version 450
// imageStore and imageSize on 1D, 1D array, 2D array, 3D and cube storage
// views: texel (x, y, z) of invocation g gets x + 10 y + 100 z + 1; cube
// faces are addressed as layers (x, y, face).
layout(local_size_x = 4, local_size_y = 4, local_size_z = 6) in;
layout(set = 0, binding = 0, r32ui) uniform uimage1D i1;         // 4
layout(set = 0, binding = 1, r32ui) uniform uimage1DArray i1a;   // 4, 3 layers
layout(set = 0, binding = 2, r32ui) uniform uimage2DArray i2a;   // 4x4, 3 layers
layout(set = 0, binding = 3, r32ui) uniform uimage3D i3;         // 4x4x6
layout(set = 0, binding = 4, r32ui) uniform uimageCube ic;       // 4x4, 6 faces
layout(set = 0, binding = 5) buffer Out { uint o[]; };
void main() {
  uvec3 g = gl_LocalInvocationID;
  uint v = g.x + 10u * g.y + 100u * g.z + 1u;
  if (g.y == 0u && g.z == 0u) imageStore(i1, int(g.x), uvec4(v));
  if (g.y == 0u && g.z < 3u) imageStore(i1a, ivec2(g.x, g.z), uvec4(v));
  if (g.z < 3u) imageStore(i2a, ivec3(g), uvec4(v));
  imageStore(i3, ivec3(g), uvec4(v));
  imageStore(ic, ivec3(g), uvec4(v));
  // Past the end in each dimension: dropped.
  imageStore(i2a, ivec3(g.x, g.y, 3), uvec4(9999u));
  imageStore(i3, ivec3(4, g.y, g.z), uvec4(9999u));
  imageStore(ic, ivec3(g.x, g.y, 6), uvec4(9999u));
  imageStore(i1, -1 - int(g.x), uvec4(9999u));
  uint lane = g.x + 4u * g.y + 16u * g.z;
  o[16u + lane] = imageLoad(i3, ivec3(g.x, g.y, 5u - g.z)).x;  // another invocation's texel or 0
  if (lane == 0u) {
    o[0] = uint(imageSize(i1));
    ivec2 a = imageSize(i1a);
    ivec3 b = imageSize(i2a), c = imageSize(i3);
    ivec2 d = imageSize(ic);
    o[1] = uint(a.x); o[2] = uint(a.y);
    o[3] = uint(b.x); o[4] = uint(b.y); o[5] = uint(b.z);
    o[6] = uint(c.x); o[7] = uint(c.y); o[8] = uint(c.z);
    o[9] = uint(d.x); o[10] = uint(d.y);
  }
}
