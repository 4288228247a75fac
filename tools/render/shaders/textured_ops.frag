#version 450
// Bias, explicit gradients, explicit LOD and a texel offset on one texture:
// each quarter of the screen (by gl_FragCoord) uses one of them.
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 1) uniform sampler2D tex;
void main() {
  vec2 uv = v_color.xy;
  bool right = gl_FragCoord.x >= 48.0, low = gl_FragCoord.y >= 32.0;
  if (!right && !low) o_color = texture(tex, uv, 1.5);
  else if (right && !low) o_color = textureGrad(tex, uv, dFdx(uv) * 0.5, dFdy(uv) * 3.0);
  else if (!right) o_color = textureLod(tex, uv, 2.25);
  else o_color = textureOffset(tex, uv, ivec2(3, -2));
}
