#version 450
// Null-initialized shared memory (shaderZeroInitializeWorkgroupMemory): each
// workgroup adds into counters that must start at zero, also in workgroups
// that run after others left non-zero values in the same memory.
#extension GL_EXT_null_initializer : require
layout(local_size_x = 64) in;
shared uint counts[16] = {};
shared uint total = {};
layout(set = 0, binding = 0) buffer O { uint o[]; };
void main() {
  uint i = gl_LocalInvocationID.x;
  atomicAdd(counts[i % 16], i + gl_WorkGroupID.x);
  atomicAdd(total, 1u);
  barrier();
  if (i < 16) o[gl_WorkGroupID.x * 17 + i] = counts[i];
  if (i == 16) o[gl_WorkGroupID.x * 17 + 16] = total;
}
