#version 450
// gl_CullDistance[0] from pos.w, [1] from color.z (flat_color.vert otherwise).
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) flat out vec4 v_color;
out gl_PerVertex {
  vec4 gl_Position;
  float gl_PointSize;
  float gl_CullDistance[2];
};
void main() {
  gl_Position = vec4(pos.xyz, 1.0);
  gl_PointSize = 1.0;  // point lists use this shader too
  gl_CullDistance[0] = pos.w;
  gl_CullDistance[1] = color.z;
  v_color = color;
}
