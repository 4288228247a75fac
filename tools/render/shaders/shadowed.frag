#version 450
// Diffuse light and a shadow map (set 0 binding 2) read with percentage-closer
// filtering: the average of four depth-compare taps.
layout(set = 0, binding = 0) uniform Scene { mat4 mvp; mat4 model; vec4 light_dir; mat4 light_vp; } u;
layout(set = 0, binding = 2) uniform sampler2DShadow shadow_map;
layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_world;
layout(location = 2) in vec4 v_light;
layout(location = 0) out vec4 o_color;
void main() {
  vec3 p = v_light.xyz / v_light.w;
  vec3 coord = vec3(p.xy * 0.5 + 0.5, p.z);
  float lit = 0.25 * (textureOffset(shadow_map, coord, ivec2(-1, -1)) + textureOffset(shadow_map, coord, ivec2(1, -1)) +
                      textureOffset(shadow_map, coord, ivec2(-1, 1)) + textureOffset(shadow_map, coord, ivec2(1, 1)));
  float diffuse = max(dot(normalize(v_normal), normalize(u.light_dir.xyz)), 0.0);
  bool odd = (int(floor(v_world.x)) + int(floor(v_world.z)) & 1) != 0;
  vec3 albedo = odd ? vec3(0.78, 0.72, 0.6) : vec3(0.5, 0.56, 0.66);
  o_color = vec4(albedo * (0.2 + 0.8 * diffuse * lit), 1.0);
}
