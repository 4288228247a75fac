#version 450
// api_viewport_test: one quad (a 4-vertex strip) per viewport 0..15 over the
// NDC rectangle pc.rect at depth pc.z, with gl_ViewportIndex = i + pc.first.
layout(points) in;
layout(triangle_strip, max_vertices = 64) out;
layout(push_constant) uniform Push { vec4 rect; float z; int first; } pc;
layout(location = 0) flat out int v_index;
void main() {
  for (int i = 0; i < 16; ++i) {
    for (int k = 0; k < 4; ++k) {
      vec2 c = vec2(k & 1, k >> 1);
      gl_Position = vec4(mix(pc.rect.xy, pc.rect.zw, c), pc.z, 1.0);
      gl_ViewportIndex = i + pc.first;
      v_index = i + pc.first;
      EmitVertex();
    }
    EndPrimitive();
  }
}
