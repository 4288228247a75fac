#version 450
// The Vulkan memory model (vulkanMemoryModel, vulkanMemoryModelDeviceScope):
// workgroups publish partial sums through coherent (MakeAvailable/MakeVisible)
// stores, then a device-scope acquire-release counter; the last workgroup to
// arrive reads every partial sum: the release/acquire pair must make them visible.
#pragma use_vulkan_memory_model
#extension GL_KHR_memory_scope_semantics : require
layout(local_size_x = 32) in;
layout(set = 0, binding = 0) coherent buffer Partial { uint partial[]; };
layout(set = 0, binding = 1) buffer Counter { uint arrived; uint result; } c;
shared uint wg_sum;
void main() {
  uint i = gl_LocalInvocationID.x, g = gl_WorkGroupID.x;
  if (i == 0) wg_sum = 0;
  controlBarrier(gl_ScopeWorkgroup, gl_ScopeWorkgroup, gl_StorageSemanticsShared, gl_SemanticsAcquireRelease);
  atomicAdd(wg_sum, g * 32 + i, gl_ScopeWorkgroup, gl_StorageSemanticsShared, gl_SemanticsRelaxed);
  controlBarrier(gl_ScopeWorkgroup, gl_ScopeWorkgroup, gl_StorageSemanticsShared, gl_SemanticsAcquireRelease);
  if (i == 0) {
    partial[g] = wg_sum;
    uint prev = atomicAdd(c.arrived, 1u, gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsAcquireRelease);
    if (prev == gl_NumWorkGroups.x - 1) {
      uint s = 0;
      for (uint k = 0; k < gl_NumWorkGroups.x; ++k) s += partial[k];
      c.result = s;
    }
  }
}
