#version 450
// Dual-source blending: two colours for attachment 0 (Index 0 and Index 1).
layout(location = 0, index = 0) out vec4 o_color;
layout(location = 0, index = 1) out vec4 o_second;
void main() {
  o_color = vec4(0.6, 0.2, 1.0, 0.5);
  o_second = vec4(0.25, 0.75, 0.5, 0.4);
}
