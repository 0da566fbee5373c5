#version 460
// The same as composite_sky.frag, also writing the scene-linear image for EXR output (see composite.glsl).
#define PRISM_COMPOSITE_HDR
#define PRISM_COMPOSITE_SKY
#include "render/composite.glsl"
