// GPU resources as move-only RAII objects: each holds its Context and frees itself. Buffers and images take
// their memory from the context's MemoryAllocator. Layout tracking is the caller's (see commands.h barriers).
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vk/memory.h"

namespace prism::vk {

class Context;

// Bytes per texel of an uncompressed format (0 for formats Prism does not handle).
uint32_t formatTexelSize(VkFormat format);
bool isDepthFormat(VkFormat format);

struct BufferDesc {
    VkDeviceSize size = 0;
    VkBufferUsageFlags usage = 0;
    MemoryUsage memory = MemoryUsage::GpuOnly;
    const char* name = nullptr;
};

class Buffer {
public:
    Buffer() = default;
    Buffer(Context& ctx, const BufferDesc& desc);
    ~Buffer() { reset(); }
    Buffer(Buffer&& o) noexcept { *this = std::move(o); }
    Buffer& operator=(Buffer&& o) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    void* mapped() const { return allocation_.mapped; }  // null unless Upload/Readback memory
    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }
    void reset();

private:
    Context* ctx_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    Allocation allocation_;
    VkDeviceSize size_ = 0;
};

// A typed view of a buffer (a uniform texel buffer: samplerBuffer in GLSL). On lavapipe a texel fetch with
// per-lane indices gathers whole texels, where a storage-buffer load with per-lane offsets loads lane by lane.
class BufferView {
public:
    BufferView() = default;
    // The whole buffer as `format` texels (its usage must include UNIFORM_TEXEL_BUFFER).
    BufferView(Context& ctx, const Buffer& buffer, VkFormat format, const char* name);
    ~BufferView() { reset(); }
    BufferView(BufferView&& o) noexcept { *this = std::move(o); }
    BufferView& operator=(BufferView&& o) noexcept;
    BufferView(const BufferView&) = delete;
    BufferView& operator=(const BufferView&) = delete;

    VkBufferView handle() const { return view_; }
    explicit operator bool() const { return view_ != VK_NULL_HANDLE; }
    void reset();

private:
    Context* ctx_ = nullptr;
    VkBufferView view_ = VK_NULL_HANDLE;
};

struct ImageDesc {
    VkFormat format = VK_FORMAT_UNDEFINED;
    uint32_t width = 1, height = 1;
    uint32_t mipLevels = 1;
    uint32_t layers = 1;  // array layers; a cube has 6 (or 6 x N for a cube array)
    bool cube = false;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    VkImageUsageFlags usage = 0;
    const char* name = nullptr;
    bool array = false;  // view as a 2D array even with one layer (sampler2DArray* bindings)
};

// Number of mip levels of a full chain down to 1x1.
uint32_t fullMipCount(uint32_t width, uint32_t height);

class Image {
public:
    Image() = default;
    Image(Context& ctx, const ImageDesc& desc);
    ~Image() { reset(); }
    Image(Image&& o) noexcept { *this = std::move(o); }
    Image& operator=(Image&& o) noexcept;
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;

    VkImage handle() const { return image_; }
    // View of every level and layer: 2D, 2D array, cube or cube array as the desc says.
    VkImageView view() const { return view_; }
    // View of one mip level, all layers, as 2D or 2D array (for storage writes into one mip of a cube).
    VkImageView levelView(uint32_t level) const { return levelViews_.at(level); }
    const ImageDesc& desc() const { return desc_; }
    uint32_t width(uint32_t level = 0) const { return std::max(1u, desc_.width >> level); }
    uint32_t height(uint32_t level = 0) const { return std::max(1u, desc_.height >> level); }
    VkImageAspectFlags aspect() const;
    VkImageSubresourceRange allRange() const;
    explicit operator bool() const { return image_ != VK_NULL_HANDLE; }
    void reset();

private:
    Context* ctx_ = nullptr;
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    std::vector<VkImageView> levelViews_;
    Allocation allocation_;
    ImageDesc desc_;
};

struct SamplerDesc {
    VkFilter filter = VK_FILTER_LINEAR;
    VkSamplerMipmapMode mipmap = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    VkSamplerAddressMode addressU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VkSamplerAddressMode addressV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VkSamplerAddressMode addressW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    float maxAnisotropy = 1.0f;  // > 1 enables anisotropy when the device supports it
    float maxLod = VK_LOD_CLAMP_NONE;
    const char* name = nullptr;
    bool compare = false;  // depth comparison (shadow maps: sampler2DShadow)
    VkCompareOp compareOp = VK_COMPARE_OP_GREATER_OR_EQUAL;
    VkBorderColor border = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;  // for CLAMP_TO_BORDER
};

class Sampler {
public:
    Sampler() = default;
    Sampler(Context& ctx, const SamplerDesc& desc);
    ~Sampler() { reset(); }
    Sampler(Sampler&& o) noexcept { *this = std::move(o); }
    Sampler& operator=(Sampler&& o) noexcept;
    Sampler(const Sampler&) = delete;
    Sampler& operator=(const Sampler&) = delete;
    VkSampler handle() const { return sampler_; }
    void reset();

private:
    Context* ctx_ = nullptr;
    VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace prism::vk
