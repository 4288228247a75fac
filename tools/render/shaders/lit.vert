#version 450
// A lit mesh: model-view-projection from a uniform block, per-vertex normals.
layout(set = 0, binding = 0) uniform Scene { mat4 mvp; mat4 model; vec4 light_dir; } u;
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec3 v_world;
void main() {
  gl_Position = u.mvp * vec4(pos, 1.0);
  v_normal = mat3(u.model) * normal;
  v_world = (u.model * vec4(pos, 1.0)).xyz;
}
