#version 450
// Two user clip planes (shaderClipDistance): a diagonal and a circle-ish bound
// from the colour's alpha, so clipped edges are neither axis-aligned nor straight
// across the primitive's interpolation.
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) out vec4 v_color;
out gl_PerVertex {
  vec4 gl_Position;
  float gl_PointSize;
  float gl_ClipDistance[2];
};
void main() {
  gl_Position = pos;
  gl_PointSize = 1.0;  // point lists use this shader too
  gl_ClipDistance[0] = pos.x + 0.6 * pos.y + 0.2;
  gl_ClipDistance[1] = color.a - 0.35;
  v_color = vec4(color.rgb, 1.0);
}
