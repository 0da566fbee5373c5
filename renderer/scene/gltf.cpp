// importGltf: runs the stages of scene/gltf_internal.h, then flattens the node hierarchy of the chosen scene
// into instances, cameras and lights with world transforms.
#include "scene/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <set>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "core/log.h"
#include "scene/camera.h"
#include "scene/gltf_internal.h"
#include "scene/gltf_mesh.h"

namespace prism::scene {

namespace {

using namespace gltf;

// What this importer implements beyond the core spec. Anything else in extensionsRequired is an error; in
// extensionsUsed, one warning (the file renders without it).
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual",      "KHR_materials_emissive_strength", "KHR_texture_transform",
    "KHR_materials_ior",        "KHR_materials_specular",          "KHR_materials_unlit",
};

// Required ones were checked before parsing (gltf_load.cpp).
void warnUnsupportedExtensions(const tinygltf::Model& gltf, const std::string& file) {
    std::string unsupported;
    for (const std::string& e : gltf.extensionsUsed)
        if (!kSupportedExtensions.count(e)) unsupported += (unsupported.empty() ? "" : ", ") + e;
    if (!unsupported.empty())
        PRISM_WARN("%s: extensions not supported, rendered without them: %s", file.c_str(), unsupported.c_str());
}

Result<glm::mat4> localMatrix(const tinygltf::Node& n, size_t index) {
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) return fail("node %zu: matrix must have 16 numbers", index);
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(n.matrix[size_t(i)]);  // column-major, as glTF
        // glTF requires a matrix that decomposes to TRS, so affine (model.h, kAffineTolerance).
        if (!makeAffine(m)) {
            const std::string label = "node " + std::to_string(index) + (n.name.empty() ? "" : " '" + n.name + "'");
            return fail("%s: matrix is not affine: its last row is %g, %g, %g, %g, expected 0, 0, 0, 1", label.c_str(),
                        n.matrix[3], n.matrix[7], n.matrix[11], n.matrix[15]);
        }
        return m;
    }
    glm::mat4 m(1);
    if (!n.translation.empty()) {
        if (n.translation.size() != 3) return fail("node %zu: translation must have 3 numbers", index);
        m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) return fail("node %zu: rotation must have 4 numbers", index);
        // Exporters round, so a slightly off quaternion is normalised (it must not scale), robustly: one of
        // length 1e20 or 1e-30 had overflowed or underflowed float to a refusal.
        const glm::dvec4 q = robustNormalize(glm::dvec4(n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]));
        if (q == glm::dvec4(0)) return fail("node %zu: rotation is not a unit quaternion", index);
        m *= glm::mat4_cast(glm::quat(float(q.w), float(q.x), float(q.y), float(q.z)));
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3) return fail("node %zu: scale must have 3 numbers", index);
        m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return m;
}

// Whether a camera or light node places `what` within the world reach that models keep (model.h):
// "WHAT: its node places it at 2e+20 in world space, beyond ...", or success.
Status checkPlacement(const std::string& what, glm::vec3 position) {
    const std::string why = checkWorldReach(Bounds{position, position});  // "reaches X in world space, ..."
    if (why.empty()) return {};
    return fail("%s: its node places it at%s", what.c_str(), why.substr(std::strlen("reaches")).c_str());
}

// "camera 3" or "camera 3 'hero'", as messages name it.
std::string cameraLabel(const tinygltf::Camera& c, size_t index) {
    std::string s = "camera " + std::to_string(index);
    return c.name.empty() ? s : s + " '" + c.name + "'";
}

// Empty when lo <= v <= hi (lo < v with loOpen), compared as the floats the camera holds; else "WHAT V:
// expected a number in [LO, HI]" with V as the file writes it. loName, when given, is written for the lower
// bound (another property's value).
std::string outside(double v, double lo, double hi, const char* what, bool loOpen = false,
                    const char* loName = nullptr) {
    const float f = float(v);
    if ((loOpen ? f > float(lo) : f >= float(lo)) && f <= float(hi)) return {};
    char bound[32], msg[200];
    std::snprintf(bound, sizeof bound, "%g", lo);
    std::snprintf(msg, sizeof msg, "%s %.9g: expected a number in %s%s, %g]", what, v, loOpen ? "(" : "[",
                  loName ? loName : bound, hi);
    return msg;
}

