#version 450
// Stripes much narrower than a pixel's footprint in places: shading once per
// pixel and once per sample give visibly different resolved colours.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(fract(v_color.r * 23.0), fract(v_color.g * 17.0), v_color.b, 1.0); }
