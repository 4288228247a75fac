#version 450
// Writes every domain point (gl_TessCoord) into a buffer; used with
// rasterizer discard. Generated variant: quads, fractional_odd_spacing.
layout(quads, fractional_odd_spacing, ccw) in;
layout(std430, binding = 0) buffer Points {
  uint count;
  uint pad[3];
  vec4 p[];
} pts;
void main() {
  uint i = atomicAdd(pts.count, 1u);
  if (i < 8192u) pts.p[i] = vec4(gl_TessCoord, float(gl_PrimitiveID));
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
