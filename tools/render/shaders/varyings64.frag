#version 450
#extension GL_ARB_gpu_shader_int64 : require
// varyings64.vert's values back to colours: only the exact words of both
// halves give the vertex colour again.
layout(location = 0) flat in dvec3 d;
layout(location = 2) flat in int64_t big;
layout(location = 0) out vec4 o;
void main() {
  const int64_t low = big & 0xffffffffl;
  o = vec4(vec3((d - dvec3(1.0lf, 2.0lf, 3.0lf)) * 1e9lf), low == 5l ? float(big >> 33) / 1000.0 : 0.0);
}
