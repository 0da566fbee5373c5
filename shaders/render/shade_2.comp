#version 460
// The visibility path's shade pass for 2 sample(s) per pixel (see shade.glsl).
#define PRISM_VIS_SAMPLES 2
#include "render/shade.glsl"
