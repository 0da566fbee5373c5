#version 460
// The window's wireframe overlay: every triangle edge (polygon mode LINE, no depth test: hidden edges show
// too, an x-ray of the mesh), blended over the tone-mapped image.
layout(location = 0) out vec4 outColor;

void main() { outColor = vec4(1.0, 0.55, 0.1, 0.7); }
