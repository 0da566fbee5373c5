// The scene's vertices and indices as texel buffers (GpuScene's views, shared/frame.h kBindingVertices and
// kBindingIndices), for the passes that pull vertices themselves: the visibility pass's vertex stage
// (render/vis_vertex.glsl) and the shade pass (render/shade.glsl). Texel buffers rather than storage buffers: on
// lavapipe a load with a different offset per lane runs lane by lane, while a texel fetch gathers whole texels
// (DamagedHelmet's shade pass went from 43-50 to ~40 ms).
#ifndef PRISM_RENDER_SCENE_TEXELS_GLSL
#define PRISM_RENDER_SCENE_TEXELS_GLSL
#include "shared/frame.h"

layout(set = 0, binding = 17) uniform samplerBuffer vertexTexels;  // kVertexTexels float pairs a vertex
layout(set = 0, binding = 18) uniform usamplerBuffer indexTexels;

// Float pair k of vertex v (shared/frame.h: the pairs of scene::Vertex).
vec2 vertexPair(uint v, uint k) { return texelFetch(vertexTexels, int(v * kVertexTexels + k)).xy; }

// The vertex that index `at` of the scene names, with its draw's vertexOffset added.
uint vertexAt(uint at, int vertexOffset) { return uint(int(texelFetch(indexTexels, int(at)).x) + vertexOffset); }

#endif  // PRISM_RENDER_SCENE_TEXELS_GLSL
