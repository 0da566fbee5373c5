#version 460
// The visibility path's shade pass for 1 sample(s) per pixel (see shade.glsl).
#define PRISM_VIS_SAMPLES 1
#include "render/shade.glsl"
