#version 450
// Copies a uniform block's values to a storage buffer; both bound with dynamic offsets.
layout(local_size_x = 4) in;
layout(set = 0, binding = 0) uniform U { uvec4 v; } u;
layout(set = 0, binding = 1) buffer Out { uint o[4]; };
void main() { o[gl_LocalInvocationIndex] = u.v[gl_LocalInvocationIndex] * 3u + 1u; }
