#version 450
// Attributes of several formats for the fused vertex routine's fetch
// (tests/render/fused_vertex_test.cpp), gl_VertexIndex, gl_InstanceIndex and
// a dynamically indexed local array (private memory).
layout(location = 0) in vec4 pos;      // R32G32B32_SFLOAT: w is the format's 1
layout(location = 1) in vec4 color;    // 8-bit UNORM (or a format the routine refuses)
layout(location = 2) in vec2 offset;   // R32G32_SFLOAT
layout(location = 3) in uvec4 bits;    // R32G32_UINT: z, w are 0, 1
layout(location = 4) in ivec4 signed_; // R32_SINT: y, z, w are 0, 0, 1
layout(location = 0) out vec4 v_color;
void main() {
  float k[4] = float[4](0.25, 0.5, 0.75, 1.0);
  float scale = k[(gl_VertexIndex + int(bits.y)) & 3];
  gl_Position = pos + vec4(offset * 0.02 + vec2(0.04 * float(gl_InstanceIndex), 0.0), 0.0, 0.0);
  v_color = vec4(color.r * scale, color.g + float(bits.x & 15u) / 64.0 + float(bits.z) * 0.5,
                 color.b + float(signed_.x + signed_.y + signed_.z) / 32.0, color.a * 0.5 + float(bits.w + uint(signed_.w)) * 0.2);
}
