#version 450
// Custom border colours: textureLod with CLAMP_TO_BORDER at coordinates on
// both sides of a 2x2 image's edges (custom_border_color_test.cpp).
layout(local_size_x = 8) in;
layout(set = 0, binding = 0) uniform sampler2D tex;    // RGBA8_UNORM, VK_BORDER_COLOR_FLOAT_CUSTOM_EXT
layout(set = 0, binding = 1) uniform isampler2D itex;  // RGBA32_SINT, VK_BORDER_COLOR_INT_CUSTOM_EXT
layout(set = 0, binding = 2) buffer Out { vec4 f[8]; ivec4 i[8]; };
void main() {
  uint k = gl_LocalInvocationID.x;
  vec2 c = vec2(float(k) * 0.25 - 0.5, 0.25);
  f[k] = textureLod(tex, c, 0.0);
  i[k] = textureLod(itex, c, 0.0);
}
