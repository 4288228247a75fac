#version 450
// Clip-space position; each instance moves 0.5 to the right (16 pixels of 64).
layout(location = 0) in vec4 pos;
void main() { gl_Position = pos + vec4(0.5 * float(gl_InstanceIndex), 0.0, 0.0, 0.0); }
