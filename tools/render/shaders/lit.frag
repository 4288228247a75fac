#version 450
layout(set = 0, binding = 0) uniform Scene { mat4 mvp; mat4 model; vec4 light_dir; } u;
layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_world;
layout(location = 0) out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  float diffuse = max(dot(n, normalize(u.light_dir.xyz)), 0.0);
  vec3 base = vec3(0.8, 0.5, 0.3) + 0.2 * sin(v_world * 4.0);
  o_color = vec4(base * (0.15 + 0.85 * diffuse), 1.0);
}
