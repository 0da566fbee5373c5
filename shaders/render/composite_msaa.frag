#version 460
// Composite + tone map of the forward pass's MSAA image, resolved here (see composite.glsl).
#define PRISM_COMPOSITE_MSAA
#include "render/composite.glsl"
