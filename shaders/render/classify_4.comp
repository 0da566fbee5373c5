#version 460
#extension GL_EXT_control_flow_attributes : require
// The visibility path's classify pass for 4 sample(s) per pixel (see classify.glsl).
#define PRISM_VIS_SAMPLES 4
#include "render/classify.glsl"
