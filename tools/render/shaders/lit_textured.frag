#version 450
// A lit, textured mesh: spherical texture coordinates from the object-space
// normal, diffuse lighting, the texture at set 0 binding 1.
layout(set = 0, binding = 0) uniform Scene { mat4 mvp; mat4 model; vec4 light_dir; } u;
layout(set = 0, binding = 1) uniform sampler2D tex;
layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_world;
layout(location = 0) out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  float diffuse = max(dot(n, normalize(u.light_dir.xyz)), 0.0);
  vec2 uv = vec2(atan(n.z, n.x) * 0.15915494 + 0.5, acos(clamp(n.y, -1.0, 1.0)) * 0.31830989);
  vec3 base = texture(tex, uv * vec2(4.0, 2.0)).rgb;
  o_color = vec4(base * (0.15 + 0.85 * diffuse), 1.0);
}
