#version 450
// iterations 0: loops for ever (nothing writes `stop`); else counts to
// `iterations` and stores the count. The watchdog tests run it both ways.
layout(local_size_x = 8) in;
layout(push_constant) uniform P { uint iterations; } p;
layout(std430, set = 0, binding = 0) buffer B { uint stop; uint count[]; } b;
void main() {
  uint i = 0u;
  while (b.stop == 0u && (p.iterations == 0u || i < p.iterations)) i += 1u;
  b.count[gl_GlobalInvocationID.x] = i;
}
