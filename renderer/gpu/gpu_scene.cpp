#include "gpu/gpu_scene.h"

#include <atomic>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "config.h"
#include "core/log.h"
#include "gpu/texture_packing.h"
#include "image/image.h"
#include "shared/frame.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/timing.h"

namespace prism::gpu {

namespace {

// The matrix that carries object-space normals to world space: the cofactor matrix of the 3x3 part (its columns
// the cross products of world's columns: det(M) times the inverse transpose, but finite where M is singular),
// times the sign of the determinant so that a mirrored instance's normals point as the inverse transpose's, and
// scaled to a largest entry of 1 (the shaders normalise). The inverse transpose had made a node scaled to 0
// along one axis, a flat quad at [1, 1, 0], black: a singular matrix's inverse is not finite.
glm::mat3 normalMatrix(const glm::mat3& m) {
    const glm::dmat3 d(m);
    glm::dmat3 c(glm::cross(d[1], d[2]), glm::cross(d[2], d[0]), glm::cross(d[0], d[1]));
    if (glm::determinant(d) < 0) c = -c;
    double largest = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) largest = std::max(largest, std::abs(c[i][j]));
    return largest > 0 ? glm::mat3(c / largest) : glm::mat3(1);
}

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }


// Indices into GpuScene::images_ of the neutral textures.
constexpr int32_t kNeutralWhite = 0, kNeutralNormal = 1;

// Colour slots hold sRGB-encoded colours; the others hold data (glTF 2.0, 3.9.x; KHR_materials_specular).
constexpr bool slotIsSrgb(uint32_t slot) {
    return slot == kMaterialTextureBaseColor || slot == kMaterialTextureEmissive ||
           slot == kMaterialTextureSpecularColor;
}

std::array<const scene::TextureRef*, kMaterialTextureCount> slots(const scene::Material& m) {
    return {&m.baseColor, &m.metallicRoughness, &m.normal, &m.occlusion, &m.emissive, &m.specular, &m.specularColor};
}

// KHR_texture_transform as the 2x3 map of shaders/shared/material.h: uv' = T * R * S * uv with
//   R = [[cos, sin], [-sin, cos]]  (rows).
// Why this R and not the transpose: the extension's GLSL listing, mat3(cos, sin, 0, -sin, cos, 0, ...), read as
// GLSL (column-major) is the transpose of this; glTF issue #1563 documents that the ratified behaviour, which the
// Khronos Sample Viewer, Babylon.js, three.js, Blender's importer and the TextureTransformTest sample model all
// agree on, is "counter-clockwise in UV space (v down)", i.e. the rows above. So
//   u' =  cos*sx*u + sin*sy*v + ox,   v' = -sin*sx*u + cos*sy*v + oy.
void writeTransform(Material& rec, uint32_t slot, const scene::TextureRef& ref) {
    const glm::mat2 rs = ref.transform.linear();  // R * S, column-major: rs[column][row]
    rec.uv[2 * slot] = glm::vec4(rs[0][0], rs[1][0], ref.transform.offset.x, float(ref.texCoord));
    rec.uv[2 * slot + 1] = glm::vec4(rs[0][1], rs[1][1], ref.transform.offset.y, 0.0f);
}

// The same texture read the same way: one fetch serves both slots.
bool sameSampling(const scene::TextureRef& a, const scene::TextureRef& b) {
    return a.valid() && a.texture == b.texture && a.sameCoordinates(b);
}

// `normalInAlpha`: the normal map is in the alpha channels of the base colour and metallic-roughness texels
// (gpu/texture_packing.h), and the normal slot names the latter.
Material makeRecord(const scene::Material& m, uint32_t textureMask, bool normalInAlpha) {
    const bool orm = sameSampling(m.occlusion, m.metallicRoughness);
    if (orm) textureMask &= ~(1u << kMaterialTextureOcclusion);  // read with the metallic-roughness texel
    if (normalInAlpha) textureMask &= ~(1u << kMaterialTextureNormal);
    Material rec{};
    rec.baseColorFactor = m.baseColorFactor;
    rec.emissive = glm::vec4(m.emissiveFactor * m.emissiveStrength, 0.0f);
    rec.specularColor = glm::vec4(m.specularColorFactor, m.specularFactor);
    rec.params = glm::vec4(m.metallicFactor, m.roughnessFactor, m.normal.scale, m.occlusion.scale);
    rec.params2 = glm::vec4(m.alphaCutoff, m.ior, 0.0f, 0.0f);
    rec.flags = glm::uvec4(uint32_t(m.alphaMode), (m.unlit ? kMaterialUnlit : 0u) |
                                                      (m.doubleSided ? kMaterialDoubleSided : 0u) |
                                                      (orm ? kMaterialOcclusionInMr : 0u) |
                                                      (normalInAlpha ? kMaterialNormalInAlpha : 0u),
                           textureMask, 0u);
    const auto refs = slots(m);
    for (uint32_t s = 0; s < kMaterialTextureCount; ++s) {
        if (textureMask & (1u << s)) {
            writeTransform(rec, s, *refs[s]);
        } else {
            rec.uv[2 * s] = glm::vec4(1, 0, 0, 0);  // identity, texCoord 0
            rec.uv[2 * s + 1] = glm::vec4(0, 1, 0, 0);
        }
    }
    return rec;
}

