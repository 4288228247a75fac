#version 450
// quadDivergentImplicitLod: neighbouring pixels sample different textures of
// an array (a checkerboard, so every quad uses both) with an implicit LOD
// from uv = FragCoord / 32 (descriptor_indexing_images_test.cpp).
#extension GL_EXT_nonuniform_qualifier : require
layout(set = 0, binding = 0) uniform sampler2D texs[2];
layout(location = 0) out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  uint k = uint(p.x ^ p.y) & 1u;
  o_color = texture(texs[nonuniformEXT(k)], gl_FragCoord.xy / 32.0);
}
