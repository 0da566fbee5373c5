// The textures a GpuScene uploads: the model's, plus one packed image for each pair of separate occlusion and
// metallic-roughness images that a material reads the same way (same size, sampler, uv set and transform):
// R = occlusion, G = roughness, B = metallic, as glTF's own "ORM" convention. Both slots then name the packed
// texture, so the shader reads one texel for both (shared/material.h kMaterialOcclusionInMr): on lavapipe one
// trilinear fetch less per shaded pixel (~5 ms of a DamagedHelmet frame) and one image less to upload. Images no
// material reads any more are not uploaded. The packed texels are the two sources' bytes, and each channel's mips
// are made from that channel alone, so the picture is the same.
#pragma once
#include <deque>
#include <vector>

#include "scene/model.h"

namespace prism::gpu {

struct TextureSet {
    std::vector<scene::Material> materials;          // the model's, with the packed pairs re-pointed
    std::vector<scene::Texture> textures;             // the model's, then one per packed image
    std::vector<const scene::TextureImage*> images;  // the model's, then the packed ones
    std::deque<scene::TextureImage> packed;           // the packed images (stable addresses)
};

// `model` must have passed GpuScene's index checks (textures, images and samplers in range).
TextureSet packTextures(const scene::Model& model);

}  // namespace prism::gpu
