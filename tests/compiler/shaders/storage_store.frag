#version 450
// Fragment imageStore and imageAtomicAdd: helper lanes must not write.
layout(set = 0, binding = 0, r32ui) uniform uimage2D marks;  // 16x1
layout(set = 0, binding = 1, r32ui) uniform uimage2D count;  // 1x1
layout(location = 0) out vec4 color;
void main() {
  int x = int(gl_FragCoord.x);
  imageStore(marks, ivec2(x, 0), uvec4(uint(x) + 1u));
  imageAtomicAdd(count, ivec2(0, 0), 1u);
  color = vec4(dFdx(gl_FragCoord.x));
}