VkFilter toVk(scene::Filter f) { return f == scene::Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR; }
VkSamplerAddressMode toVk(scene::Wrap w) {
    switch (w) {
        case scene::Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        case scene::Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        case scene::Wrap::Repeat: break;
    }
    return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

VkSampler createSampler(vk::Context& ctx, const scene::Sampler& s, bool anisotropy) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = toVk(s.magFilter);
    info.minFilter = toVk(s.minFilter);
    info.mipmapMode = s.mipFilter == scene::MipFilter::Linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR
                                                              : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = toVk(s.wrapS);
    info.addressModeV = toVk(s.wrapT);
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    // Anisotropy only refines a filtered minification; with nearest filters it would change what glTF asks for.
    info.anisotropyEnable = anisotropy && s.minFilter == scene::Filter::Linear && s.mipFilter != scene::MipFilter::None;
    info.maxAnisotropy = info.anisotropyEnable
                             ? std::min(config::kTextureMaxAnisotropy, ctx.properties().limits.maxSamplerAnisotropy)
                             : 1.0f;
    info.minLod = 0.0f;
    info.maxLod = s.mipFilter == scene::MipFilter::None ? 0.0f : VK_LOD_CLAMP_NONE;  // None: level 0 only
    VkSampler sampler;
    VK_CHECK(vkCreateSampler(ctx.device(), &info, nullptr, &sampler));
    ctx.setName(sampler, VK_OBJECT_TYPE_SAMPLER, "material sampler");
    return sampler;
}

// CPU mip chain of an RGBA8 image (only when the device cannot blit-filter the format): 2x2 box in linear light
// for sRGB, like the GPU path.
std::vector<std::vector<uint8_t>> cpuMips(const scene::TextureImage& src, bool srgb, uint32_t levels) {
    image::Image f(src.width, src.height, 4);
    for (size_t i = 0; i < f.pixels.size(); ++i) {
        const float v = src.rgba8[i] / 255.0f;
        f.pixels[i] = srgb && i % 4 != 3 ? image::srgbToLinear(v) : v;
    }
    std::vector<std::vector<uint8_t>> out;
    for (uint32_t l = 1; l < levels; ++l) {
        f = image::downsample2x(f);
        std::vector<uint8_t> bytes(f.pixels.size());
        for (size_t i = 0; i < bytes.size(); ++i) {
            const float v = srgb && i % 4 != 3 ? image::linearToSrgb(f.pixels[i]) : f.pixels[i];
            bytes[i] = uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
        }
        out.push_back(std::move(bytes));
    }
    return out;
}

// One texture to upload: a scene image in one colour space (an image used both ways is two of these sharing the
// staging bytes of level 0).
struct TextureJob {
    uint32_t sceneImage = 0;
    bool srgb = false;
    int32_t slot = -1;          // index into GpuScene::images_
    VkDeviceSize offset = 0;    // of level 0 in the batch's staging buffer
    std::vector<VkDeviceSize> cpuLevelOffsets;  // CPU mips only: levels 1.. in the staging buffer
};

}  // namespace

GpuScene::~GpuScene() {
    for (VkSampler s : samplers_) vkDestroySampler(ctx_.device(), s, nullptr);
}

std::vector<VkVertexInputBindingDescription> GpuScene::vertexBindings() {
    return {{0, sizeof(scene::Vertex), VK_VERTEX_INPUT_RATE_VERTEX}};
}

