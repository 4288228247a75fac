#version 450
#extension GL_EXT_demote_to_helper_invocation : require
// api_shader_stores_test: counts the fragment shader's invocations per pixel
// with an atomic in bucket `bucket` of the buffer (64x64 words each),
// optionally demoting pixels with (x + y) % demote_mod == 0 first and storing
// y * 64 + x + 1 into the storage image.
layout(push_constant) uniform Push { uint bucket, demote_mod, store_image; } pc;
layout(set = 0, binding = 0) buffer Counts { uint counts[]; };
layout(set = 0, binding = 1, r32ui) uniform writeonly uimage2D img;
layout(location = 0) out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (pc.demote_mod != 0 && (p.x + p.y) % int(pc.demote_mod) == 0) demote;
  atomicAdd(counts[pc.bucket * 4096 + p.y * 64 + p.x], 1u);
  if (pc.store_image != 0) imageStore(img, p, uvec4(p.y * 64 + p.x + 1));
  o_color = vec4(1.0, 0.0, 0.0, 1.0);
}
