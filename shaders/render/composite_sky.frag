#version 460
// The background alone, tone mapped, where no draw is (see composite.glsl).
#define PRISM_COMPOSITE_SKY
#include "render/composite.glsl"
