#version 450 core
// CC culling (cc/culling.cpp): one instanced draw of many bounding boxes, instance i being
// box u_items[i]; the 8 corners of box b are corners[8 b, 8 b + 8) and the index buffer
// holds the 12 triangles over corner ids 0-7.
layout(std430, binding = 0) readonly buffer Corners { vec4 corners[]; };
layout(std430, binding = 1) readonly buffer Items { uint items[]; };

uniform mat4 u_clip_from_world;

flat out uint v_item;

void main() {
  v_item = items[gl_InstanceID];
  gl_Position = u_clip_from_world * corners[8u * v_item + uint(gl_VertexID)];
}
