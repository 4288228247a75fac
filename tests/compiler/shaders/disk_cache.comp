#version 450
// compiler_disk_cache_test: y[i] = x[i] * 2.5 + i and n[i] = (i * 2654435761) ^ kSalt;
// each kSalt is another program (another cache entry).
layout(local_size_x = 64) in;
layout(constant_id = 0) const uint kSalt = 0u;
layout(std430, set = 0, binding = 0) readonly buffer X { float x[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Y { float y[]; };
layout(std430, set = 0, binding = 2) writeonly buffer N { uint n[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  y[i] = x[i] * 2.5 + float(i);
  n[i] = (i * 2654435761u) ^ kSalt;
}
