#version 450
// Compute built-ins in a 3D dispatch.
layout(local_size_x = 4, local_size_y = 3, local_size_z = 2) in;
layout(std430, set = 0, binding = 0) writeonly buffer O { uint o[]; };
void main() {
  uvec3 g = gl_GlobalInvocationID;
  uvec3 total = gl_NumWorkGroups * gl_WorkGroupSize;
  uint idx = (g.z * total.y + g.y) * total.x + g.x;
  uint b = idx * 8u;
  o[b + 0] = g.x;
  o[b + 1] = g.y;
  o[b + 2] = g.z;
  o[b + 3] = gl_LocalInvocationIndex;
  o[b + 4] = gl_WorkGroupID.x + gl_WorkGroupID.y * 10u + gl_WorkGroupID.z * 100u;
  o[b + 5] = gl_NumWorkGroups.x * 100u + gl_NumWorkGroups.y * 10u + gl_NumWorkGroups.z;
  o[b + 6] = gl_WorkGroupSize.x * 100u + gl_WorkGroupSize.y * 10u + gl_WorkGroupSize.z;
  o[b + 7] = gl_LocalInvocationID.x * 100u + gl_LocalInvocationID.y * 10u + gl_LocalInvocationID.z;
}
