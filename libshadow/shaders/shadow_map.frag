#version 450 core
// Depth only; the bias is glPolygonOffset's (slope-scaled).
void main() {}
