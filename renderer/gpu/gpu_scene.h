// The GPU side of a scene::Model: one vertex buffer and one index buffer for every primitive, the material table
// (shaders/shared/material.h) as a uniform buffer, one sampled image per scene image and colour space with its
// full mip chain generated on the GPU, deduplicated samplers, and a flat list of draws (instance x primitive)
// with their world matrices. Everything is uploaded once, through one staging buffer and one submit.
// The render passes (renderer/passes) bind what this hands out; this module records no draws.
#pragma once
#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"
#include "scene/model.h"
#include "shared/material.h"
#include "vk/resources.h"

namespace prism::vk {
class Context;
}

namespace prism::gpu {

// A level of detail of a draw (scene::PrimitiveLod): its range in the scene's buffers and its error.
struct DrawLod {
    uint32_t firstIndex = 0, indexCount = 0;
    int32_t vertexOffset = 0;
    float error = 0;      // world units
    bool moving = false;  // only a moving view's frames draw it (scene::PrimitiveLod::moving)
};

struct DrawItem {
    uint32_t firstIndex = 0, indexCount = 0;  // the geometry drawn (passes/lod.h may swap in a coarser level)
    int32_t vertexOffset = 0;
    float error = 0;             // of that geometry, world units (with lods only)
    std::vector<DrawLod> lods;   // coarser levels, each coarser than the one before; most draws have none
    uint32_t material = 0;  // index of the material's record in the material buffer (the default one too)
    scene::AlphaMode alphaMode = scene::AlphaMode::Opaque;  // from the material
    bool doubleSided = false;
    bool mirrored = false;  // determinant(world) < 0: the front face is flipped
    bool hasTangents = false;   // the primitive's (scene::Primitive::hasTangents)
    bool vertexColors = false;  // some vertex colour is not white (COLOR_0 matters)
    glm::mat4 world{1};
    glm::mat4 normalMatrix{1};  // inverse transpose of world's upper 3x3, in a mat4
    scene::Bounds worldBounds;
    uint32_t instance = 0, mesh = 0, primitive = 0;  // where it came from (messages, picking)
};

struct GpuSceneOptions {
    // Staging bytes per submit (at least one image each): config::kUploadBatchBytes; tests make it tiny.
    uint64_t uploadBatchBytes = 0;  // 0 = config::kUploadBatchBytes
    bool cpuMips = false;  // make mips on the CPU as if the device could not blit-filter RGBA8 (tests the fallback)
    // Texel-buffer elements allowed, as if the device's maxTexelBufferElements were this (tests the fallback).
    uint64_t maxTexelBufferElements = 0;  // 0 = the device's
};

class GpuScene {
public:
    static Result<std::unique_ptr<GpuScene>> create(vk::Context& ctx, const scene::Model& model,
                                                    const GpuSceneOptions& options = {});
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    const vk::Buffer& vertexBuffer() const { return vertices_; }   // scene::Vertex (72 bytes), all primitives
    const vk::Buffer& indexBuffer() const { return indices_; }     // uint32, relative to each draw's vertexOffset
    // The same buffers as texel buffers for the visibility path's shade pass: the vertices as R32G32_SFLOAT
    // texels (kVertexTexels per vertex, shared/frame.h), the indices as R32_UINT. Null views when the scene has
    // more texels than the device's maxTexelBufferElements (the renderer then takes the forward path).
    VkBufferView vertexTexels() const { return vertexTexels_.handle(); }
    VkBufferView indexTexels() const { return indexTexels_.handle(); }
    bool hasTexelViews() const { return bool(vertexTexels_) && bool(indexTexels_); }
    const vk::Buffer& materialBuffer() const { return materials_; }  // gpu::Material at materialStride()
    VkDeviceSize materialStride() const { return materialStride_; }  // sizeof(Material) rounded to the UBO alignment
    uint32_t materialCount() const { return uint32_t(records_.size()); }  // model materials + the default one
    uint32_t defaultMaterial() const { return materialCount() - 1; }    // glTF's default material (the last)
    const std::vector<Material>& materialRecords() const { return records_; }  // CPU copy of the buffer's records

    // kMaterialTextureCount descriptor infos (sampler, view, SHADER_READ_ONLY_OPTIMAL) for the material's slots in
    // kMaterialTexture* order; a slot without a texture gets a neutral 1x1 (white; normal: (0.5, 0.5, 1)).
    std::span<const VkDescriptorImageInfo> materialTextures(uint32_t material) const;

    const std::vector<DrawItem>& draws() const { return draws_; }
    scene::Bounds bounds() const { return bounds_; }
    // Unique in the process (never reused, unlike an address): lets the renderer know that what it cached from a
    // scene (the shadow maps) still belongs to it.
    uint64_t id() const { return id_; }

    // The uploaded image of scene image `image` in one colour space (R8G8B8A8_SRGB or _UNORM), or null when no
    // material slot reads it that way (indices past the model's images: the packed ones of texture_packing.h).
    // For tests and debug views.
    const vk::Image* textureImage(uint32_t image, bool srgb) const;
    // The neutral 1x1 textures of empty slots: white (1,1,1,1), or the flat normal (128,128,255,255).
    const vk::Image& neutralImage(bool normal) const { return images_[normal ? 1 : 0]; }
    uint32_t samplerCount() const { return uint32_t(samplers_.size()); }  // distinct VkSamplers (neutral one incl.)

    // Vertex input for scene::Vertex: binding 0, locations 0 position (vec3), 1 normal (vec3), 2 tangent (vec4),
    // 3 uv0, 4 uv1, 5 color (vec4).
    static std::vector<VkVertexInputBindingDescription> vertexBindings();
    static std::vector<VkVertexInputAttributeDescription> vertexAttributes();

    struct Stats {
        uint64_t triangles = 0, vertices = 0;  // triangles over draws; vertices uploaded
        uint64_t textureBytes = 0;             // GPU bytes of the texture images with their mips
        uint64_t bufferBytes = 0;              // vertex + index + material buffers
        uint32_t textures = 0;                 // VkImages made from scene images (one per colour space used)
        uint32_t materials = 0, draws = 0;
        uint32_t samplers = 0;
        uint32_t submits = 0;                  // upload batches
        bool gpuMips = true;                   // false: the device cannot blit-filter RGBA8; mips made on the CPU
        double uploadMs = 0;  // staging fill + copies + mip generation, until the GPU finished
        double stagingMs = 0;            // of which: CPU writes into the staging buffer
        double gpuCopyMs = 0, gpuMipMs = 0;  // of which: GPU time of the copies and of the mip blits (timestamps)
        double totalMs = 0;   // all of create()
    };
    const Stats& stats() const { return stats_; }

private:
    explicit GpuScene(vk::Context& ctx) : ctx_(ctx) {}
    Status build(const scene::Model& model, const GpuSceneOptions& options);

    vk::Context& ctx_;
    uint64_t id_ = 0;
    vk::Buffer vertices_, indices_, materials_;
    vk::BufferView vertexTexels_, indexTexels_;
    VkDeviceSize materialStride_ = 0;
    std::vector<Material> records_;
    std::vector<vk::Image> images_;                  // neutral white, neutral normal, then the scene's
    std::vector<std::array<int32_t, 2>> imageIndex_;  // per scene image: index into images_ (linear, sRGB), -1 none
    std::vector<VkSampler> samplers_;                // owned (vk::Sampler has one filter for min and mag)
    std::vector<VkDescriptorImageInfo> textureInfos_;  // kMaterialTextureCount per material record
    std::vector<DrawItem> draws_;
    scene::Bounds bounds_;
    Stats stats_;
};

}  // namespace prism::gpu
