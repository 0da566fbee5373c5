// The CPU scene model: what a glTF file (or a procedural shape) becomes before anything touches Vulkan.
// Everything is flattened and in world space: meshes hold ready-to-upload vertices, instances hold world
// matrices, lights and cameras hold world transforms. scene/gltf.h fills it from glTF 2.0, scene/procedural.h
// from shapes; gpu/ uploads it. This module knows nothing of Vulkan.
//
// Conventions: right-handed, +Y up, metres; a camera looks down its local -Z with +Y up (glTF). Texture
// coordinates as glTF: (0,0) is the top-left of the image (row 0), no flip anywhere.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace prism::scene {

// One interleaved vertex, as uploaded (gpu/ mirrors the layout in its vertex input description).
struct Vertex {
    glm::vec3 position{0};
    glm::vec3 normal{0, 0, 1};
    glm::vec4 tangent{1, 0, 0, 1};  // xyz = tangent, w = bitangent sign (+1/-1), glTF convention
    glm::vec2 uv0{0}, uv1{0};
    glm::vec4 color{1};  // COLOR_0, linear, RGBA (RGB inputs get alpha 1)
};
static_assert(sizeof(Vertex) == 72);

struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{-std::numeric_limits<float>::max()};
    bool empty() const { return min.x > max.x; }
    void extend(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
    void extend(const Bounds& b) { if (!b.empty()) { extend(b.min); extend(b.max); } }
    // The box of the 8 corners of `b` transformed by `m`.
    void extend(const Bounds& b, const glm::mat4& m);
    glm::vec3 center() const { return (min + max) * 0.5f; }
    // The largest |coordinate| of the box (0 when empty; NaN or Inf when a transform overflowed).
    float reach() const {
        if (empty()) return 0.0f;
        const glm::vec3 m = glm::max(glm::abs(min), glm::abs(max));
        return std::max(m.x, std::max(m.y, m.z));
    }
    float radius() const { return empty() ? 0.0f : glm::length(max - min) * 0.5f; }  // bounding-sphere radius
};

enum class AlphaMode : uint32_t { Opaque = 0, Mask = 1, Blend = 2 };

// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv, as the extension specifies.
struct TextureTransform {
    glm::vec2 offset{0}, scale{1};
    float rotation = 0;  // radians
    bool identity() const { return offset == glm::vec2(0) && scale == glm::vec2(1) && rotation == 0; }
    bool operator==(const TextureTransform&) const = default;
    // R(rotation) * S(scale), the part that turns uv directions (the offset moves none): rows [[cos, sin],
    // [-sin, cos]] times S, the matrix gpu/ uploads (gpu_scene.cpp, writeTransform, says why these rows).
    glm::mat2 linear() const {
        const float c = std::cos(rotation), s = std::sin(rotation);
        return glm::mat2(c * scale.x, -s * scale.x, s * scale.y, c * scale.y);  // column-major
    }
};

struct TextureRef {
    int32_t texture = -1;  // index into Model::textures; -1 = none
    uint32_t texCoord = 0; // 0 or 1 (KHR_texture_transform's texCoord override already applied)
    float scale = 1;       // normalTexture.scale or occlusionTexture.strength; 1 otherwise
    TextureTransform transform;
    bool valid() const { return texture >= 0; }
    // Read through the same uv set and transform (possibly of different textures).
    bool sameCoordinates(const TextureRef& o) const { return texCoord == o.texCoord && transform == o.transform; }
};

// glTF 2.0 metallic-roughness material plus the supported KHR_materials_* extensions. Defaults are glTF's.
struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1};
    float metallicFactor = 1, roughnessFactor = 1;
    glm::vec3 emissiveFactor{0};
    float emissiveStrength = 1;  // KHR_materials_emissive_strength
    float ior = 1.5f;            // KHR_materials_ior
    float specularFactor = 1;    // KHR_materials_specular
    glm::vec3 specularColorFactor{1};
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    bool unlit = false;  // KHR_materials_unlit
    TextureRef baseColor, metallicRoughness, normal, occlusion, emissive;
    TextureRef specular, specularColor;  // KHR_materials_specular: A channel, RGB (sRGB)
};

