#version 450
// gpl.frag with a flat input: the vertex stage (gpl.vert) declares its output
// without Flat (graphicsPipelineLibraryIndependentInterpolationDecoration).
layout(location = 0) flat in vec4 v_color;
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = 0) uniform Tint { vec4 tint; } u;
layout(push_constant) uniform Offset { vec4 offset; } pc;
void main() { o_color = v_color * u.tint + pc.offset; }
