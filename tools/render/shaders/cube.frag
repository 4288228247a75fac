#version 450
// The vertex colour's xyz is the cube-map direction.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform samplerCube tex;
void main() { o_color = texture(tex, v_color.xyz); }
