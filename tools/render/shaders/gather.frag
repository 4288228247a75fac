#version 450
// textureGather forms, one texel of each per channel, so every channel checks
// a different footprint position: the vertex colour's xy is the coordinate.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform sampler2D tex;
void main() {
  vec2 uv = v_color.xy;
  vec4 g0 = textureGather(tex, uv, 0);
  vec4 g1 = textureGather(tex, uv, 1);
  vec4 g2 = textureGatherOffset(tex, uv, ivec2(1, -1), 2);
  vec4 g3 = textureGatherOffsets(tex, uv, ivec2[4](ivec2(0, 0), ivec2(2, 1), ivec2(-1, 3), ivec2(-3, -2)), 0);
  o_color = vec4(g0.x, g1.y, g2.z, g3[int(gl_FragCoord.x) & 3]);  // each offset texel in turn
}
