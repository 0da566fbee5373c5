#include "gpu/texture_packing.h"

#include <map>
#include <utility>

#include "core/huge_pages.h"

namespace prism::gpu {

TextureSet packTextures(const scene::Model& model) {
    TextureSet out;
    out.materials = model.materials;
    out.textures = model.textures;
    for (const scene::TextureImage& im : model.images) out.images.push_back(&im);
    std::map<std::pair<uint32_t, uint32_t>, int32_t> made;  // (occlusion texture, metallic-roughness texture) -> packed
    for (scene::Material& m : out.materials) {
        scene::TextureRef &ao = m.occlusion, &mr = m.metallicRoughness;
        if (!ao.valid() || !mr.valid() || ao.texture == mr.texture || !ao.sameCoordinates(mr)) continue;
        const scene::Texture &aoTex = model.textures[size_t(ao.texture)], &mrTex = model.textures[size_t(mr.texture)];
        const scene::TextureImage &aoIm = model.images[aoTex.image], &mrIm = model.images[mrTex.image];
        if (aoTex.sampler != mrTex.sampler || aoIm.width != mrIm.width || aoIm.height != mrIm.height) continue;
        auto [it, fresh] = made.try_emplace({uint32_t(ao.texture), uint32_t(mr.texture)}, -1);
        if (fresh) {
            scene::TextureImage& p = out.packed.emplace_back();
            p.name = aoIm.name + " + " + mrIm.name;
            p.width = aoIm.width;
            p.height = aoIm.height;
            p.rgba8 = core::hugePageVector<uint8_t>(aoIm.rgba8.size());  // a fresh 16 MiB for a 2048² image
            for (size_t i = 0; i < p.rgba8.size(); i += 4) {
                p.rgba8[i] = aoIm.rgba8[i];
                p.rgba8[i + 1] = mrIm.rgba8[i + 1];
                p.rgba8[i + 2] = mrIm.rgba8[i + 2];
                p.rgba8[i + 3] = 255;
            }
            p.usedAsLinear = true;
            out.images.push_back(&p);
            out.textures.push_back({uint32_t(out.images.size() - 1), mrTex.sampler});
            it->second = int32_t(out.textures.size() - 1);
        }
        ao.texture = mr.texture = it->second;
    }
    return out;
}

}  // namespace prism::gpu
