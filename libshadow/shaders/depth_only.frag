#version 450 core
// Primary visibility as depth alone, for the frames that shade forward (forward.frag): the
// depth the stencil passes test against and the forward pass matches.
#include "surface.glsl"

void main() { discard_cut_out(); }
