#version 460
// Shadow pass fragment stage: depth only; alpha-masked materials cut their holes (MASK cutoff), so cut-out
// leaves cast cut-out shadows. Opaque casters use shadow_opaque.frag instead.
#include "shared/frame.h"
#include "shared/material.h"

layout(set = 0, binding = 1, std140) uniform MaterialBlock { Material material; };
layout(set = 0, binding = 2) uniform sampler2D materialTextures[kMaterialTextureCount];

layout(location = 0) in vec4 inUv;
layout(location = 1) in float inAlpha;

void main() {
    float alpha = material.baseColorFactor.a * inAlpha;
    if ((material.flags.z & (1u << kMaterialTextureBaseColor)) != 0u) {
        const vec4 r0 = material.uv[0], r1 = material.uv[1];
        const vec2 uv = r0.w > 0.5 ? inUv.zw : inUv.xy;
        alpha *= texture(materialTextures[kMaterialTextureBaseColor],
                         vec2(dot(r0.xy, uv) + r0.z, dot(r1.xy, uv) + r1.z)).a;
    }
    if (alpha < material.params2.x) discard;
}
