#version 450
// Divergent control flow: per-lane if/else, loops with break/continue,
// switch with fall-through and default, early return.
layout(local_size_x = 16) in;
layout(std430, set = 0, binding = 0) readonly buffer A { int a[]; };
layout(std430, set = 0, binding = 1) writeonly buffer O { int o[]; };

int collatz(int x) {
  int steps = 0;
  while (x != 1 && steps < 1000) {
    if ((x & 1) == 0) x = x / 2;
    else x = 3 * x + 1;
    ++steps;
  }
  return steps;
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  int x = a[i];
  uint base = i * 6u;
  // if/else chain
  int r;
  if (x < 0) r = -1;
  else if (x == 0) r = 0;
  else if (x < 10) r = 1;
  else r = 2;
  o[base + 0] = r;
  // loop with continue and break
  int acc = 0;
  for (int k = 0; k < 64; ++k) {
    if (k % 3 == 0) continue;
    if (k > abs(x)) break;
    acc += k;
  }
  o[base + 1] = acc;
  // switch with fall-through
  int s = 0;
  switch (x & 7) {
    case 0: s += 1;
    case 1: s += 10; break;
    case 2:
    case 3: s += 100;
    case 4: s += 1000; break;
    default: s = -5;
  }
  o[base + 2] = s;
  // data-dependent trip counts (function call inlined)
  o[base + 3] = collatz(abs(x) + 1);
  // nested loops with an inner break depending on the outer index
  int n = 0;
  for (int p = 0; p < 8; ++p) {
    for (int q = 0; q < 8; ++q) {
      if (q > p + (x & 3)) break;
      n += p * q;
    }
  }
  o[base + 4] = n;
  // early return for some lanes
  o[base + 5] = 7;
  if ((x & 1) == 1) return;
  o[base + 5] = 8;
}
