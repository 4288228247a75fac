#version 450
// The shadow-mapped pass: the camera's view, with the light-space position
// for the shadow map lookup.
layout(set = 0, binding = 0) uniform Scene { mat4 mvp; mat4 model; vec4 light_dir; mat4 light_vp; } u;
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec3 v_world;
layout(location = 2) out vec4 v_light;
void main() {
  vec4 world = u.model * vec4(pos, 1.0);
  gl_Position = u.mvp * vec4(pos, 1.0);
  v_normal = mat3(u.model) * normal;
  v_world = world.xyz;
  v_light = u.light_vp * world;
}
