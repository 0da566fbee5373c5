#version 460
// Visibility pass, MASK draws: vis.frag after the alpha test of the forward pass (base colour alpha x vertex
// alpha against the cutoff), so the holes are the same.
#include "shared/frame.h"
#include "shared/material.h"

layout(set = 0, binding = 1, std140) uniform MaterialBlock { Material material; };
layout(set = 0, binding = 2) uniform sampler2D materialTextures[kMaterialTextureCount];
layout(location = 0) flat in uint inId;  // render/vis_vertex.glsl
layout(location = 3) in vec4 inUv;
layout(location = 4) in vec4 inColor;
layout(location = 0) out float outId;

#include "lib/mask_alpha.glsl"

void main() {
    const float alpha = maskAlpha(inUv, inColor.a);
    if (alpha < material.params2.x) discard;
    outId = float(inId);
}
