#version 450
#extension GL_EXT_shader_image_load_formatted : require
// Storage image formats without a declared format: each texel of src is read
// into o[], each texel of dst gets the push-constant value.
layout(local_size_x = 4, local_size_y = 4) in;
layout(set = 0, binding = 0) uniform readonly iimage2D src;
layout(set = 0, binding = 1) uniform writeonly iimage2D dst;
layout(set = 0, binding = 2) buffer Out { ivec4 o[16]; };
layout(push_constant) uniform P { ivec4 value; };
void main() {
  ivec2 p = ivec2(gl_LocalInvocationID.xy);
  o[p.y * 4 + p.x] = imageLoad(src, p);
  imageStore(dst, p, value);
}
