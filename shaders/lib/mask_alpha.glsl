// The alpha a MASK material is tested with (base colour factor x vertex alpha x the base colour texture's alpha,
// through its KHR_texture_transform), for the passes that only cut holes: the shadow pass and the visibility
// pass. The includer declares `material` (MaterialBlock) and `materialTextures` at the forward pass's bindings.
#ifndef PRISM_LIB_MASK_ALPHA_GLSL
#define PRISM_LIB_MASK_ALPHA_GLSL

float maskAlpha(vec4 uv01, float vertexAlpha) {
    float alpha = material.baseColorFactor.a * vertexAlpha;
    if ((material.flags.z & (1u << kMaterialTextureBaseColor)) != 0u) {
        const vec4 r0 = material.uv[0], r1 = material.uv[1];
        const vec2 uv = r0.w > 0.5 ? uv01.zw : uv01.xy;
        alpha *= texture(materialTextures[kMaterialTextureBaseColor],
                         vec2(dot(r0.xy, uv) + r0.z, dot(r1.xy, uv) + r1.z)).a;
    }
    return alpha;
}

#endif  // PRISM_LIB_MASK_ALPHA_GLSL
