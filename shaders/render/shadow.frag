#version 460
// Shadow pass fragment stage: depth only; alpha-masked materials cut their holes (MASK cutoff), so cut-out
// leaves cast cut-out shadows. Opaque casters use shadow_opaque.frag instead.
#include "shared/frame.h"
#include "shared/material.h"

layout(set = 0, binding = 1, std140) uniform MaterialBlock { Material material; };
layout(set = 0, binding = 2) uniform sampler2D materialTextures[kMaterialTextureCount];

layout(location = 0) in vec4 inUv;
layout(location = 1) in float inAlpha;

#include "lib/mask_alpha.glsl"

void main() {
    const float alpha = maskAlpha(inUv, inAlpha);
    if (alpha < material.params2.x) discard;
}
