#version 450 core
// Depth from the light (2D map or one cube face).
layout(location = 0) in vec4 a_position;
uniform mat4 u_light_clip_from_world;
void main() { gl_Position = u_light_clip_from_world * a_position; }
