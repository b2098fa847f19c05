#version 450 core
// --viz volumes: every volume face blended over the shaded image.
uniform vec4 u_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = gl_FrontFacing ? u_color : vec4(u_color.bgr, u_color.a); }
