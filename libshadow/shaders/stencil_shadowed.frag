#version 450 core
// The forward frame's stencil classes as a visibility texture (FrameContext::resolve): drawn
// over the frame under the stencil test that passes where the volumes left a count, so the
// texture, cleared to 1 (lit), reads 0 there, and the scene is shaded in one draw instead of
// one per class.
layout(location = 0) out float o_visibility;

void main() {
  o_visibility = 0.0;
}
