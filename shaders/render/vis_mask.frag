#version 460
// Visibility pass, MASK draws: vis.frag after the alpha test of the forward pass (base colour alpha x vertex
// alpha against the cutoff), so the holes are the same.
#include "shared/frame.h"
#include "shared/material.h"

layout(set = 0, binding = 1, std140) uniform MaterialBlock { Material material; };
layout(set = 0, binding = 2) uniform sampler2D materialTextures[kMaterialTextureCount];
layout(push_constant, std430) uniform Push { DrawPush draw; };

layout(location = 3) in vec4 inUv;
layout(location = 4) in vec4 inColor;
layout(location = 0) out float outId;

void main() {
    float alpha = material.baseColorFactor.a * inColor.a;
    if ((material.flags.z & (1u << kMaterialTextureBaseColor)) != 0u) {
        const vec4 r0 = material.uv[0], r1 = material.uv[1];
        const vec2 uv = r0.w > 0.5 ? inUv.zw : inUv.xy;
        alpha *= texture(materialTextures[kMaterialTextureBaseColor],
                         vec2(dot(r0.xy, uv) + r0.z, dot(r1.xy, uv) + r1.z)).a;
    }
    if (alpha < material.params2.x) discard;
    outId = float(draw.firstTriangle + uint(gl_PrimitiveID) + 1u);
}
