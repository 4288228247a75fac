#version 450
// Triangle strips with adjacency: each vertex hands its gl_VertexIndex to the geometry stage.
layout(location = 0) flat out uint vid;
void main() {
  vid = uint(gl_VertexIndex);
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
