#version 460
// The visibility path's shade pass for 1 sample(s) per pixel into an RGBA32F target (see shade.glsl).
#define PRISM_VIS_SAMPLES 1
#define PRISM_SHADE_RGBA32F
#include "render/shade.glsl"
