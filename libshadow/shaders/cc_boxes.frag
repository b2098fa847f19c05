#version 450 core
// The occlusion query of every box at once: with early fragment tests, a fragment runs only
// when it passed the depth (and stencil) test, and marks its box visible.
layout(early_fragment_tests) in;
layout(std430, binding = 2) buffer Visible { uint visible[]; };

flat in uint v_item;

void main() { visible[v_item] = 1u; }
