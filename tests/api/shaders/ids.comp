#version 450
// Records built-ins per invocation; local size and a scale from spec constants.
layout(local_size_x_id = 0, local_size_y = 2) in;
layout(constant_id = 1) const uint kScale = 1;
layout(set = 0, binding = 0) uniform U { uint base; } u;
layout(set = 0, binding = 1) buffer Out { uvec4 rec[]; };
void main() {
  uvec3 g = gl_GlobalInvocationID;
  uvec3 n = gl_NumWorkGroups * gl_WorkGroupSize;
  uint idx = g.x + n.x * (g.y + n.y * g.z);
  rec[idx] = uvec4(gl_WorkGroupID.x, gl_WorkGroupID.y, gl_WorkGroupID.z, u.base + kScale * gl_LocalInvocationIndex);
}
