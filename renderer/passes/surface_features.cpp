#include "passes/surface_features.h"

#include <algorithm>
#include <cmath>

#include "gpu/gpu_scene.h"
#include "ibl/bake.h"
#include "shared/features.h"

namespace prism::passes {

uint32_t frameFeatures(const gpu::Frame& frame) {
    uint32_t bits = 0;
    for (uint32_t i = 0; i < frame.counts.x; ++i) {
        const gpu::Light& l = frame.lights[i];
        if (uint32_t(l.direction.w) != gpu::kLightDirectional) bits |= gpu::kFeatureLocalLights;
        if (l.color.w >= 0.0f) bits |= gpu::kFeatureShadows;
    }
    bits |= (frame.counts.z & gpu::kFrameShIrradiance) ? gpu::kFeatureShIrradiance : gpu::kFeatureIrradianceCube;
    // The specular mips' roughness: prism-bake's linear table (ibl::mipRoughness) needs no lookup.
    const uint32_t mips = std::min<uint32_t>(uint32_t(frame.env.w), PRISM_MAX_SPECULAR_MIPS);
    for (uint32_t m = 0; m < mips; ++m)
        if (std::abs(frame.mipRoughness[m / 4][m % 4] - ibl::mipRoughness(m, mips)) > 1e-6f)
            bits |= gpu::kFeatureMipRoughnessTable;
    const uint32_t lights = std::min<uint32_t>(frame.counts.x, PRISM_MAX_LIGHTS);  // + 1 fits the field
    bits |= (lights + 1u) << gpu::kFeatureLightCountShift;
    return bits;
}

uint32_t drawFeatures(uint32_t frameBits, const gpu::DrawItem& draw, const gpu::Material& material) {
    const uint32_t textures = material.flags.z & gpu::kFeatureTextures;
    uint32_t bits = frameBits | textures;
    if (material.flags.x == gpu::kAlphaMask) bits |= gpu::kFeatureAlphaMask;
    if (material.flags.y & gpu::kMaterialUnlit) bits |= gpu::kFeatureUnlit;
    const bool normalInAlpha = (material.flags.y & gpu::kMaterialNormalInAlpha) != 0u;
    if (normalInAlpha) bits |= gpu::kFeatureNormalInAlpha;
    if ((textures & (1u << gpu::kMaterialTextureNormal)) || normalInAlpha)
        bits |= draw.hasTangents ? gpu::kFeatureTangentFrame : gpu::kFeatureDerivedFrame;
    if (draw.vertexColors) bits |= gpu::kFeatureVertexColor;
    const glm::vec3 specularColor(material.specularColor);
    if ((textures & (1u << gpu::kMaterialTextureSpecularColor)) || specularColor.r != specularColor.g ||
        specularColor.g != specularColor.b)
        bits |= gpu::kFeatureSpecularColor;
    for (uint32_t s = 0; s < gpu::kMaterialTextureCount; ++s)
        if ((textures & (1u << s)) && material.uv[2 * s].w > 0.5f) bits |= gpu::kFeatureUv1;
    return bits;
}

std::vector<uint32_t> featureKeys(const std::vector<gpu::DrawItem>& draws, const std::vector<gpu::Material>& materials,
                                  uint32_t frameBits, uint32_t maxVariants) {
    std::vector<uint32_t> keys, distinct;
    uint32_t all = 0;
    for (const gpu::DrawItem& d : draws) {
        keys.push_back(drawFeatures(frameBits, d, materials[d.material]));
        all |= keys.back();
        if (std::find(distinct.begin(), distinct.end(), keys.back()) == distinct.end()) distinct.push_back(keys.back());
    }
    if (distinct.size() > maxVariants) std::fill(keys.begin(), keys.end(), all);
    return keys;
}

}  // namespace prism::passes
