#include "scene/model.h"

#include <algorithm>
#include <glm/geometric.hpp>

namespace prism::scene {

void Bounds::extend(const Bounds& b, const glm::mat4& m) {
    if (b.empty()) return;
    for (int i = 0; i < 8; ++i) {
        glm::vec3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
        extend(glm::vec3(m * glm::vec4(c, 1.0f)));
    }
}

Bounds Model::bounds() const {
    Bounds out;
    for (const Instance& inst : instances)
        for (const Primitive& p : meshes[inst.mesh].primitives) out.extend(p.bounds, inst.world);
    return out;
}

size_t Model::triangleCount() const {
    size_t n = 0;
    for (const Instance& inst : instances)
        for (const Primitive& p : meshes[inst.mesh].primitives) n += p.indices.size() / 3;
    return n;
}

std::string nothingToDraw(const Model& model) {
    if (model.meshes.empty()) return "no meshes";
    if (model.instances.empty())
        return std::to_string(model.meshes.size()) + (model.meshes.size() == 1 ? " mesh" : " meshes") +
               ", but no node places one";
    if (model.triangleCount() == 0) return "the meshes have no triangles";
    // A linear map of rank 2 or 3 keeps some triangle's area; rank 0 or 1 (every cross product of two columns
    // zero) makes every triangle a point or a line.
    const bool allFlat = std::all_of(model.instances.begin(), model.instances.end(), [](const Instance& inst) {
        const glm::mat3 m(inst.world);
        return glm::cross(m[0], m[1]) == glm::vec3(0) && glm::cross(m[1], m[2]) == glm::vec3(0) &&
               glm::cross(m[2], m[0]) == glm::vec3(0);
    });
    if (allFlat)
        return model.instances.size() == 1 ? "its one model is scaled to zero" : "every model is scaled to zero";
    return {};
}

std::string checkWorldReach(const Bounds& bounds) {
    const float reach = bounds.reach();
    if (std::isfinite(reach) && reach <= kMaxWorldCoordinate) return {};
    char msg[160];
    std::snprintf(msg, sizeof msg, "reaches %g in world space, beyond the %g that float positions and distances hold",
                  double(reach), double(kMaxWorldCoordinate));
    return msg;
}

void appendModel(Model& dst, Model&& src, const glm::mat4& transform) {
    const auto meshBase = uint32_t(dst.meshes.size());
    const auto materialBase = int32_t(dst.materials.size());
    const auto textureBase = int32_t(dst.textures.size());
    const auto imageBase = uint32_t(dst.images.size());
    const auto samplerBase = uint32_t(dst.samplers.size());

    for (Mesh& mesh : src.meshes) {
        for (Primitive& p : mesh.primitives)
            if (p.material >= 0) p.material += materialBase;
        dst.meshes.push_back(std::move(mesh));
    }
    for (Material& m : src.materials) {
        for (TextureRef* t : {&m.baseColor, &m.metallicRoughness, &m.normal, &m.occlusion, &m.emissive, &m.specular,
                              &m.specularColor})
            if (t->valid()) t->texture += textureBase;
        dst.materials.push_back(std::move(m));
    }
    for (Texture t : src.textures) {
        t.image += imageBase;
        t.sampler += samplerBase;
        dst.textures.push_back(t);
    }
    for (TextureImage& i : src.images) dst.images.push_back(std::move(i));
    for (Sampler& s : src.samplers) dst.samplers.push_back(s);
    for (auto& f : src.sourceFiles) dst.sourceFiles.push_back(std::move(f));
    for (Instance& i : src.instances) {
        i.mesh += meshBase;
        i.world = transform * i.world;
        dst.instances.push_back(std::move(i));
    }
    const glm::mat3 linear(transform);
    for (Light& l : src.lights) {
        l.position = glm::vec3(transform * glm::vec4(l.position, 1.0f));
        const glm::vec3 d = robustNormalize(linear * l.direction);  // a scale of 1e20 must not lose it
        if (d != glm::vec3(0)) l.direction = d;
        dst.lights.push_back(std::move(l));
    }
    for (Camera& c : src.cameras) {
        c.world = transform * c.world;
        dst.cameras.push_back(std::move(c));
    }
}

int64_t findCamera(const Model& model, const std::string& name, size_t* count) {
    int64_t first = -1;
    size_t n = 0;
    for (size_t i = 0; i < model.cameras.size(); ++i)
        if (model.cameras[i].name == name) {
            if (first < 0) first = int64_t(i);
            ++n;
        }
    if (count) *count = n;
    return first;
}

}  // namespace prism::scene