// The first non-empty problem, or empty.
std::string first(std::initializer_list<std::string> problems) {
    for (const std::string& p : problems)
        if (!p.empty()) return p;
    return {};
}

// A projection the renderer can draw, within the limits of camera.h that scene-file cameras share (distances
// and magnifications up to kMaxWorldCoordinate). glTF itself requires yfov > 0, znear > 0 (perspective), xmag
// and ymag not zero (and says they SHOULD NOT be negative) and zfar > znear; a yfov of pi or more had rendered
// upside down and a negative xmag or ymag mirrored, so those are errors too.
Result<Camera> convertCamera(const tinygltf::Camera& c, size_t index, const glm::mat4& world) {
    constexpr double kPi = 3.14159265358979323846;
    const double maxDistance = kMaxWorldCoordinate;
    const std::string label = cameraLabel(c, index);
    Camera out;
    out.name = c.name;
    out.world = rigidCameraWorld(world);  // model.h: "no scale"; the view direction and up as the node has them
    PRISM_TRY(checkPlacement(label, glm::vec3(world[3])));
    std::string problem;
    if (c.type == "perspective") {
        const auto& p = c.perspective;
        char yfov[112];
        std::snprintf(yfov, sizeof yfov, "perspective.yfov %.9g: expected a number in [%.3g, pi)", p.yfov,
                      double(kMinCameraFovY));
        problem = first({p.yfov >= kMinCameraFovY && p.yfov < kPi ? "" : yfov,
                         outside(p.znear, kMinCameraNear, maxDistance, "perspective.znear"),
                         p.zfar == 0 ? "" : outside(p.zfar, p.znear, maxDistance, "perspective.zfar", true, "znear"),
                         p.aspectRatio == 0 ? ""  // absent (tinygltf reads it as 0; a 0 written is refused before)
                                            : outside(p.aspectRatio, kMinCameraAspect, 1.0 / kMinCameraAspect,
                                                      "perspective.aspectRatio")});
        out.projection = Projection::Perspective;
        out.yfov = float(p.yfov);
        out.aspectRatio = float(p.aspectRatio);  // 0 (absent): the output image's
        out.znear = float(p.znear);
        out.zfar = float(p.zfar);  // 0 (absent): infinite
    } else if (c.type == "orthographic") {
        const auto& o = c.orthographic;
        problem = first({outside(o.xmag, kMinCameraMagnification, maxDistance, "orthographic.xmag"),
                         outside(o.ymag, kMinCameraMagnification, maxDistance, "orthographic.ymag"),
                         outside(o.znear, 0, maxDistance, "orthographic.znear"),
                         outside(o.zfar, o.znear, maxDistance, "orthographic.zfar", true, "znear")});
        out.projection = Projection::Orthographic;
        out.xmag = float(o.xmag);
        out.ymag = float(o.ymag);
        // The view is xmag by ymag (the spec's projection has 1/xmag and 1/ymag); projectionMatrix takes the half
        // width as ymag * aspect, so the camera's own aspect ratio says it, as a perspective one's aspectRatio
        // does (and travels as that does: a moved view drops it, a save keeps the camera as {"gltf": N}).
        out.aspectRatio = float(o.xmag / o.ymag);
        out.znear = float(o.znear);
        out.zfar = float(o.zfar);
    } else {
        problem = "unknown type '" + c.type + "'";
    }
    if (!problem.empty()) return fail("%s: %s", label.c_str(), problem.c_str());
    return out;
}

