#version 450
// Red and green as given, blue = gl_PrimitiveID / 255.
layout(location = 0) in vec4 color;
layout(location = 0) out vec4 frag;
void main() { frag = vec4(color.rg, float(gl_PrimitiveID) / 255.0, 1.0); }
