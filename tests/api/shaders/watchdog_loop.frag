#version 450
// iterations 0: loops for ever; else red is 1 once the loop has counted to
// `iterations` (the watchdog tests).
layout(push_constant) uniform P { uint iterations; } p;
layout(location = 0) out vec4 o_color;
void main() {
  uint i = 0u;
  while (p.iterations == 0u || i < p.iterations) i += 1u;
  o_color = vec4(i == p.iterations ? 1.0 : 0.5, 0.0, 0.0, 1.0);
}
