#version 450
// The shadow map pass: positions seen from the light, nothing else.
layout(set = 0, binding = 0) uniform Scene { mat4 mvp; mat4 model; vec4 light_dir; mat4 light_vp; } u;
layout(location = 0) in vec3 pos;
void main() { gl_Position = u.light_vp * u.model * vec4(pos, 1.0); }
