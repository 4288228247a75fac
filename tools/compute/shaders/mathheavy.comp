#version 450
// Transcendental-heavy kernel: 32 rounds of sin, exp, sqrt and pow per element.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) readonly buffer In { float x[]; };
layout(set = 0, binding = 1) buffer Out { float y[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  float v = x[i];
  for (int k = 0; k < 32; ++k) v = sin(v) * 0.5 + sqrt(exp(-abs(v)) + 0.25) + pow(abs(v) + 1.0, 0.3) * 0.1;
  y[i] = v;
}
