#version 460
// The visibility pass's vertex stage for MASK draws: also the uv sets and vertex colour of the alpha test.
#define PRISM_VIS_MASK
#include "render/vis_vertex.glsl"
