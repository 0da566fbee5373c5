#version 460
// The visibility pass's vertex stage for OPAQUE draws (see render/vis_vertex.glsl).
#include "render/vis_vertex.glsl"