std::vector<VkVertexInputAttributeDescription> GpuScene::vertexAttributes() {
    using V = scene::Vertex;
    return {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, uint32_t(offsetof(V, position))},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, uint32_t(offsetof(V, normal))},
        {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, uint32_t(offsetof(V, tangent))},
        {3, 0, VK_FORMAT_R32G32_SFLOAT, uint32_t(offsetof(V, uv0))},
        {4, 0, VK_FORMAT_R32G32_SFLOAT, uint32_t(offsetof(V, uv1))},
        {5, 0, VK_FORMAT_R32G32B32A32_SFLOAT, uint32_t(offsetof(V, color))},
    };
}

std::span<const VkDescriptorImageInfo> GpuScene::materialTextures(uint32_t material) const {
    if (material >= materialCount())
        vk::vkFailed(VK_ERROR_UNKNOWN, "GpuScene::materialTextures: material index out of range", __FILE__, __LINE__);
    return {textureInfos_.data() + size_t(material) * kMaterialTextureCount, kMaterialTextureCount};
}

const vk::Image* GpuScene::textureImage(uint32_t image, bool srgb) const {
    if (image >= imageIndex_.size()) return nullptr;
    const int32_t i = imageIndex_[image][srgb ? 1 : 0];
    return i < 0 ? nullptr : &images_[size_t(i)];
}

Result<std::unique_ptr<GpuScene>> GpuScene::create(vk::Context& ctx, const scene::Model& model,
                                                   const GpuSceneOptions& options) {
    const auto start = Clock::now();
    std::unique_ptr<GpuScene> s(new GpuScene(ctx));
    static std::atomic<uint64_t> serial{0};
    s->id_ = ++serial;
    PRISM_TRY(s->build(model, options));
    s->stats_.totalMs = msSince(start);
    PRISM_DEBUG("gpu scene: %u draws, %llu triangles, %u textures (%.1f MB), %u materials, %u samplers, upload "
                "%.1f ms", s->stats_.draws, (unsigned long long)s->stats_.triangles, s->stats_.textures,
                s->stats_.textureBytes / 1e6, s->stats_.materials, s->stats_.samplers, s->stats_.uploadMs);
    return s;
}

