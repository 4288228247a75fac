#version 450
// Transcendental and rounding functions of GLSL.std.450 over an input array.
layout(local_size_x = 32) in;
layout(set = 0, binding = 0) readonly buffer In { float x[]; };
layout(set = 0, binding = 1) buffer Out { vec4 r[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  float v = x[i];
  r[i * 3 + 0] = vec4(sin(v), cos(v), exp(v * 0.05), log(abs(v) + 1.0));
  r[i * 3 + 1] = vec4(sqrt(abs(v)), inversesqrt(abs(v) + 0.5), pow(abs(v) + 0.5, 1.7), atan(v, 2.0));
  r[i * 3 + 2] = vec4(floor(v), fract(v), round(v * 3.0), tanh(v * 0.1));
}