enum class Filter : uint8_t { Nearest, Linear };
enum class MipFilter : uint8_t { None, Nearest, Linear };  // None: sample level 0 only
enum class Wrap : uint8_t { Repeat, ClampToEdge, MirroredRepeat };

// glTF sampler; an undefined glTF filter becomes Linear (+ MipFilter::Linear), the viewer default.
struct Sampler {
    Filter magFilter = Filter::Linear, minFilter = Filter::Linear;
    MipFilter mipFilter = MipFilter::Linear;
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
    bool operator==(const Sampler&) const = default;
};

// A decoded image: 8-bit RGBA, row 0 on top, as stored (no colour conversion). Which materials' slots use it
// decides the view format: colour slots (base colour, emissive, specular colour) read it as sRGB, the others as
// linear; an image used both ways gets both (gpu/ makes two views).
struct TextureImage {
    std::string name;  // URI or "image N" (for messages)
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba8;  // width * height * 4
    bool usedAsSrgb = false, usedAsLinear = false;
};

struct Texture {
    uint32_t image = 0;    // index into Model::images
    uint32_t sampler = 0;  // index into Model::samplers (the importer adds a default sampler when needed)
};

// A coarser stand-in for a primitive's surface, drawn when the primitive is small enough on screen that its
// error stays under config::kLodPixelError (the procedural spheres make them; glTF files have none).
struct PrimitiveLod {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    float error = 0;  // object space: how far the surface strays from the shape it stands for
    // Drawn only in the frames of a moving view (passes/lod.h, config::kMovingLodPixelError), never in a still
    // or headless picture.
    bool moving = false;
};

struct Primitive {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangle list, always indexed (non-indexed input gets 0..n-1)
    int32_t material = -1;          // index into Model::materials; -1 = the glTF default material
    bool hasTangents = false;       // false: no TANGENT and none generated: the shader derives a frame per pixel
    Bounds bounds;                  // object space
    // Coarser versions, each coarser than the one before (empty: the primitive is drawn as it is). The
    // vertices and indices above are the finest, with `error` their own error.
    std::vector<PrimitiveLod> lods;
    float error = 0;
};

struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
};

// One placed mesh (a glTF node with a mesh, after flattening the hierarchy).
struct Instance {
    uint32_t mesh = 0;
    glm::mat4 world{1};
    std::string node;  // node name, for messages
    // determinant(world) < 0: triangles wind the other way (the renderer flips the front face).
    bool mirrored() const { return glm::determinant(glm::mat3(world)) < 0; }
};

// KHR_lights_punctual, in world space. Units as the extension: intensity in lux (directional) or candela
// (point, spot); attenuation 1/d^2 with the range window max(min(1 - (d/range)^4, 1), 0) when range > 0.
enum class LightType : uint32_t { Directional = 0, Point = 1, Spot = 2 };
struct Light {
    std::string name;
    LightType type = LightType::Directional;
    glm::vec3 color{1};
    float intensity = 1;
    glm::vec3 position{0};
    glm::vec3 direction{0, 0, -1};  // where the light travels (unit); glTF: the node's -Z
    float range = 0;                // 0 = infinite
    float innerConeAngle = 0, outerConeAngle = 0.7853981633974483f;  // radians (spot)
    bool castShadows = false;
    bool operator==(const Light&) const = default;
};

enum class Projection : uint32_t { Perspective, Orthographic };
struct Camera {
    std::string name;
    Projection projection = Projection::Perspective;
    float yfov = 0.7853981633974483f;  // radians (perspective)
    float aspectRatio = 0;             // 0 = the output image's; a glTF orthographic camera's: xmag / ymag
    float xmag = 1, ymag = 1;          // half extents (orthographic)
    float znear = 0.05f, zfar = 0;     // zfar 0 = infinite (perspective only)
    glm::mat4 world{1};                // camera to world; looks down local -Z, +Y up, no scale
    // The eye, target and up that lookAtCamera made `world` of (a scene file's lookAt or orbit, the window's
    // view): a saved scene writes them as they are, so that loading it gives this `world` bit for bit. Unset
    // for glTF cameras (the writer then derives a lookAt from `world`, within float rounding).
    std::optional<std::array<glm::vec3, 3>> lookAt;
    bool operator==(const Camera&) const = default;
};

