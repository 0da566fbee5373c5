#version 460
// The visibility path's shade pass for 8 sample(s) per pixel (see shade.glsl).
#define PRISM_VIS_SAMPLES 8
#include "render/shade.glsl"
