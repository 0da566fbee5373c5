#version 460
// Forward pass fragment stage (see forward.glsl).
#include "render/forward.glsl"
