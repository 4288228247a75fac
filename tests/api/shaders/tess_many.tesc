#version 450
// 20 invocations, more than a SIMD group: each writes id + 1, then after the
// barrier sums what all of them wrote (210) into its own output.
layout(vertices = 20) out;
layout(location = 0) out float value[];
layout(location = 1) out float total[];
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID % 4].gl_Position;
  value[gl_InvocationID] = float(gl_InvocationID + 1);
  barrier();
  float s = 0.0;
  for (int i = 0; i < 20; ++i) s += value[i];
  total[gl_InvocationID] = s;
  if (gl_InvocationID == 0) {
    gl_TessLevelOuter[0] = 1.0;
    gl_TessLevelOuter[1] = 1.0;
    gl_TessLevelOuter[2] = 1.0;
    gl_TessLevelOuter[3] = 1.0;
    gl_TessLevelInner[0] = 1.0;
    gl_TessLevelInner[1] = 1.0;
  }
}
