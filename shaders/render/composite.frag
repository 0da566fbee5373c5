#version 460
// Composite + tone map into the 8-bit sRGB image (see composite.glsl).
#include "render/composite.glsl"
