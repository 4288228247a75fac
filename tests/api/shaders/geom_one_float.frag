#version 450
layout(location = 0) flat in float value;
layout(location = 0) out vec4 frag;
void main() { frag = vec4(value, 1.0, 0.0, 1.0); }
