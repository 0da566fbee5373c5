// The visibility pass's vertex stage (render/vis.vert, render/vis_mask.vert): a non-indexed draw that pulls its
// vertices through the index and vertex texel buffers (the shade pass's own view of the scene, shared/frame.h
// kBindingVertices/kBindingIndices), so that the triangle's id reaches the fragment as a flat value of all three
// of its vertices.
//
// Why not gl_PrimitiveID with an indexed draw: without a geometry shader, lavapipe's vertex pipeline gives it
// to the fragment shader by assembling every triangle anew, with its own copy of each vertex and the id as an
// extra output (~1 ms of the DamagedHelmet bench frame's visibility pass); here each vertex of a triangle
// simply computes it. gl_VertexIndex counts from the draw's first index (vkCmdDraw's firstVertex).
#include "shared/frame.h"
#include "render/scene_texels.glsl"

layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };
layout(push_constant, std430) uniform Push { DrawPush draw; };

layout(location = 0) flat out uint outId;
#ifdef PRISM_VIS_MASK
layout(location = 3) out vec4 outUv;  // xy = TEXCOORD_0, zw = TEXCOORD_1
layout(location = 4) out vec4 outColor;
#endif

void main() {
    const uint v = vertexAt(uint(gl_VertexIndex), draw.vertexOffset);
    const vec2 xy = vertexPair(v, 0u), zn = vertexPair(v, 1u);
    // 1 + the triangle's index among the frame's visibility triangles (firstTriangle is the draw's first
    // triangle less its first index / 3: every primitive's index count is a multiple of 3, GpuScene).
    outId = draw.firstTriangle + uint(gl_VertexIndex) / 3u + 1u;
#ifdef PRISM_VIS_MASK
    outUv = vec4(vertexPair(v, 5u), vertexPair(v, 6u));
    outColor = vec4(vertexPair(v, 7u), vertexPair(v, 8u));
#endif
    gl_Position = frame.viewProj * (draw.world * vec4(xy, zn.x, 1.0));
}
