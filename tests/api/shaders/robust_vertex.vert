#version 450
// robustBufferAccess2 / nullDescriptor vertex input: one point per vertex at
// pixel (vertex, instance) of a 64x64 target, passing attribute 1 on
// (robustness2_test.cpp).
layout(location = 1) in vec4 a;
layout(location = 0) flat out vec4 c;
void main() {
  gl_Position = vec4((float(gl_VertexIndex) * 2.0 + 1.0) / 64.0 - 1.0,
                     (float(gl_InstanceIndex) * 2.0 + 1.0) / 64.0 - 1.0, 0.0, 1.0);
  gl_PointSize = 1.0;
  c = a;
}
