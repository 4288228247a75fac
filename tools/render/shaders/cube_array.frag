#version 450
// A cube array: the vertex colour's xyz is the direction; the layer (cube)
// steps with x across the image, the last step past the last cube (clamped).
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform samplerCubeArray tex;
void main() { o_color = texture(tex, vec4(v_color.xyz, floor(gl_FragCoord.x / 22.0))); }
