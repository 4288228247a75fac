#version 450
// api_shader_stores_test: store_count.frag's count with early fragment tests:
// fragments that fail the depth test never run, so they count nothing.
layout(early_fragment_tests) in;
layout(push_constant) uniform Push { uint bucket, demote_mod, store_image; } pc;
layout(set = 0, binding = 0) buffer Counts { uint counts[]; };
layout(location = 0) out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  atomicAdd(counts[pc.bucket * 4096 + p.y * 64 + p.x], 1u);
  o_color = vec4(1.0, 0.0, 0.0, 1.0);
}
