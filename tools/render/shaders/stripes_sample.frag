#version 450
// stripes.frag with its input interpolated at each sample (the Sample decoration).
layout(location = 0) sample in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(fract(v_color.r * 23.0), fract(v_color.g * 17.0), v_color.b, 1.0); }
