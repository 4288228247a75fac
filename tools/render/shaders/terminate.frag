#version 450
// terminateInvocation ends the invocation: nothing after it runs and the
// fragment writes nothing.
#extension GL_EXT_terminate_invocation : require
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() {
  o_color = vec4(1.0, 1.0, 0.0, 1.0);
  if (fract(v_color.g * 5.0) < 0.5) terminateInvocation;
  o_color = v_color;
}
