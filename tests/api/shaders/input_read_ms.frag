#version 450
// api_input_attachment_test MultisampledInputAttachment: one channel from each
// sample of a 4-sample input attachment (subpassInputMS).
layout(input_attachment_index = 0, set = 0, binding = 0) uniform subpassInputMS u_in;
layout(location = 0) out vec4 o_color;
void main() {
  o_color = vec4(subpassLoad(u_in, 0).r, subpassLoad(u_in, 1).g, subpassLoad(u_in, 2).r, subpassLoad(u_in, 3).b);
}
