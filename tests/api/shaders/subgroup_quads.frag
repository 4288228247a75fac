#version 450
// Fragment-stage subgroup operations: quads are 2x2 pixels (helper lanes of
// partly covered quads included), a subgroup holds two of them.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_quad : require
#extension GL_KHR_shader_subgroup_vote : require
layout(location = 0) out uvec4 o0;
layout(location = 1) out uvec4 o1;
void main() {
  uint x = uint(gl_FragCoord.x), y = uint(gl_FragCoord.y);
  uint p = y * 256u + x;
  o0 = uvec4(subgroupQuadSwapHorizontal(p), subgroupQuadSwapVertical(p), subgroupQuadSwapDiagonal(p),
             subgroupQuadBroadcast(p, 0u));
  uint ballot = subgroupBallot(true).x;
  o1 = uvec4(gl_SubgroupInvocationID | (gl_SubgroupSize << 8), ballot, subgroupAdd(1u),
             subgroupAll(gl_SubgroupSize == 8u) ? 1u : 0u);
}
