#version 450
// One point per vertex at pixel (i % 16, i / 16) of a 16x16 target; the vertex
// stage's subgroup results travel to subgroup_points.frag as flat varyings.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#extension GL_KHR_shader_subgroup_quad : require
layout(location = 0) flat out uvec4 r0;
layout(location = 1) flat out uvec4 r1;
void main() {
  uint v = uint(gl_VertexIndex);
  gl_Position = vec4((float(v % 16u) + 0.5) / 8.0 - 1.0, (float(v / 16u) + 0.5) / 8.0 - 1.0, 0.0, 1.0);
  gl_PointSize = 1.0;
  r0 = uvec4(v | (gl_SubgroupInvocationID << 16) | (gl_SubgroupSize << 24), subgroupBroadcastFirst(v), subgroupAdd(v),
             subgroupShuffleXor(v, 1u));
  r1 = uvec4(subgroupBallot(true).x, subgroupInclusiveAdd(1u), subgroupQuadSwapDiagonal(v), subgroupMax(v));
}