Status GpuScene::build(const scene::Model& model, const GpuSceneOptions& options) {
    const uint64_t batchLimit = options.uploadBatchBytes ? options.uploadBatchBytes : config::kUploadBatchBytes;
    // --- Validate indices, so that nothing below can read out of range (a bad file must be an error) ----------
    const uint32_t maxSide = ctx_.properties().limits.maxImageDimension2D;
    for (size_t i = 0; i < model.images.size(); ++i) {
        const scene::TextureImage& im = model.images[i];
        if (im.width == 0 || im.height == 0 || im.rgba8.size() != size_t(im.width) * im.height * 4)
            return fail("%s: image data does not match its size %ux%u", im.name.c_str(), im.width, im.height);
        if (im.width > maxSide || im.height > maxSide)
            return fail("%s: %ux%u is larger than this device's maxImageDimension2D (%u)", im.name.c_str(), im.width,
                        im.height, maxSide);
    }
    for (size_t t = 0; t < model.textures.size(); ++t)
        if (model.textures[t].image >= model.images.size() || model.textures[t].sampler >= model.samplers.size())
            return fail("texture %zu: image %u or sampler %u out of range", t, model.textures[t].image,
                        model.textures[t].sampler);
    for (const scene::Material& m : model.materials)
        for (const scene::TextureRef* r : slots(m))
            if (r->valid() && (size_t(r->texture) >= model.textures.size() || r->texCoord > 1))
                return fail("material '%s': texture %d (texCoord %u) out of range", m.name.c_str(), r->texture,
                            r->texCoord);
    uint64_t vertexCount = 0, indexCount = 0;
    for (const scene::Mesh& mesh : model.meshes)
        for (const scene::Primitive& p : mesh.primitives) {
            if (p.material >= int32_t(model.materials.size()))
                return fail("mesh '%s': material %d out of range", mesh.name.c_str(), p.material);
            // The primitive and each of its levels of detail.
            auto count = [&](const std::vector<scene::Vertex>& vs, const std::vector<uint32_t>& is) -> Status {
                for (uint32_t idx : is)
                    if (idx >= vs.size())
                        return fail("mesh '%s': index %u out of range (%zu vertices)", mesh.name.c_str(), idx,
                                    vs.size());
                vertexCount += vs.size();
                indexCount += is.size();
                return {};
            };
            PRISM_TRY(count(p.vertices, p.indices));
            for (const scene::PrimitiveLod& l : p.lods) PRISM_TRY(count(l.vertices, l.indices));
        }
    if (vertexCount > uint64_t(INT32_MAX) || indexCount > uint64_t(UINT32_MAX))
        return fail("scene too large: %llu vertices, %llu indices", (unsigned long long)vertexCount,
                    (unsigned long long)indexCount);
    for (const scene::Instance& inst : model.instances)
        if (inst.mesh >= model.meshes.size())
            return fail("node '%s': mesh %u out of range", inst.node.c_str(), inst.mesh);

    // --- CPU side: vertex/index arrays, material records, draws ----------------------------------------------
    std::vector<scene::Vertex> vertices;
    std::vector<uint32_t> indices;
    vertices.reserve(vertexCount);
    indices.reserve(indexCount);
    struct Range {
        DrawLod geometry;
        std::vector<DrawLod> lods;  // errors in object space here
        scene::Bounds bounds;
        bool colored;
    };
    // Whole triangles only (a loaded primitive has them; a hand-made one may not): every draw then starts at a
    // multiple of 3, which the visibility pass's triangle ids count on (render/vis_vertex.glsl).
    auto append = [&](const std::vector<scene::Vertex>& vs, const std::vector<uint32_t>& is, float error) {
        const size_t whole = is.size() - is.size() % 3;
        const DrawLod l{uint32_t(indices.size()), uint32_t(whole), int32_t(vertices.size()), error, false};
        vertices.insert(vertices.end(), vs.begin(), vs.end());
        indices.insert(indices.end(), is.begin(), is.begin() + std::ptrdiff_t(whole));
        return l;
    };
    std::vector<std::vector<Range>> ranges(model.meshes.size());
    for (size_t mi = 0; mi < model.meshes.size(); ++mi)
        for (const scene::Primitive& p : model.meshes[mi].primitives) {
            Range r{append(p.vertices, p.indices, p.error), {}, p.bounds, false};
            for (const scene::PrimitiveLod& l : p.lods)
                if (l.indices.size() >= 3) {
                    r.lods.push_back(append(l.vertices, l.indices, l.error));
                    r.lods.back().moving = l.moving;
                }
            if (r.bounds.empty())  // the loader normally fills it; a hand-made model may not
                for (const scene::Vertex& v : p.vertices) r.bounds.extend(v.position);
            for (const scene::Vertex& v : p.vertices) r.colored |= v.color != glm::vec4(1.0f);
            ranges[mi].push_back(std::move(r));
        }

    // The textures as uploaded (occlusion packed with metallic-roughness where a material allows), then which
    // (image, colour space) pairs the materials read, and so which VkImages to make.
    const TextureSet ts = packTextures(model);
    imageIndex_.assign(ts.images.size(), {-1, -1});
    std::vector<std::array<bool, 2>> used(ts.images.size(), {false, false});
    for (const scene::Material& m : ts.materials) {
        const auto refs = slots(m);
        for (uint32_t s = 0; s < kMaterialTextureCount; ++s)
            if (refs[s]->valid()) used[ts.textures[size_t(refs[s]->texture)].image][slotIsSrgb(s) ? 1 : 0] = true;
    }

    const uint32_t defaultIndex = uint32_t(model.materials.size());
    records_.clear();
    for (size_t i = 0; i < ts.materials.size(); ++i) {
        const scene::Material& m = ts.materials[i];
        uint32_t mask = 0;
        const auto refs = slots(m);
        for (uint32_t s = 0; s < kMaterialTextureCount; ++s)
            if (refs[s]->valid()) mask |= 1u << s;
        records_.push_back(makeRecord(m, mask, ts.normalInAlpha[i]));
    }
    records_.push_back(makeRecord(scene::Material{}, 0, false));  // glTF default: base colour 1, metallic 1, roughness 1

    draws_.clear();
    for (uint32_t ii = 0; ii < model.instances.size(); ++ii) {
        const scene::Instance& inst = model.instances[ii];
        const scene::Mesh& mesh = model.meshes[inst.mesh];
        const glm::mat4 normal(normalMatrix(glm::mat3(inst.world)));
        const bool mirrored = inst.mirrored();
        for (uint32_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const scene::Primitive& p = mesh.primitives[pi];
            const Range& r = ranges[inst.mesh][pi];
            if (r.geometry.indexCount == 0) continue;
            DrawItem d;
            d.firstIndex = r.geometry.firstIndex;
            d.indexCount = r.geometry.indexCount;
            d.vertexOffset = r.geometry.vertexOffset;
            // Errors in world units: the object's times the largest scale of the instance.
            const glm::mat3 m3(inst.world);
            const float scale = std::max({glm::length(m3[0]), glm::length(m3[1]), glm::length(m3[2])});
            d.error = r.geometry.error * scale;
            for (DrawLod l : r.lods) {
                l.error *= scale;
                d.lods.push_back(l);
            }
            d.material = p.material < 0 ? defaultIndex : uint32_t(p.material);
            const scene::Material defaults;
            const scene::Material& m = p.material < 0 ? defaults : model.materials[size_t(p.material)];
            d.alphaMode = m.alphaMode;
            d.doubleSided = m.doubleSided;
            d.mirrored = mirrored;
            d.hasTangents = p.hasTangents;
            d.vertexColors = r.colored;
            d.world = inst.world;
            d.normalMatrix = normal;
            d.worldBounds.extend(r.bounds, inst.world);
            d.instance = ii;
            d.mesh = inst.mesh;
            d.primitive = pi;
            bounds_.extend(d.worldBounds);
            stats_.triangles += r.geometry.indexCount / 3;
            draws_.push_back(d);
        }
    }

    // --- GPU buffers. Vulkan forbids size 0: an empty scene gets minimal buffers. -----------------------------
    const VkDeviceSize vertexBytes = vertices.size() * sizeof(scene::Vertex);
    const VkDeviceSize indexBytes = indices.size() * sizeof(uint32_t);
    const VkDeviceSize uboAlign = std::max<VkDeviceSize>(ctx_.properties().limits.minUniformBufferOffsetAlignment, 1);
    materialStride_ = alignUp(sizeof(Material), uboAlign);
    const VkDeviceSize materialBytes = materialStride_ * records_.size();
    constexpr VkBufferUsageFlags kCopy = VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    vertices_ = vk::Buffer(ctx_, {std::max<VkDeviceSize>(vertexBytes, sizeof(scene::Vertex)),
                                  VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | kTexels | kCopy, vk::MemoryUsage::GpuOnly,
                                  "scene vertices"});
    indices_ = vk::Buffer(ctx_, {std::max<VkDeviceSize>(indexBytes, 16), VK_BUFFER_USAGE_INDEX_BUFFER_BIT | kTexels | kCopy,
                                 vk::MemoryUsage::GpuOnly, "scene indices"});
    // R32G32_SFLOAT and R32_UINT uniform texel buffers are mandatory formats; only the element limit can fail.
    static_assert(sizeof(scene::Vertex) == kVertexTexels * 2 * sizeof(float));
    const uint64_t maxTexels = options.maxTexelBufferElements ? options.maxTexelBufferElements
                                                              : ctx_.properties().limits.maxTexelBufferElements;
    if (vertices_.size() / 8 <= maxTexels && indices_.size() / 4 <= maxTexels) {
        vertexTexels_ = vk::BufferView(ctx_, vertices_, VK_FORMAT_R32G32_SFLOAT, "scene vertex texels");
        indexTexels_ = vk::BufferView(ctx_, indices_, VK_FORMAT_R32_UINT, "scene index texels");
    }
    materials_ = vk::Buffer(ctx_, {materialBytes,
                                   VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | kCopy,
                                   vk::MemoryUsage::GpuOnly, "scene materials"});
    stats_.vertices = vertices.size();
    stats_.bufferBytes = vertices_.size() + indices_.size() + materials_.size();

    // --- Images -----------------------------------------------------------------------------------------------
    // GPU mips need blits with linear filtering of both formats (mandatory in Vulkan for RGBA8, but checked: a
    // driver that lacks them gets CPU mips instead of wrong ones).
    constexpr VkFormatFeatureFlags kBlit = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                           VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    bool gpuMips = !options.cpuMips;
    for (VkFormat f : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_SRGB}) {
        VkFormatProperties props;
        vkGetPhysicalDeviceFormatProperties(ctx_.physicalDevice(), f, &props);
        if ((props.optimalTilingFeatures & kBlit) != kBlit) gpuMips = false;
    }
    if (!gpuMips && !options.cpuMips) PRISM_WARN("%s: no linear blits of RGBA8 textures: mip levels are made on the CPU", ctx_.deviceInfo().name.c_str());
    stats_.gpuMips = gpuMips;

    images_.clear();
    for (const char* name : {"neutral white", "neutral normal"}) {
        vk::ImageDesc desc;
        desc.format = VK_FORMAT_R8G8B8A8_UNORM;
        desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        desc.name = name;
        images_.emplace_back(ctx_, desc);
    }
    std::vector<TextureJob> jobs;
    for (uint32_t i = 0; i < ts.images.size(); ++i)
        for (int srgb = 0; srgb < 2; ++srgb) {
            if (!used[i][size_t(srgb)]) continue;
            const scene::TextureImage& im = *ts.images[i];
            const std::string name = im.name + (srgb ? " (sRGB)" : " (linear)");
            vk::ImageDesc desc;
            desc.format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
            desc.width = im.width;
            desc.height = im.height;
            desc.mipLevels = vk::fullMipCount(im.width, im.height);
            desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
            desc.name = name.c_str();
            imageIndex_[i][size_t(srgb)] = int32_t(images_.size());
            images_.emplace_back(ctx_, desc);
            jobs.push_back({i, srgb != 0, int32_t(images_.size() - 1), 0, {}});
            for (uint32_t l = 0; l < desc.mipLevels; ++l)
                stats_.textureBytes += uint64_t(std::max(1u, im.width >> l)) * std::max(1u, im.height >> l) * 4;
        }
    stats_.textures = uint32_t(jobs.size());

    // --- Samplers (deduplicated: glTF files often repeat identical samplers) ---------------------------------
    VkPhysicalDeviceFeatures features;
    vkGetPhysicalDeviceFeatures(ctx_.physicalDevice(), &features);
    // Not on a CPU device: lavapipe supports anisotropy but takes up to N trilinear taps per fetch, which doubled
    // the forward pass on DamagedHelmet (96 -> 210 ms at 1280x720); a GPU filters 8x almost for free.
    const bool anisotropy = features.samplerAnisotropy == VK_TRUE &&
                            ctx_.deviceInfo().type != VK_PHYSICAL_DEVICE_TYPE_CPU;
    std::vector<scene::Sampler> unique;
    auto samplerFor = [&](const scene::Sampler& s) {
        const auto it = std::find(unique.begin(), unique.end(), s);
        if (it != unique.end()) return samplers_[size_t(it - unique.begin())];
        unique.push_back(s);
        samplers_.push_back(createSampler(ctx_, s, anisotropy));
        return samplers_.back();
    };
    const VkSampler neutralSampler = samplerFor(scene::Sampler{});
    textureInfos_.clear();
    for (uint32_t r = 0; r < records_.size(); ++r) {
        const scene::Material* m = r < ts.materials.size() ? &ts.materials[r] : nullptr;
        for (uint32_t s = 0; s < kMaterialTextureCount; ++s) {
            const scene::TextureRef* ref = m ? slots(*m)[s] : nullptr;
            VkDescriptorImageInfo info{};
            info.imageLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
            if (ref && ref->valid()) {
                const scene::Texture& t = ts.textures[size_t(ref->texture)];
                info.sampler = samplerFor(model.samplers[t.sampler]);
                info.imageView = images_[size_t(imageIndex_[t.image][slotIsSrgb(s) ? 1 : 0])].view();
            } else {
                info.sampler = neutralSampler;
                info.imageView = images_[size_t(s == kMaterialTextureNormal ? kNeutralNormal : kNeutralWhite)].view();
            }
            textureInfos_.push_back(info);
        }
    }
    stats_.samplers = uint32_t(samplers_.size());
    stats_.materials = uint32_t(records_.size());
    stats_.draws = uint32_t(draws_.size());

    // --- Upload: one staging buffer and one submit per batch (one batch unless the textures are huge) --------
    const auto uploadStart = Clock::now();
    std::vector<uint8_t> materialBytesHost(materialBytes, 0);
    for (size_t r = 0; r < records_.size(); ++r)
        std::memcpy(materialBytesHost.data() + r * materialStride_, &records_[r], sizeof(Material));
    const uint8_t neutral[8] = {255, 255, 255, 255, 128, 128, 255, 255};

    size_t next = 0;  // first job of the next batch
    bool first = true;
    while (first || next < jobs.size()) {
        // Lay out this batch's staging buffer: buffers and neutral texels in the first batch, then whole images
        // while they fit (at least one).
        VkDeviceSize size = 0;
        auto place = [&](VkDeviceSize bytes) {
            const VkDeviceSize at = alignUp(size, 16);
            size = at + bytes;
            return at;
        };
        VkDeviceSize vertexAt = 0, indexAt = 0, materialAt = 0, neutralAt = 0;
        if (first) {
            vertexAt = place(vertexBytes);
            indexAt = place(indexBytes);
            materialAt = place(materialBytes);
            neutralAt = place(sizeof neutral);
        }
        const size_t begin = next;
        std::vector<std::vector<std::vector<uint8_t>>> cpuLevels;  // per job of the batch (CPU mips only)
        while (next < jobs.size()) {
            TextureJob& job = jobs[next];
            const scene::TextureImage& im = *ts.images[job.sceneImage];
            const bool shared = next > begin && jobs[next - 1].sceneImage == job.sceneImage;
            VkDeviceSize bytes = shared ? 0 : im.rgba8.size();
            std::vector<std::vector<uint8_t>> levels;
            if (!gpuMips) {
                levels = cpuMips(im, job.srgb, images_[size_t(job.slot)].desc().mipLevels);
                for (const auto& l : levels) bytes += alignUp(l.size(), 16);
            }
            if (next > begin && size + bytes > batchLimit) break;
            job.offset = shared ? jobs[next - 1].offset : place(im.rgba8.size());
            job.cpuLevelOffsets.clear();
            for (const auto& l : levels) job.cpuLevelOffsets.push_back(place(l.size()));
            cpuLevels.push_back(std::move(levels));
            ++next;
        }
        const size_t end = next;

        const auto stagingStart = Clock::now();
        vk::Buffer staging(ctx_, {std::max<VkDeviceSize>(size, 16), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                  vk::MemoryUsage::Upload, "scene staging"});
        auto* dst = static_cast<uint8_t*>(staging.mapped());
        if (first) {
            if (vertexBytes) std::memcpy(dst + vertexAt, vertices.data(), vertexBytes);
            if (indexBytes) std::memcpy(dst + indexAt, indices.data(), indexBytes);
            std::memcpy(dst + materialAt, materialBytesHost.data(), materialBytes);
            std::memcpy(dst + neutralAt, neutral, sizeof neutral);
        }
        for (size_t j = begin; j < end; ++j) {
            const TextureJob& job = jobs[j];
            if (!(j > begin && jobs[j - 1].sceneImage == job.sceneImage)) {
                const auto& px = ts.images[job.sceneImage]->rgba8;
                std::memcpy(dst + job.offset, px.data(), px.size());
            }
            for (size_t l = 0; l < job.cpuLevelOffsets.size(); ++l)
                std::memcpy(dst + job.cpuLevelOffsets[l], cpuLevels[j - begin][l].data(), cpuLevels[j - begin][l].size());
        }

        stats_.stagingMs += msSince(stagingStart);
        vk::GpuTimer timer(ctx_);
        ctx_.submitAndWait([&](VkCommandBuffer cmd) {
            if (timer.supported()) {
                timer.reset(cmd);
                timer.begin(cmd, "copies");
            }
            if (first) {
                const VkBufferCopy v{vertexAt, 0, vertexBytes}, i{indexAt, 0, indexBytes}, m{materialAt, 0, materialBytes};
                if (vertexBytes) vkCmdCopyBuffer(cmd, staging.handle(), vertices_.handle(), 1, &v);
                if (indexBytes) vkCmdCopyBuffer(cmd, staging.handle(), indices_.handle(), 1, &i);
                vkCmdCopyBuffer(cmd, staging.handle(), materials_.handle(), 1, &m);
                vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                  VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
            }
            // Every image of the batch in one barrier per step; level l of all images is blitted together.
            std::vector<const vk::Image*> batch;
            if (first) batch = {&images_[kNeutralWhite], &images_[kNeutralNormal]};
            for (size_t j = begin; j < end; ++j) batch.push_back(&images_[size_t(jobs[j].slot)]);
            std::vector<VkImageMemoryBarrier2> barriers;
            auto barrier = [&](const vk::Image& im, uint32_t level, uint32_t count, VkImageLayout from, VkImageLayout to,
                               VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                               VkAccessFlags2 dstAccess) {
                VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
                b.srcStageMask = srcStage;
                b.srcAccessMask = srcAccess;
                b.dstStageMask = dstStage;
                b.dstAccessMask = dstAccess;
                b.oldLayout = from;
                b.newLayout = to;
                b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
                b.image = im.handle();
                b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, level, count, 0, 1};
                barriers.push_back(b);
            };
            auto flush = [&] {
                if (barriers.empty()) return;
                VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
                dep.imageMemoryBarrierCount = uint32_t(barriers.size());
                dep.pImageMemoryBarriers = barriers.data();
                vkCmdPipelineBarrier2(cmd, &dep);
                barriers.clear();
            };
            for (const vk::Image* im : batch)
                barrier(*im, 0, im->desc().mipLevels, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT);
            flush();
            auto copy = [&](const vk::Image& im, VkDeviceSize offset, uint32_t level) {
                VkBufferImageCopy r{};
                r.bufferOffset = offset;
                r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, level, 0, 1};
                r.imageExtent = {im.width(level), im.height(level), 1};
                vkCmdCopyBufferToImage(cmd, staging.handle(), im.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &r);
            };
            if (first) {
                copy(images_[kNeutralWhite], neutralAt, 0);
                copy(images_[kNeutralNormal], neutralAt + 4, 0);
            }
            uint32_t maxLevels = 1;
            for (size_t j = begin; j < end; ++j) {
                const vk::Image& im = images_[size_t(jobs[j].slot)];
                copy(im, jobs[j].offset, 0);
                for (size_t l = 0; l < jobs[j].cpuLevelOffsets.size(); ++l)
                    copy(im, jobs[j].cpuLevelOffsets[l], uint32_t(l + 1));
                maxLevels = std::max(maxLevels, im.desc().mipLevels);
            }
            if (timer.supported()) {
                timer.end(cmd);
                timer.begin(cmd, "mips");
            }
            if (gpuMips) {
                // Level l-1 of each image: TRANSFER_DST -> TRANSFER_SRC, then blit it into level l. A blit between
                // sRGB images decodes, filters in linear light and encodes, which is right for colour. For even
                // sides the linear filter at the destination texel centre is exactly the 2x2 box.
                for (uint32_t l = 1; l < maxLevels; ++l) {
                    for (size_t j = begin; j < end; ++j) {
                        const vk::Image& im = images_[size_t(jobs[j].slot)];
                        if (l < im.desc().mipLevels)
                            barrier(im, l - 1, 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                    VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT,
                                    VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                                    VK_ACCESS_2_TRANSFER_READ_BIT);
                    }
                    flush();
                    for (size_t j = begin; j < end; ++j) {
                        const vk::Image& im = images_[size_t(jobs[j].slot)];
                        if (l >= im.desc().mipLevels) continue;
                        VkImageBlit blit{};
                        blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l - 1, 0, 1};
                        blit.srcOffsets[1] = {int32_t(im.width(l - 1)), int32_t(im.height(l - 1)), 1};
                        blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1};
                        blit.dstOffsets[1] = {int32_t(im.width(l)), int32_t(im.height(l)), 1};
                        vkCmdBlitImage(cmd, im.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, im.handle(),
                                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
                    }
                }
            }
            // Final: every level to SHADER_READ_ONLY (levels before the last are TRANSFER_SRC after GPU mips).
            constexpr VkPipelineStageFlags2 kShaders =
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT |
                VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT;
            constexpr VkPipelineStageFlags2 kTransfer = VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT;
            for (const vk::Image* im : batch) {
                const uint32_t n = im->desc().mipLevels;
                if (gpuMips && n > 1)
                    barrier(*im, 0, n - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, kTransfer, VK_ACCESS_2_TRANSFER_READ_BIT,
                            kShaders, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
                const uint32_t base = gpuMips ? n - 1 : 0;
                barrier(*im, base, n - base, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT, kShaders,
                        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
            }
            flush();
            if (timer.supported()) timer.end(cmd);
        });
        if (timer.supported()) {
            const auto times = timer.results();
            stats_.gpuCopyMs += times.at(0).ms;
            stats_.gpuMipMs += times.at(1).ms;
        }
        first = false;
        ++stats_.submits;
    }
    stats_.uploadMs = msSince(uploadStart);
    return {};
}

}  // namespace prism::gpu
