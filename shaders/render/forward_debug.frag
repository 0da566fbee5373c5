#version 460
// Forward pass fragment stage with the debug views (see forward.glsl): the window's and --debug's pipelines.
#define PRISM_DEBUG_VIEWS
#include "render/forward.glsl"