struct Model {
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<TextureImage> images;
    std::vector<Sampler> samplers;
    std::vector<Instance> instances;
    std::vector<Light> lights;
    std::vector<Camera> cameras;
    // The files read to make it (each glTF, its buffer and image files): what an output must not overwrite.
    std::vector<std::filesystem::path> sourceFiles;

    // World-space bounds of every instance.
    Bounds bounds() const;
    size_t triangleCount() const;  // over instances
};

// The index in model.cameras (node order, the order glTF viewers list them) of the first camera called `name`,
// or -1; `count`, when given, gets how many are called so (names need not be unique in glTF).
int64_t findCamera(const Model& model, const std::string& name, size_t* count = nullptr);

// v / |v| without overflow or underflow: scaled by its largest |component| first, so [1e20, -1e20, 0] (whose
// squared length is Inf in float) and [1e-30, -1e-30, 0] (whose squared length is 0) keep their direction;
// plain normalisation gave a NaN or zero vector, e.g. a light that lit nothing. Zero (or non-finite) input
// gives the zero vector, for the caller to refuse or replace.
template <glm::length_t N, class T, glm::qualifier Q>
glm::vec<N, T, Q> robustNormalize(const glm::vec<N, T, Q>& v) {
    T largest = 0;
    for (glm::length_t i = 0; i < N; ++i) largest = std::max(largest, std::abs(v[i]));
    if (!(largest > 0) || !std::isfinite(largest)) return glm::vec<N, T, Q>(0);
    const glm::vec<N, T, Q> scaled = v / largest;  // largest component +-1: the length is in [1, sqrt(N)]
    return scaled / glm::length(scaled);
}

// How far from 0, 0, 0, 1 the last row of a transform given as a matrix may be (exporters' float noise); it is
// then taken as exactly 0, 0, 0, 1. Further is not an affine transform: a w of 2 had halved the model, a
// projective row distorted or erased it (glTF requires matrices that decompose to TRS).
inline constexpr float kAffineTolerance = 1e-6f;

// Whether `m`'s last row is 0, 0, 0, 1 within kAffineTolerance; if so it is set to exactly that.
inline bool makeAffine(glm::mat4& m) {
    const glm::vec4 last(m[0][3], m[1][3], m[2][3], m[3][3]);
    for (int i = 0; i < 4; ++i)
        if (!(std::abs(last[i] - (i == 3 ? 1.0f : 0.0f)) <= kAffineTolerance)) return false;
    m[0][3] = m[1][3] = m[2][3] = 0;
    m[3][3] = 1;
    return true;
}

// The largest world coordinate a model may reach: squared distances (lighting, camera framing, depth) stay
// finite in float below ~1.8e19, and a sphere of radius 1e19 had rendered as one flat colour with exit 0.
inline constexpr float kMaxWorldCoordinate = 1e18f;

// Empty when `bounds` is within kMaxWorldCoordinate, else the problem ("reaches 1e+20 in world space, ...").
std::string checkWorldReach(const Bounds& bounds);

// Why the model draws nothing, or "" when it may draw something: no mesh, no node that places one (a glTF scene
// without nodes), no triangles, or every instance scaled to zero (or to a line: its triangles have no area).
// A cheap check of the model alone; a camera that looks away is not caught.
std::string nothingToDraw(const Model& model);

// Moves `src` into `dst` with every index offset and every world transform (instances, lights, cameras)
// premultiplied by `transform`.
void appendModel(Model& dst, Model&& src, const glm::mat4& transform);

}  // namespace prism::scene
