#version 450
// The inline sampler's implicit LOD: texture() with and without a bias.
layout(location = 0) in vec2 uv;
layout(location = 1) in float bias;
layout(set = 0, binding = 0) uniform sampler2D tex;
layout(location = 0) out vec4 plain;
layout(location = 1) out vec4 biased;
void main() {
  plain = texture(tex, uv);
  biased = texture(tex, uv, bias);
}
