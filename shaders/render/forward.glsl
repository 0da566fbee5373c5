// Forward pass fragment stage: glTF 2.0 metallic-roughness material, punctual lights with shadow maps, IBL.
// Output: scene-linear radiance, premultiplied alpha (blend mode draws blend with ONE, ONE_MINUS_SRC_ALPHA).
// Two entry files: forward.frag (the image) and forward_debug.frag, which defines PRISM_DEBUG_VIEWS for the
// debug views (frame.counts.y). The views live in their own pipelines because their code in the main shader,
// though never taken, cost lavapipe ~12% of the forward pass (a larger JIT-compiled shader).
// The shading itself is lib/surface.glsl, which the visibility path's shade pass shares.
#include "shared/frame.h"
#include "shared/material.h"

layout(push_constant, std430) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec4 inUv;
layout(location = 4) in vec4 inColor;
#ifdef PRISM_DEBUG_VIEWS
// The position at a covered sample, for the depth view: at the pixel centre, which a silhouette's triangle may
// not cover, the position is extrapolated off the surface (a sphere's rim pixels had shown depths past its
// centre). Only the depth view reads it; the rest shades at the centre, as the image does.
layout(location = 5) centroid in vec3 inWorldPosCentroid;
#endif

layout(location = 0) out vec4 outColor;

#include "lib/surface.glsl"

void main() {
    SurfaceInput si;
    si.worldPos = inWorldPos;
    si.normal = inNormal;
    si.tangent = inTangent;
    si.uv = inUv;
    si.color = inColor;
    si.frontFacing = gl_FrontFacing;
#ifdef PRISM_DEBUG_VIEWS
    si.coveredPos = inWorldPosCentroid;
#endif
    si.hasTangents = (draw.flags & kDrawHasTangents) != 0u;
    si.dpdx = dFdx(inWorldPos);
    si.dpdy = dFdy(inWorldPos);
    si.duvdx = dFdx(inUv);
    si.duvdy = dFdy(inUv);
    bool discarded;
    outColor = shadeSurface(material, si, discarded);
    if (discarded) discard;
}
