#version 450
#extension GL_ARB_gpu_shader_int64 : require
// 64-bit varyings (shaderFloat64, shaderInt64): a flat dvec3 over two
// locations and a flat int64_t, carrying detail a float would round away.
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) flat out dvec3 d;
layout(location = 2) flat out int64_t big;
void main() {
  gl_Position = pos;
  d = dvec3(color.rgb) * 1e-9lf + dvec3(1.0lf, 2.0lf, 3.0lf);
  big = (int64_t(color.a * 1000.0) << 33) | 5l;
}
