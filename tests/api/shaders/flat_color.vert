#version 450
// The raster extension tests' vertex stage: position with a per-instance step
// in w (x moves by w per gl_InstanceIndex, so instances land side by side) and
// a colour passed on flat, so a primitive's colour names its provoking vertex.
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) flat out vec4 v_color;
void main() {
  gl_Position = vec4(pos.x + pos.w * float(gl_InstanceIndex), pos.y, pos.z, 1.0);
  v_color = color;
}
