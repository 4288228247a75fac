#version 450
// Inputs of every interpolation kind for the fused fragment routine's test:
// perspective-correct, flat (the provoking vertex's) and noperspective.
layout(location = 0) in vec4 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 0) out vec4 v_color;
layout(location = 1) flat out vec4 v_flat;
layout(location = 2) noperspective out vec2 v_linear;
void main() {
  gl_Position = a_pos;
  v_color = a_color;
  v_flat = a_color.bgra * 0.75;
  v_linear = a_color.rg * 2.0 - 0.5;
}
