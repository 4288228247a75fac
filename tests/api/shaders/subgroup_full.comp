#version 450
// Run with REQUIRE_FULL_SUBGROUPS and a required subgroup size of 8: every
// subgroup of a 24-invocation workgroup has all 8 lanes.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
layout(local_size_x = 24) in;
layout(std430, set = 0, binding = 0) writeonly buffer O { uvec4 o[]; };
void main() {
  o[gl_GlobalInvocationID.x] = uvec4(gl_SubgroupSize, subgroupAdd(1u), gl_SubgroupID * 100u + gl_SubgroupInvocationID,
                                     gl_NumSubgroups);
}
