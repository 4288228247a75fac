#version 450
// Demoted invocations write nothing but stay as helpers, so derivatives of
// the pixels that go on are still taken across the whole quad.
#extension GL_EXT_demote_to_helper_invocation : require
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() {
  if (fract(v_color.r * 6.0) < 0.4) demote;
  float d = dFdx(v_color.g) * 30.0 + dFdy(v_color.b) * 30.0;
  o_color = vec4(v_color.r, d, v_color.b, 1.0);
}
