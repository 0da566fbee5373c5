#version 460
// The visibility path's shade pass for 4 sample(s) per pixel (see shade.glsl).
#define PRISM_VIS_SAMPLES 4
#include "render/shade.glsl"
