#version 450
// The vertex colour's xy is the texture coordinate (color.vert passes it on).
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform sampler2D tex;
void main() { o_color = texture(tex, v_color.xy); }
