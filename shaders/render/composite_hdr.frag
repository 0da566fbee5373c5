#version 460
// Composite + tone map, also writing the scene-linear image for EXR output (see composite.glsl).
#define PRISM_COMPOSITE_HDR
#include "render/composite.glsl"
