// The textures a GpuScene uploads: the model's, plus packed images that let the shader read several slots with
// one texel fetch (on lavapipe each trilinear fetch costs ~2 ms of a 1280x720 DamagedHelmet frame):
// - occlusion with metallic-roughness: one image for each pair of separate occlusion and metallic-roughness
//   images that a material reads the same way (same size, sampler, uv set and transform): R = occlusion,
//   G = roughness, B = metallic, as glTF's own "ORM" convention. Both slots then name the packed texture
//   (shared/material.h kMaterialOcclusionInMr).
// - the normal map in the alpha channels of an OPAQUE material's base colour (G, the tangent-space y) and
//   metallic-roughness (R, x) images, which the material leaves unused: where the three are read the same way.
//   The shader rebuilds z = sqrt(1 - x^2 - y^2), as for two-channel (BC5) normal maps; the normal slot then
//   names the metallic-roughness texture, and TextureSet::normalInAlpha says so (kMaterialNormalInAlpha).
// Images no material reads any more are not uploaded. The packed texels are the sources' bytes, and each
// channel's mips are made from that channel alone (an sRGB image's alpha is linear), so only the rebuilt normal
// z differs from the picture without packing.
#pragma once
#include <deque>
#include <vector>

#include "scene/model.h"

namespace prism::gpu {

struct TextureSet {
    std::vector<scene::Material> materials;          // the model's, with the packed slots re-pointed
    std::vector<scene::Texture> textures;             // the model's, then one per packed image
    std::vector<const scene::TextureImage*> images;  // the model's, then the packed ones
    std::deque<scene::TextureImage> packed;           // the packed images (stable addresses)
    std::vector<bool> normalInAlpha;                  // per material: its normal map is in the alpha channels
};

// `model` must have passed GpuScene's index checks (textures, images and samplers in range).
TextureSet packTextures(const scene::Model& model);

}  // namespace prism::gpu
