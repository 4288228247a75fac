#version 450
// Uniform texel buffer: texelFetch of 8 texels, the last 2 past the view's end.
layout(local_size_x = 8) in;
layout(set = 0, binding = 0) uniform usamplerBuffer tb;
layout(set = 0, binding = 1) buffer Out { uvec4 o[8]; };
void main() {
  int i = int(gl_LocalInvocationID.x);
  o[i] = texelFetch(tb, i);
}
