#version 450
layout(location = 0) flat in vec4 a;
layout(location = 1) flat in vec4 b;
layout(location = 2) flat in float c;
layout(location = 0) out vec4 frag;
void main() { frag = a + b + vec4(0.0, 0.0, c, 0.0); }
