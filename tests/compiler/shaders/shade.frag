#version 450
// Fragment stage: varyings, gl_FragCoord, quad derivatives, discard, two outputs.
layout(location = 0) in vec2 uv;
layout(location = 1) flat in int id;
layout(location = 0) out vec4 color;
layout(location = 1) out uint tag;
void main() {
  if (uv.x > 1000.0) discard;
  vec2 dx = dFdx(uv), dy = dFdy(uv);
  color = vec4(dx.x, dy.y, fwidth(uv.x), gl_FragCoord.x + gl_FragCoord.y * 1000.0);
  tag = uint(id) + (gl_FrontFacing ? 1000u : 0u);
}
