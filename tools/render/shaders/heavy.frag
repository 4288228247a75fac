#version 450
// Arithmetic-heavy fragment shader for the benchmark: 64 rounds of a
// contracting map (so both drivers converge to nearby values, not chaos).
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() {
  vec3 c = v_color.rgb;
  for (int i = 0; i < 64; ++i) {
    vec3 t = vec3(sin(c.y * 3.1 + float(i) * 0.1), cos(c.z * 2.7 - c.x), sqrt(c.x + 1.0) - 1.0);
    c = mix(c, 0.5 + 0.5 * t, 0.05);
  }
  o_color = vec4(c, 1.0);
}
