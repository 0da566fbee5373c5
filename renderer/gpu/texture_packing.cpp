#include "gpu/texture_packing.h"

#include <map>
#include <tuple>
#include <utility>

#include "core/huge_pages.h"

namespace prism::gpu {
namespace {

// Whether two slots read their images the same way: the same uv set, transform, sampler and image size.
bool sameReads(const TextureSet& ts, const scene::TextureRef& a, const scene::TextureRef& b) {
    if (!a.valid() || !b.valid() || !a.sameCoordinates(b)) return false;
    const scene::Texture &ta = ts.textures[size_t(a.texture)], &tb = ts.textures[size_t(b.texture)];
    const scene::TextureImage &ia = *ts.images[ta.image], &ib = *ts.images[tb.image];
    return ta.sampler == tb.sampler && ia.width == ib.width && ia.height == ib.height;
}

// A new image (and texture, through `like`'s sampler): a copy of `base`'s texels in which, for each
// (source, from, to) of `channels`, channel `to` is the source's channel `from`.
int32_t addPacked(TextureSet& ts, const scene::Texture& like, const scene::TextureImage& base, std::string name,
                  std::initializer_list<std::tuple<const scene::TextureImage*, int, int>> channels, bool srgb) {
    scene::TextureImage& p = ts.packed.emplace_back();
    p.name = std::move(name);
    p.width = base.width;
    p.height = base.height;
    p.rgba8 = core::hugePageVector<uint8_t>(base.rgba8.size());  // a fresh 16 MiB for a 2048² image
    std::copy(base.rgba8.begin(), base.rgba8.end(), p.rgba8.begin());
    for (const auto& [src, from, to] : channels)
        for (size_t i = 0; i < p.rgba8.size(); i += 4) p.rgba8[i + size_t(to)] = src->rgba8[i + size_t(from)];
    (srgb ? p.usedAsSrgb : p.usedAsLinear) = true;
    ts.images.push_back(&p);
    ts.textures.push_back({uint32_t(ts.images.size() - 1), like.sampler});
    return int32_t(ts.textures.size() - 1);
}

const scene::TextureImage& imageOf(const TextureSet& ts, const scene::TextureRef& r) {
    return *ts.images[ts.textures[size_t(r.texture)].image];
}

}  // namespace

TextureSet packTextures(const scene::Model& model) {
    TextureSet out;
    out.materials = model.materials;
    out.textures = model.textures;
    out.normalInAlpha.assign(model.materials.size(), false);
    for (const scene::TextureImage& im : model.images) out.images.push_back(&im);

    // Occlusion into metallic-roughness's R.
    std::map<std::pair<int32_t, int32_t>, int32_t> orm;  // (occlusion texture, metallic-roughness texture) -> packed
    for (scene::Material& m : out.materials) {
        scene::TextureRef &ao = m.occlusion, &mr = m.metallicRoughness;
        if (ao.texture == mr.texture || !sameReads(out, ao, mr)) continue;
        auto [it, fresh] = orm.try_emplace({ao.texture, mr.texture}, -1);
        if (fresh) {
            const scene::TextureImage &aoIm = imageOf(out, ao), &mrIm = imageOf(out, mr);
            it->second = addPacked(out, out.textures[size_t(mr.texture)], mrIm, aoIm.name + " + " + mrIm.name,
                                   {{&aoIm, 0, 0}}, false);
            for (size_t i = 3; i < out.packed.back().rgba8.size(); i += 4) out.packed.back().rgba8[i] = 255;
        }
        ao.texture = mr.texture = it->second;
    }

    // The normal map's x into metallic-roughness's A and its y into base colour's A (OPAQUE: alpha unused).
    std::map<std::tuple<int32_t, int32_t, int32_t>, std::pair<int32_t, int32_t>> nrm;  // (base, mr, normal) -> both
    for (size_t i = 0; i < out.materials.size(); ++i) {
        scene::Material& m = out.materials[i];
        scene::TextureRef &bc = m.baseColor, &mr = m.metallicRoughness, &n = m.normal;
        if (m.alphaMode != scene::AlphaMode::Opaque || !sameReads(out, n, mr) || !sameReads(out, n, bc)) continue;
        if (n.texture == mr.texture || n.texture == bc.texture || bc.texture == mr.texture) continue;
        auto [it, fresh] = nrm.try_emplace({bc.texture, mr.texture, n.texture}, std::pair(-1, -1));
        if (fresh) {
            const scene::TextureImage &bcIm = imageOf(out, bc), &mrIm = imageOf(out, mr), &nIm = imageOf(out, n);
            const int32_t b = addPacked(out, out.textures[size_t(bc.texture)], bcIm, bcIm.name + " + " + nIm.name + " y",
                                        {{&nIm, 1, 3}}, true);
            const int32_t r = addPacked(out, out.textures[size_t(mr.texture)], mrIm, mrIm.name + " + " + nIm.name + " x",
                                        {{&nIm, 0, 3}}, false);
            it->second = {b, r};
        }
        const int32_t oldMr = mr.texture;
        bc.texture = it->second.first;
        mr.texture = n.texture = it->second.second;
        if (m.occlusion.texture == oldMr && m.occlusion.sameCoordinates(mr)) m.occlusion.texture = mr.texture;
        out.normalInAlpha[i] = true;
    }
    return out;
}

}  // namespace prism::gpu
