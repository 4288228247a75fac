#version 450
// textured.frag for values outside [0, 1] (SNORM, BC6H): each component x is
// written as 0.5 + 0.5 * x / (1 + |x|), which keeps signs and HDR magnitudes
// apart in an 8-bit image.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform sampler2D tex;
void main() {
  vec4 t = texture(tex, v_color.xy);
  o_color = 0.5 + 0.5 * t / (1.0 + abs(t));
}
