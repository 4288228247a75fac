#version 450
// Push descriptors in a draw: red from a pushed uniform buffer, right of its
// split column only (push_descriptor_test.cpp).
layout(set = 0, binding = 0) uniform P { uint split; float red; };
layout(location = 0) out vec4 color;
void main() {
  if (gl_FragCoord.x < float(split)) discard;
  color = vec4(red, 0.0, 0.0, 1.0);
}