Result<Light> convertLight(const tinygltf::Light& l, size_t index, const glm::mat4& world) {
    Light out;
    out.name = l.name;
    if (l.type == "directional") out.type = LightType::Directional;
    else if (l.type == "point") out.type = LightType::Point;
    else if (l.type == "spot") out.type = LightType::Spot;
    else return fail("light %zu: unknown type '%s'", index, l.type.c_str());
    if (!l.color.empty()) {
        if (l.color.size() != 3) return fail("light %zu: color must have 3 numbers", index);
        if (Status s = factorsInRange(l.color, 0, 1, "color"); !s) return fail("light %zu: %s", index, s.error().c_str());
        out.color = glm::vec3(l.color[0], l.color[1], l.color[2]);
    }
    if (Status s = factorInRange(l.intensity, 0, kAnyFloat, "intensity"); !s)
        return fail("light %zu: %s", index, s.error().c_str());
    out.intensity = float(l.intensity);
    if (l.range < 0 || l.range > kAnyFloat)
        return fail("light %zu: range %g: expected a number > 0", index, l.range);
    out.range = float(l.range);
    if (out.type == LightType::Spot) {
        out.innerConeAngle = float(l.spot.innerConeAngle);
        out.outerConeAngle = float(l.spot.outerConeAngle);
        if (!(out.innerConeAngle >= 0 && out.innerConeAngle < out.outerConeAngle &&
              out.outerConeAngle <= 1.5707963267948966f))
            return fail("light %zu: need 0 <= innerConeAngle < outerConeAngle <= pi/2", index);
    }
    out.position = glm::vec3(world[3]);
    // Positional lights within the world reach that models keep (model.h): a light 1e20 away had lit nothing,
    // as its squared distance overflows.
    if (out.type != LightType::Directional) PRISM_TRY(checkPlacement("light " + std::to_string(index), out.position));
    // Lights shine down their local -Z; robustNormalize keeps it under a node scale of 1e20 (|d|^2 = Inf).
    const glm::vec3 d = robustNormalize(glm::mat3(world) * glm::vec3(0, 0, -1));
    if (d != glm::vec3(0)) out.direction = d;
    return out;
}

// The meshes, in glTF order (Instance::mesh is the glTF mesh index).
Status convertMeshes(const tinygltf::Model& gltf, const GltfOptions& options, Model& model, MeshNotes& notes) {
    for (size_t m = 0; m < gltf.meshes.size(); ++m) {
        const tinygltf::Mesh& src = gltf.meshes[m];
        Mesh mesh;
        mesh.name = src.name;
        for (size_t p = 0; p < src.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = src.primitives[p];
            if (prim.material >= 0 && size_t(prim.material) >= model.materials.size())
                return fail("mesh %zu primitive %zu: material %d does not exist", m, p, prim.material);
            // Generated from the normal texture's coordinates (its uv set and transform), if there is one.
            const TextureRef* tangentSource = nullptr;
            if (options.generateTangents && prim.material >= 0) {
                const TextureRef& normal = model.materials[size_t(prim.material)].normal;
                if (normal.valid()) tangentSource = &normal;
            }
            Primitive out;
            out.material = prim.material;
            auto built = buildPrimitive(gltf, prim, tangentSource, out, notes);
            if (!built) return fail("mesh %zu primitive %zu: %s", m, p, built.error().c_str());
            if (*built) mesh.primitives.push_back(std::move(out));
        }
        model.meshes.push_back(std::move(mesh));
    }
    return {};
}

