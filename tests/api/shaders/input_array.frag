#version 450
// An array of input attachments indexed per pixel (non-uniform within a quad
// and a SIMD group): attachment (x + 2y) % 3 at this pixel, copied out
// (descriptor_indexing_images_test.cpp).
#extension GL_EXT_nonuniform_qualifier : require
layout(input_attachment_index = 0, set = 0, binding = 0) uniform subpassInput ins[3];
layout(location = 0) out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  uint k = uint(p.x + 2 * p.y) % 3u;
  o_color = subpassLoad(ins[nonuniformEXT(k)]);
}
