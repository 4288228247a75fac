#version 450
// Never terminates for the input the test gives (flag == 0): the interpreter must stop it.
layout(local_size_x = 4) in;
layout(std430, set = 0, binding = 0) buffer B { uint flag; uint counter; };
void main() {
  while (flag == 0u) { counter += 1u; }
}
