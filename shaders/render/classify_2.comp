#version 460
#extension GL_EXT_control_flow_attributes : require
// The visibility path's classify pass for 2 sample(s) per pixel (see classify.glsl).
#define PRISM_VIS_SAMPLES 2
#include "render/classify.glsl"
