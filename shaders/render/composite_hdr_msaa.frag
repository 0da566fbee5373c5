#version 460
// The same as composite_hdr.frag, of the forward pass's MSAA image (see composite.glsl).
#define PRISM_COMPOSITE_HDR
#define PRISM_COMPOSITE_MSAA
#include "render/composite.glsl"
