#version 450
// api_shader_stores_test: the vertex stage counts its invocations per vertex
// index with an atomic and stores each vertex's position (words 16384 + i and
// 16448 + 4 i of the buffer).
layout(location = 0) in vec4 pos;
layout(set = 0, binding = 0) buffer Counts { uint counts[]; };
void main() {
  atomicAdd(counts[16384 + gl_VertexIndex], 1u);
  for (int c = 0; c < 4; ++c) counts[16448 + 4 * gl_VertexIndex + c] = floatBitsToUint(pos[c]);
  gl_Position = pos;
}
