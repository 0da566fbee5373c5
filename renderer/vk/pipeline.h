// Pipelines whose layouts come from SPIR-V reflection (renderer/shader): bindings are never written twice.
// Set 0 of every pipeline is a push-descriptor set (VK_KHR_push_descriptor): passes bind resources with
// Descriptors below, without pools. Graphics pipelines use dynamic rendering (no render passes) and take
// viewport and scissor as dynamic state. Move-only RAII like the other vk objects.
#pragma once
#include <vulkan/vulkan.h>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.h"
#include "shader/reflect.h"

namespace prism::vk {

class Context;
class Buffer;

// What a pipeline's caller binds: the descriptors it writes (set 0, with Descriptors) and the bytes of push
// constants it pushes. A pipeline created with one is checked against it before any Vulkan object exists:
// every binding a shader declares must be one of these, of its type and count, and each stage's push-constant
// block must lie within the bytes pushed (and the device's maxPushConstantsSize). Its layout is these bindings
// and [0, pushConstantSize): a shader that no longer uses a binding still gets the caller's writes. Shaders
// from a hot-reload folder are checked this way, so that an edit the renderer cannot feed is an error.
struct PipelineBinds {
    struct Binding {
        uint32_t binding = 0;
        VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
        uint32_t count = 1;
    };
    std::vector<Binding> bindings;  // set 0
    uint32_t pushConstantSize = 0;
};

class Pipeline {
public:
    Pipeline() = default;
    ~Pipeline() { reset(); }
    Pipeline(Pipeline&& o) noexcept { *this = std::move(o); }
    Pipeline& operator=(Pipeline&& o) noexcept;
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    VkPipeline handle() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    VkPipelineBindPoint bindPoint() const { return bindPoint_; }
    const shader::Reflection& reflection() const { return reflection_; }
    const std::vector<VkDescriptorSetLayout>& setLayouts() const { return setLayouts_; }
    explicit operator bool() const { return pipeline_ != VK_NULL_HANDLE; }
    Context* ctx() const { return ctx_; }

    void bind(VkCommandBuffer cmd) const;
    // Pushes `size` bytes at the reflected push-constant offset; the size must match the shader's block.
    void pushConstants(VkCommandBuffer cmd, const void* data, uint32_t size) const;
    template <class T>
    void pushConstants(VkCommandBuffer cmd, const T& value) const { pushConstants(cmd, &value, sizeof(T)); }
    void reset();

private:
    friend struct PipelineBuilder;
    friend class Descriptors;
    Context* ctx_ = nullptr;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    std::vector<VkDescriptorSetLayout> setLayouts_;
    VkPipelineBindPoint bindPoint_ = VK_PIPELINE_BIND_POINT_COMPUTE;
    shader::Reflection reflection_;  // with PipelineBinds: its bindings and push-constant range are the layout's
    bool checkedBinds_ = false;      // made with PipelineBinds: each push must write all of set 0
};

// A compute pipeline from one SPIR-V module (entry point "main"). Specialization constants (`constants` here,
// GraphicsPipelineDesc::fragmentConstants): constant_id i takes constants[i], 32 bits each; none given, the
// shader's defaults.
struct ComputePipelineDesc {
    std::span<const uint32_t> spirv;
    const char* name = nullptr;  // the pipeline's debug name
    std::string file;            // names the shader in errors (its source file); default: name
    std::vector<uint32_t> constants;
    std::optional<PipelineBinds> binds;  // what the caller binds; none: the layout is the shader's
};
Result<Pipeline> createComputePipeline(Context& ctx, const ComputePipelineDesc& desc);
Result<Pipeline> createComputePipeline(Context& ctx, std::span<const uint32_t> spirv, const char* name,
                                       std::span<const uint32_t> constants = {});

enum class BlendMode { None, PremultipliedAlpha, Alpha, Additive };

struct GraphicsPipelineDesc {
    std::span<const uint32_t> vertex, fragment;
    const char* name = nullptr;
    std::string vertexFile, fragmentFile;  // name the shaders in errors (their source files); default NAME.vert/.frag
    std::optional<PipelineBinds> binds;    // what the caller binds; none: the layout is the shaders'
    std::vector<VkFormat> colorFormats;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPolygonMode polygonMode = VK_POLYGON_MODE_FILL;
    VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
    VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    bool depthTest = false, depthWrite = false;
    VkCompareOp depthCompare = VK_COMPARE_OP_GREATER_OR_EQUAL;  // reversed-Z
    bool depthBias = false;  // depth bias as dynamic state (shadow maps)
    bool dynamicCulling = false;  // cull mode and front face as dynamic state (per-draw double-sided / mirrored)
    BlendMode blend = BlendMode::None;
    bool alphaToCoverage = false;
    // Vertex buffers: bindings and attributes. Every vertex input the shader declares must have an attribute.
    std::vector<VkVertexInputBindingDescription> vertexBindings;
    std::vector<VkVertexInputAttributeDescription> vertexAttributes;
    std::vector<uint32_t> fragmentConstants;  // the fragment stage's specialization constants
};

Result<Pipeline> createGraphicsPipeline(Context& ctx, const GraphicsPipelineDesc& desc);

// Everything the two create functions can reject, without creating anything: a renderer that makes
// specialised variants on first use checks its shaders once, when it loads them. A shader's content (its
// layout, push constants, stage interface) is never a Vulkan error or an abort, always one of these errors.
Status checkComputePipeline(const Context& ctx, const ComputePipelineDesc& desc);
Status checkGraphicsPipeline(const Context& ctx, const GraphicsPipelineDesc& desc);

// Builds and pushes the descriptors of one set. Types come from the pipeline's reflection, so a call names only
// the binding and the resource; a binding the layout does not have is a programming error (aborts), and so is,
// for a pipeline made with PipelineBinds, a push that leaves one of its bindings unwritten.
class Descriptors {
public:
    explicit Descriptors(const Pipeline& pipeline, uint32_t set = 0);
    Descriptors& buffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset = 0,
                        VkDeviceSize range = VK_WHOLE_SIZE);
    Descriptors& image(uint32_t binding, VkImageView view, VkImageLayout layout, VkSampler sampler = VK_NULL_HANDLE);
    Descriptors& images(uint32_t binding, std::span<const VkDescriptorImageInfo> infos);
    Descriptors& texelBuffer(uint32_t binding, VkBufferView view);
    void push(VkCommandBuffer cmd) const;

private:
    const shader::Binding& lookup(uint32_t binding) const;
    // A write of `count` descriptors at the binding, typed as the reflection says; the caller points it at data.
    VkWriteDescriptorSet& write(uint32_t binding, uint32_t count);
    const Pipeline& pipeline_;
    uint32_t set_;
    std::vector<VkWriteDescriptorSet> writes_;
    std::vector<std::unique_ptr<VkDescriptorBufferInfo>> bufferInfos_;
    std::vector<std::vector<VkDescriptorImageInfo>> imageInfos_;
    std::vector<std::unique_ptr<VkBufferView>> texelViews_;
};

}  // namespace prism::vk
