// The material table shared by gpu/ (C++, which fills it from scene::Material) and the forward shaders (GLSL).
// One Material per draw, bound as a uniform buffer range (push descriptor) at a stride of
// gpu::GpuScene::materialStride() (sizeof rounded up to minUniformBufferOffsetAlignment). Textures are bound
// beside it, one combined image sampler per slot (kMaterialTexture* + binding kMaterialTextureBinding0); a slot
// without a texture gets a neutral 1x1 texture and its bit in flags.z is clear, so the shader can skip it.
#ifndef PRISM_SHARED_MATERIAL_H
#define PRISM_SHARED_MATERIAL_H

#include "shared/glsl_cpp.h"

PRISM_GPU_BEGIN

// Texture slots (bit i of Material.flags.z = slot i has a texture).
PRISM_CONST uint kMaterialTextureBaseColor = 0u;          // sRGB, RGBA
PRISM_CONST uint kMaterialTextureMetallicRoughness = 1u;  // linear, G = roughness, B = metallic
PRISM_CONST uint kMaterialTextureNormal = 2u;             // linear, tangent space
PRISM_CONST uint kMaterialTextureOcclusion = 3u;          // linear, R
PRISM_CONST uint kMaterialTextureEmissive = 4u;           // sRGB
PRISM_CONST uint kMaterialTextureSpecular = 5u;           // linear, A (KHR_materials_specular)
PRISM_CONST uint kMaterialTextureSpecularColor = 6u;      // sRGB (KHR_materials_specular)
PRISM_CONST uint kMaterialTextureCount = 7u;

// Material.flags.y bits.
PRISM_CONST uint kMaterialUnlit = 1u;
PRISM_CONST uint kMaterialDoubleSided = 2u;
// Occlusion is the R channel of the metallic-roughness texture, read once for both (the glTF "ORM" packing: the
// same texture through the same uv set and transform). The occlusion slot's bit in flags.z is then clear.
PRISM_CONST uint kMaterialOcclusionInMr = 4u;
// The normal map is in the alpha channels: x in the metallic-roughness texel's, y in the base colour texel's
// (an OPAQUE material's, whose alpha is unused); the shader rebuilds z (gpu/texture_packing.h). The normal slot's
// bit in flags.z is then clear, and its uv transform is the metallic-roughness slot's.
PRISM_CONST uint kMaterialNormalInAlpha = 8u;

// Material.flags.x: alpha mode (scene::AlphaMode).
PRISM_CONST uint kAlphaOpaque = 0u;
PRISM_CONST uint kAlphaMask = 1u;
PRISM_CONST uint kAlphaBlend = 2u;

struct Material {
    vec4 baseColorFactor;  // linear RGBA
    vec4 emissive;         // rgb = emissiveFactor * emissiveStrength, a unused
    vec4 specularColor;    // rgb = specularColorFactor, a = specularFactor
    vec4 params;           // x metallic, y roughness, z normal scale, w occlusion strength
    vec4 params2;          // x alpha cutoff, y ior, zw unused
    uvec4 flags;           // x alpha mode, y kMaterial* bits, z texture mask, w unused
    // KHR_texture_transform per slot s, as a 2x3 affine map with the texCoord set:
    //   uv[2s] = (a, b, c, texCoord), uv[2s+1] = (d, e, f, 0);  uv' = (a u + b v + c, d u + e v + f)
    vec4 uv[14];
};

PRISM_GPU_END

#ifdef __cplusplus
static_assert(sizeof(prism::gpu::Material) == 320);
#endif

#endif  // PRISM_SHARED_MATERIAL_H
