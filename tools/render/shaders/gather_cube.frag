#version 450
// textureGather of a cube map's red channel: the 4 footprint texels as RGBA
// (across face edges near them); the vertex colour's xyz is the direction.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform samplerCube tex;
void main() { o_color = textureGather(tex, v_color.xyz, 0); }
