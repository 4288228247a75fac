#version 450
// Two colour outputs for independent-blend scenes: the colour, and the colour
// with red and blue swapped and green halved.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color0;
layout(location = 1) out vec4 o_color1;
void main() {
  o_color0 = v_color;
  o_color1 = vec4(v_color.b, v_color.g * 0.5, v_color.r, v_color.a);
}
