#version 450
// api_input_attachment_test DepthAndStencilInputAttachments: the depth and the
// stencil aspect of one depth/stencil attachment, read as input attachments.
layout(input_attachment_index = 0, set = 0, binding = 0) uniform subpassInput u_depth;
layout(input_attachment_index = 1, set = 0, binding = 1) uniform usubpassInput u_stencil;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(subpassLoad(u_depth).r, float(subpassLoad(u_stencil).r) / 255.0, 0.5, 1.0); }
