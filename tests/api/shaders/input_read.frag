#version 450
// Subpass 1 of api_input_attachment_test: reads what subpass 0 wrote at this
// pixel (input attachment 0) and writes it rearranged.
layout(input_attachment_index = 0, set = 0, binding = 0) uniform subpassInput u_in;
layout(location = 0) out vec4 o_color;
void main() {
  vec4 c = subpassLoad(u_in);
  o_color = vec4(c.g, c.r, 1.0 - c.b, 1.0);
}