// The scene's node trees, depth first with an explicit stack (deep hierarchies cannot overflow the C++
// stack); a node reached twice means a cycle or a shared child, which the spec forbids.
Status flattenNodes(const tinygltf::Model& gltf, Model& model) {
    const size_t nodeCount = gltf.nodes.size();
    std::vector<int> roots;
    if (gltf.defaultScene >= 0 || !gltf.scenes.empty()) {
        const int s = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
        if (size_t(s) >= gltf.scenes.size()) return fail("scene %d does not exist", s);
        roots = gltf.scenes[size_t(s)].nodes;
    } else {
        // No scenes: render every root node (one that is nobody's child).
        std::vector<bool> isChild(nodeCount, false);
        for (const tinygltf::Node& n : gltf.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < nodeCount) isChild[size_t(c)] = true;
        for (size_t i = 0; i < nodeCount; ++i)
            if (!isChild[i]) roots.push_back(int(i));
    }

    std::vector<bool> visited(nodeCount, false);
    std::vector<std::pair<int, glm::mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::mat4(1));
    while (!stack.empty()) {
        auto [index, parent] = stack.back();
        stack.pop_back();
        if (index < 0 || size_t(index) >= nodeCount) return fail("node %d does not exist", index);
        if (visited[size_t(index)]) return fail("node %d is reached twice (a cycle or a shared child)", index);
        visited[size_t(index)] = true;
        const tinygltf::Node& node = gltf.nodes[size_t(index)];
        auto local = localMatrix(node, size_t(index));
        if (!local) return std::move(local).takeError();
        const glm::mat4 world = parent * *local;

        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model.meshes.size())
                return fail("node %d: mesh %d does not exist", index, node.mesh);
            model.instances.push_back(Instance{uint32_t(node.mesh), world, node.name});
        }
        if (node.camera >= 0) {
            if (size_t(node.camera) >= gltf.cameras.size())
                return fail("node %d: camera %d does not exist", index, node.camera);
            auto camera = convertCamera(gltf.cameras[size_t(node.camera)], size_t(node.camera), world);
            if (!camera) return std::move(camera).takeError();
            model.cameras.push_back(std::move(*camera));
        }
        if (auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
            const tinygltf::Value& v = ext->second;
            if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsNumber())
                return fail("node %d: KHR_lights_punctual without a light index", index);
            const int light = v.Get("light").GetNumberAsInt();
            if (light < 0 || size_t(light) >= gltf.lights.size())
                return fail("node %d: light %d does not exist", index, light);
            auto l = convertLight(gltf.lights[size_t(light)], size_t(light), world);
            if (!l) return std::move(l).takeError();
            model.lights.push_back(std::move(*l));
        }
        for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
    }
    return {};
}

Result<Model> import(const std::filesystem::path& path, const GltfOptions& options) {
    const std::string file = path.string();
    auto loaded = load(path);
    if (!loaded) return std::move(loaded).takeError();
    const tinygltf::Model& gltf = loaded->model;
    warnUnsupportedExtensions(gltf, file);

    Model model;
    model.sourceFiles.push_back(path);
    model.sourceFiles.insert(model.sourceFiles.end(), loaded->files.begin(), loaded->files.end());
    std::vector<int> imageSources;
    MaterialNotes materialNotes;
    PRISM_TRY(convertMaterials(gltf, model, imageSources, materialNotes));
    MeshNotes meshNotes;
    PRISM_TRY(convertMeshes(gltf, options, model, meshNotes));
    PRISM_TRY(flattenNodes(gltf, model));
    if (options.decodeImages) PRISM_TRY(decodeImages(*loaded, imageSources, model));

    // One warning per kind of thing left out.
    const char* f = file.c_str();
    if (meshNotes.skippedNonTriangles)
        PRISM_WARN("%s: %zu point/line primitives skipped (triangles only)", f, meshNotes.skippedNonTriangles);
    if (meshNotes.skippedNoPosition)
        PRISM_WARN("%s: %zu primitives without POSITION skipped", f, meshNotes.skippedNoPosition);
    if (meshNotes.nonFinitePositions)
        PRISM_WARN("%s: %zu NaN/Inf position components set to 0", f, meshNotes.nonFinitePositions);
    if (meshNotes.tangentsWithoutUvs)
        PRISM_WARN("%s: %zu primitives lack the UV set of their normal texture: no tangents generated", f,
                   meshNotes.tangentsWithoutUvs);
    if (materialNotes.unsupportedTextureSources)
        PRISM_WARN("%s: %zu textures have only an unsupported source (KHR_texture_basisu, EXT_texture_webp, "
                   "...): rendered without them", f, materialNotes.unsupportedTextureSources);
    if (materialNotes.unsupportedTexCoords)
        PRISM_WARN("%s: %zu textures use TEXCOORD_2 or above (unsupported): rendered without them", f,
                   materialNotes.unsupportedTexCoords);
    if (materialNotes.unknownAlphaModes)
        PRISM_WARN("%s: %zu materials have an unknown alphaMode: rendered opaque", f, materialNotes.unknownAlphaModes);
    return model;
}

}  // namespace

bool gltf::isSupportedExtension(const std::string& name) { return kSupportedExtensions.count(name) > 0; }

Result<Model> importGltf(const std::filesystem::path& path, const GltfOptions& options) {
    auto model = import(path, options);
    if (!model) return fail("%s: %s", path.c_str(), model.error().c_str());
    return model;
}

}  // namespace prism::scene
