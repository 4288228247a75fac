#version 450
// api_viewport_test: one point for the geometry stage, which makes the quads.
void main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }
