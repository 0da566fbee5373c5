// Samplers, textures and materials. Texture references are remapped: textures whose only source is an
// unsupported extension (KHR_texture_basisu, EXT_texture_webp, ...) are dropped with a warning and every
// reference to them becomes "no texture"; images are kept only if a texture uses them, in first-use order.
#include <cmath>
#include <map>
#include <span>
#include <string>

#include "scene/gltf_internal.h"

namespace prism::scene::gltf {

namespace {

// glTF sampler enums (glTF 2.0, "Samplers").
constexpr int kNearest = 9728, kLinear = 9729, kNearestMipNearest = 9984, kLinearMipNearest = 9985,
              kNearestMipLinear = 9986, kLinearMipLinear = 9987;
constexpr int kClamp = 33071, kMirrored = 33648, kRepeat = 10497;

Result<Wrap> wrap(int v) {
    switch (v) {
        case kRepeat: return Wrap::Repeat;
        case kClamp: return Wrap::ClampToEdge;
        case kMirrored: return Wrap::MirroredRepeat;
        default: return fail("invalid wrap mode %d", v);
    }
}

Result<Sampler> convertSampler(const tinygltf::Sampler& s) {
    Sampler out;  // undefined filters: Linear with linear mips (model.h)
    switch (s.magFilter) {
        case -1:
        case kLinear: out.magFilter = Filter::Linear; break;
        case kNearest: out.magFilter = Filter::Nearest; break;
        default: return fail("invalid magFilter %d", s.magFilter);
    }
    switch (s.minFilter) {
        case -1: break;
        case kNearest: out.minFilter = Filter::Nearest; out.mipFilter = MipFilter::None; break;
        case kLinear: out.minFilter = Filter::Linear; out.mipFilter = MipFilter::None; break;
        case kNearestMipNearest: out.minFilter = Filter::Nearest; out.mipFilter = MipFilter::Nearest; break;
        case kLinearMipNearest: out.minFilter = Filter::Linear; out.mipFilter = MipFilter::Nearest; break;
        case kNearestMipLinear: out.minFilter = Filter::Nearest; out.mipFilter = MipFilter::Linear; break;
        case kLinearMipLinear: out.minFilter = Filter::Linear; out.mipFilter = MipFilter::Linear; break;
        default: return fail("invalid minFilter %d", s.minFilter);
    }
    auto ws = wrap(s.wrapS);
    if (!ws) return std::move(ws).takeError();
    auto wt = wrap(s.wrapT);
    if (!wt) return std::move(wt).takeError();
    out.wrapS = *ws;
    out.wrapT = *wt;
    return out;
}

double number(const tinygltf::Value& object, const char* key, double fallback) {
    if (!object.IsObject() || !object.Has(key)) return fallback;
    const tinygltf::Value& v = object.Get(key);
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
}

template <int N>
glm::vec<N, float> vector(const tinygltf::Value& object, const char* key, glm::vec<N, float> fallback) {
    if (!object.IsObject() || !object.Has(key)) return fallback;
    const tinygltf::Value& v = object.Get(key);
    if (!v.IsArray() || v.ArrayLen() != N) return fallback;
    glm::vec<N, float> out;
    for (int i = 0; i < N; ++i) {
        if (!v.Get(i).IsNumber()) return fallback;
        out[i] = float(v.Get(i).GetNumberAsDouble());
    }
    return out;
}

template <int N>
glm::vec<N, float> fromDoubles(const std::vector<double>& v, glm::vec<N, float> fallback) {
    if (v.size() != N) return fallback;
    glm::vec<N, float> out;
    for (int i = 0; i < N; ++i) out[i] = float(v[size_t(i)]);
    return out;
}

const tinygltf::Value* extension(const tinygltf::ExtensionMap& map, const char* name) {
    auto it = map.find(name);
    return it == map.end() ? nullptr : &it->second;
}

struct Context {
    const tinygltf::Model& gltf;
    Model& model;
    std::vector<int>& imageSources;
    MaterialNotes& notes;
    std::vector<int32_t> textureMap;  // glTF texture -> Model texture, -1 = dropped
};

// A texture info (index, texCoord, extensions) into a TextureRef, with KHR_texture_transform applied.
Result<TextureRef> textureRef(Context& c, int index, int texCoord, const tinygltf::Value* transform,
                              float scale, const char* slot) {
    TextureRef ref;
    ref.scale = scale;
    if (index < 0) return ref;  // absent
    if (size_t(index) >= c.gltf.textures.size()) return fail("%s: texture %d does not exist", slot, index);
    if (texCoord < 0) return fail("%s: invalid texCoord %d", slot, texCoord);
    if (transform && transform->IsObject()) {
        // uv' = T * R * S * uv (KHR_texture_transform); texCoord, when given, overrides the texture info's.
        ref.transform.offset = vector<2>(*transform, "offset", glm::vec2(0));
        ref.transform.scale = vector<2>(*transform, "scale", glm::vec2(1));
        ref.transform.rotation = float(number(*transform, "rotation", 0.0));
        if (transform->Has("texCoord") && transform->Get("texCoord").IsNumber())
            texCoord = transform->Get("texCoord").GetNumberAsInt();
    }
    if (texCoord > 1) {  // the vertex format carries two UV sets
        ++c.notes.unsupportedTexCoords;
        return ref;
    }
    ref.texCoord = uint32_t(texCoord);
    ref.texture = c.textureMap[size_t(index)];
    return ref;
}

Result<TextureRef> textureRef(Context& c, const tinygltf::TextureInfo& info, const char* slot) {
    return textureRef(c, info.index, info.texCoord, extension(info.extensions, "KHR_texture_transform"), 1.0f,
                      slot);
}

// A texture info stored inside an extension object (KHR_materials_specular's textures).
Result<TextureRef> textureRef(Context& c, const tinygltf::Value& ext, const char* key, const char* slot) {
    if (!ext.IsObject() || !ext.Has(key)) return TextureRef{};
    const tinygltf::Value& info = ext.Get(key);
    if (!info.IsObject() || !info.Has("index") || !info.Get("index").IsNumber())
        return fail("%s: texture info without an index", slot);
    const int texCoord = info.Has("texCoord") && info.Get("texCoord").IsNumber() ? info.Get("texCoord").GetNumberAsInt() : 0;
    const tinygltf::Value* transform = nullptr;
    if (info.Has("extensions") && info.Get("extensions").Has("KHR_texture_transform"))
        transform = &info.Get("extensions").Get("KHR_texture_transform");
    return textureRef(c, info.Get("index").GetNumberAsInt(), texCoord, transform, 1.0f, slot);
}

// The material's factors against the ranges of the glTF schema and of the material extensions.
Status checkFactors(const tinygltf::Material& m) {
    const auto& pbr = m.pbrMetallicRoughness;
    PRISM_TRY(factorsInRange(pbr.baseColorFactor, 0, 1, "baseColorFactor"));
    PRISM_TRY(factorInRange(pbr.metallicFactor, 0, 1, "metallicFactor"));
    PRISM_TRY(factorInRange(pbr.roughnessFactor, 0, 1, "roughnessFactor"));
    PRISM_TRY(factorsInRange(m.emissiveFactor, 0, 1, "emissiveFactor"));
    PRISM_TRY(factorInRange(m.alphaCutoff, 0, kAnyFloat, "alphaCutoff"));
    PRISM_TRY(factorInRange(m.normalTexture.scale, -kAnyFloat, kAnyFloat, "normalTexture.scale"));
    PRISM_TRY(factorInRange(m.occlusionTexture.strength, 0, 1, "occlusionTexture.strength"));
    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_emissive_strength"))
        PRISM_TRY(factorInRange(number(*e, "emissiveStrength", 1.0), 0, kAnyFloat, "emissiveStrength"));
    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_ior")) {
        const double ior = number(*e, "ior", 1.5);
        // The schema allows exactly 0 (a Fresnel of 1 everywhere: F0 = ((0 - 1) / (0 + 1))^2) or >= 1.
        if (ior != 0 && !(ior >= 1 && ior <= kAnyFloat)) return fail("ior %g: expected 0 or a number >= 1", ior);
    }
    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_specular")) {
        PRISM_TRY(factorInRange(number(*e, "specularFactor", 1.0), 0, 1, "specularFactor"));
        const glm::vec3 sc = vector<3>(*e, "specularColorFactor", glm::vec3(1));
        for (int i = 0; i < 3; ++i)
            PRISM_TRY(factorInRange(sc[i], 0, kAnyFloat, "specularColorFactor[" + std::to_string(i) + "]"));
    }
    return {};
}

Result<Material> convertMaterial(Context& c, const tinygltf::Material& m) {
    PRISM_TRY(checkFactors(m));
    Material out;
    out.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    out.baseColorFactor = fromDoubles<4>(pbr.baseColorFactor, glm::vec4(1));
    out.metallicFactor = float(pbr.metallicFactor);
    out.roughnessFactor = float(pbr.roughnessFactor);
    out.emissiveFactor = fromDoubles<3>(m.emissiveFactor, glm::vec3(0));
    out.alphaCutoff = float(m.alphaCutoff);
    out.doubleSided = m.doubleSided;
    if (m.alphaMode == "OPAQUE") out.alphaMode = AlphaMode::Opaque;
    else if (m.alphaMode == "MASK") out.alphaMode = AlphaMode::Mask;
    else if (m.alphaMode == "BLEND") out.alphaMode = AlphaMode::Blend;
    else ++c.notes.unknownAlphaModes;  // rendered opaque

#define PRISM_REF(dst, expr)                             \
    do {                                                 \
        auto r_ = (expr);                                \
        if (!r_) return std::move(r_).takeError();       \
        dst = *r_;                                       \
    } while (0)
    PRISM_REF(out.baseColor, textureRef(c, pbr.baseColorTexture, "baseColorTexture"));
    PRISM_REF(out.metallicRoughness, textureRef(c, pbr.metallicRoughnessTexture, "metallicRoughnessTexture"));
    PRISM_REF(out.emissive, textureRef(c, m.emissiveTexture, "emissiveTexture"));
    PRISM_REF(out.normal, textureRef(c, m.normalTexture.index, m.normalTexture.texCoord,
                                     extension(m.normalTexture.extensions, "KHR_texture_transform"),
                                     float(m.normalTexture.scale), "normalTexture"));
    PRISM_REF(out.occlusion, textureRef(c, m.occlusionTexture.index, m.occlusionTexture.texCoord,
                                        extension(m.occlusionTexture.extensions, "KHR_texture_transform"),
                                        float(m.occlusionTexture.strength), "occlusionTexture"));

    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_emissive_strength"))
        out.emissiveStrength = float(number(*e, "emissiveStrength", 1.0));
    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_ior"))
        out.ior = float(number(*e, "ior", 1.5));
    if (const tinygltf::Value* e = extension(m.extensions, "KHR_materials_specular")) {
        out.specularFactor = float(number(*e, "specularFactor", 1.0));
        out.specularColorFactor = vector<3>(*e, "specularColorFactor", glm::vec3(1));
        PRISM_REF(out.specular, textureRef(c, *e, "specularTexture", "specularTexture"));
        PRISM_REF(out.specularColor, textureRef(c, *e, "specularColorTexture", "specularColorTexture"));
    }
    if (extension(m.extensions, "KHR_materials_unlit")) out.unlit = true;
#undef PRISM_REF
    return out;
}

}  // namespace

Status factorInRange(double v, double lo, double hi, const std::string& what) {
    if (v >= lo && v <= hi) return {};
    if (hi == kAnyFloat) return fail("%s %g: expected a number >= %g", what.c_str(), v, lo);
    return fail("%s %g: expected %g..%g", what.c_str(), v, lo, hi);
}

Status factorsInRange(std::span<const double> v, double lo, double hi, const char* what) {
    for (size_t i = 0; i < v.size(); ++i) PRISM_TRY(factorInRange(v[i], lo, hi, what + ("[" + std::to_string(i) + "]")));
    return {};
}

Status convertMaterials(const tinygltf::Model& gltf, Model& model, std::vector<int>& imageSources,
                        MaterialNotes& notes) {
    Context c{gltf, model, imageSources, notes, {}};
    for (size_t i = 0; i < gltf.samplers.size(); ++i) {
        auto s = convertSampler(gltf.samplers[i]);
        if (!s) return fail("sampler %zu: %s", i, s.error().c_str());
        model.samplers.push_back(*s);
    }

    std::vector<int32_t> imageMap(gltf.images.size(), -1);  // glTF image -> Model image
    // glTF images of the same bytes (one uri, or one buffer view) -> their one Model image: decoded and uploaded
    // once (a file naming one image file eight times had decoded it eight times).
    std::map<std::pair<int, std::string>, int32_t> imageBySource;
    int32_t defaultSampler = -1;
    c.textureMap.assign(gltf.textures.size(), -1);
    for (size_t i = 0; i < gltf.textures.size(); ++i) {
        const tinygltf::Texture& t = gltf.textures[i];
        if (t.source < 0) {
            // A texture may name its image only through an extension (KHR_texture_basisu, EXT_texture_webp,
            // MSFT_texture_dds); those formats are not decoded here, so the texture is left out.
            bool extensionSource = false;
            for (const auto& [name, value] : t.extensions)
                if (value.IsObject() && value.Has("source")) extensionSource = true;
            if (!extensionSource) return fail("texture %zu has no source image", i);
            ++notes.unsupportedTextureSources;
            continue;
        }
        if (size_t(t.source) >= gltf.images.size())
            return fail("texture %zu: image %d does not exist", i, t.source);
        if (t.sampler >= 0 && size_t(t.sampler) >= gltf.samplers.size())
            return fail("texture %zu: sampler %d does not exist", i, t.sampler);
        Texture out;
        if (t.sampler >= 0) {
            out.sampler = uint32_t(t.sampler);
        } else {
            if (defaultSampler < 0) {  // glTF: no sampler = repeat wrapping and auto filtering
                defaultSampler = int32_t(model.samplers.size());
                model.samplers.push_back(Sampler{});
            }
            out.sampler = uint32_t(defaultSampler);
        }
        int32_t& image = imageMap[size_t(t.source)];
        const tinygltf::Image& src = gltf.images[size_t(t.source)];
        // Its bytes: its buffer view, else its uri (with neither, an error when decoded, it shares nothing).
        const bool named = src.bufferView >= 0 || !src.uri.empty();
        const std::pair<int, std::string> source{src.bufferView, src.bufferView >= 0 ? std::string() : src.uri};
        if (image < 0 && named)
            if (auto same = imageBySource.find(source); same != imageBySource.end()) image = same->second;
        if (image < 0) {
            image = int32_t(model.images.size());
            if (named) imageBySource[source] = image;
            TextureImage ti;
            const bool dataUri = src.uri.compare(0, 5, "data:") == 0;
            ti.name = !src.uri.empty() && !dataUri ? src.uri
                      : !src.name.empty()          ? src.name
                                                   : "image " + std::to_string(t.source);
            model.images.push_back(std::move(ti));
            imageSources.push_back(t.source);
        }
        out.image = uint32_t(image);
        c.textureMap[i] = int32_t(model.textures.size());
        model.textures.push_back(out);
    }

    for (size_t i = 0; i < gltf.materials.size(); ++i) {
        auto m = convertMaterial(c, gltf.materials[i]);
        if (!m) return fail("material %zu: %s", i, m.error().c_str());
        model.materials.push_back(std::move(*m));
    }
    // The view format each image needs: colour slots read sRGB, data slots linear (model.h).
    for (const Material& m : model.materials) {
        for (const TextureRef* r : {&m.baseColor, &m.emissive, &m.specularColor})
            if (r->valid()) model.images[model.textures[size_t(r->texture)].image].usedAsSrgb = true;
        for (const TextureRef* r : {&m.metallicRoughness, &m.normal, &m.occlusion, &m.specular})
            if (r->valid()) model.images[model.textures[size_t(r->texture)].image].usedAsLinear = true;
    }
    return {};
}

}  // namespace prism::scene::gltf
