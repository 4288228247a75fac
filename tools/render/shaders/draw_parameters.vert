#version 450
// shaderDrawParameters: gl_BaseVertex, gl_BaseInstance and gl_DrawID. Each
// instance of the draw is moved right; the colour encodes the draw's parameters.
#extension GL_ARB_shader_draw_parameters : require
layout(location = 0) in vec4 pos;
layout(location = 1) in vec4 color;
layout(location = 0) out vec4 v_color;
void main() {
  float instance = float(gl_InstanceIndex - gl_BaseInstanceARB);
  gl_Position = pos + vec4(instance * 0.5 - 0.25, 0.0, 0.0, 0.0);
  float vertex = float(gl_VertexIndex - gl_BaseVertexARB);
  v_color = vec4(color.r * 0.5 + float(gl_BaseVertexARB) / 16.0, float(gl_BaseInstanceARB) / 8.0 + vertex * 0.1,
                 float(gl_DrawIDARB) + instance * 0.25, 1.0);
}
