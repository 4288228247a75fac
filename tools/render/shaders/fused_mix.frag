#version 450
// Reads everything the fused fragment routine feeds a shader: the three
// interpolation kinds, gl_FragCoord (all four components), gl_FrontFacing,
// derivatives across the quad, private memory with a dynamic index; discards
// a pattern of pixels and writes two colour outputs.
layout(location = 0) in vec4 v_color;
layout(location = 1) flat in vec4 v_flat;
layout(location = 2) noperspective in vec2 v_linear;
layout(location = 0) out vec4 o_color0;
layout(location = 1) out vec4 o_color1;
void main() {
  float table[5] = float[](0.1, 0.3, 0.5, 0.7, 0.9);
  int i = int(gl_FragCoord.x + gl_FragCoord.y) % 5;
  if (fract(v_linear.x * 7.0) < 0.12) discard;
  float slope = abs(dFdx(v_color.r)) * 20.0 + abs(dFdy(v_color.g)) * 20.0;
  o_color0 = vec4(v_color.r, mix(v_flat.g, v_linear.y, 0.5), table[i] * v_color.b, gl_FrontFacing ? v_color.a : 0.4);
  o_color1 = vec4(fract(gl_FragCoord.z * 13.0), fract(gl_FragCoord.w * 3.0), slope, v_flat.a);
}
