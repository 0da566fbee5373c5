#include "vk/resources.h"

#include <algorithm>
#include <bit>
#include <utility>

#include "vk/check.h"
#include "vk/context.h"

namespace prism::vk {

uint32_t formatTexelSize(VkFormat f) {
    switch (f) {
        case VK_FORMAT_R8_UNORM: case VK_FORMAT_R8_UINT: return 1;
        case VK_FORMAT_R8G8_UNORM: case VK_FORMAT_R16_SFLOAT: case VK_FORMAT_R16_UNORM: case VK_FORMAT_R16_UINT:
        case VK_FORMAT_D16_UNORM: return 2;
        case VK_FORMAT_R8G8B8A8_UNORM: case VK_FORMAT_R8G8B8A8_SRGB: case VK_FORMAT_B8G8R8A8_UNORM:
        case VK_FORMAT_B8G8R8A8_SRGB: case VK_FORMAT_R8G8B8A8_UINT: case VK_FORMAT_R16G16_SFLOAT:
        case VK_FORMAT_R32_SFLOAT: case VK_FORMAT_R32_UINT: case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_E5B9G9R9_UFLOAT_PACK32: case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32: case VK_FORMAT_X8_D24_UNORM_PACK32: return 4;
        case VK_FORMAT_R16G16B16A16_SFLOAT: case VK_FORMAT_R16G16B16A16_UNORM: case VK_FORMAT_R32G32_SFLOAT: return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT: case VK_FORMAT_R32G32B32A32_UINT: return 16;
        default: return 0;
    }
}

bool isDepthFormat(VkFormat f) {
    return f == VK_FORMAT_D32_SFLOAT || f == VK_FORMAT_D16_UNORM || f == VK_FORMAT_X8_D24_UNORM_PACK32 ||
           f == VK_FORMAT_D24_UNORM_S8_UINT || f == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

uint32_t fullMipCount(uint32_t width, uint32_t height) {
    return uint32_t(std::bit_width(std::max(width, height)));
}

// --- Buffer ---------------------------------------------------------------------------------------------------

Buffer::Buffer(Context& ctx, const BufferDesc& desc) : ctx_(&ctx), size_(desc.size) {
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = desc.size;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ctx.memory().checkFits(desc.size, desc.name);
    VK_CHECK_MEMORY(vkCreateBuffer(ctx.device(), &info, nullptr, &buffer_), desc.name, desc.size);
    try {
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
        allocation_ = ctx.memory().allocate(req, desc.memory, ResourceKind::Linear);
        VK_CHECK_MEMORY(vkBindBufferMemory(ctx.device(), buffer_, allocation_.memory, allocation_.offset), desc.name,
                        req.size);
    } catch (const OutOfMemory&) {
        reset();  // a constructor that throws runs no destructor
        throwOutOfMemory(VK_ERROR_OUT_OF_DEVICE_MEMORY, desc.name, desc.size);
    }
    ctx.setName(buffer_, VK_OBJECT_TYPE_BUFFER, desc.name);
}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        reset();
        ctx_ = std::exchange(o.ctx_, nullptr);
        buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
        allocation_ = std::exchange(o.allocation_, Allocation{});
        size_ = std::exchange(o.size_, 0);
    }
    return *this;
}

void Buffer::reset() {
    if (buffer_) {
        vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
        ctx_->memory().free(allocation_);
        buffer_ = VK_NULL_HANDLE;
    }
}

// --- Image ----------------------------------------------------------------------------------------------------

VkImageAspectFlags Image::aspect() const {
    return isDepthFormat(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

VkImageSubresourceRange Image::allRange() const {
    return {aspect(), 0, desc_.mipLevels, 0, desc_.layers};
}

Image::Image(Context& ctx, const ImageDesc& desc) : ctx_(&ctx), desc_(desc) {
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.flags = desc.cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = desc.mipLevels;
    info.arrayLayers = desc.layers;
    info.samples = desc.samples;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    // What the image holds, for the limits and the messages: every level's texels x layers x samples.
    uint64_t bytes = 0;
    for (uint32_t l = 0; l < desc.mipLevels; ++l)
        bytes += uint64_t(std::max(1u, desc.width >> l)) * std::max(1u, desc.height >> l);
    bytes *= uint64_t(desc.layers) * uint64_t(desc.samples) * formatTexelSize(desc.format);
    // Past the device's limits for the format (maxResourceSize, extents) or its largest allocation (lavapipe's
    // heap is 2 GiB), asking Vulkan would be a validation error: out of memory, said before.
    VkImageFormatProperties limits{};
    if (vkGetPhysicalDeviceImageFormatProperties(ctx.physicalDevice(), info.format, info.imageType, info.tiling,
                                                 info.usage, info.flags, &limits) == VK_SUCCESS &&
        (bytes > limits.maxResourceSize || desc.width > limits.maxExtent.width ||
         desc.height > limits.maxExtent.height || desc.layers > limits.maxArrayLayers))
        throwOutOfMemory(VK_ERROR_OUT_OF_DEVICE_MEMORY, desc.name, bytes);
    ctx.memory().checkFits(bytes, desc.name);
    VK_CHECK_MEMORY(vkCreateImage(ctx.device(), &info, nullptr, &image_), desc.name, bytes);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device(), image_, &req);
    try {
        // Render targets are re-created on resize: give them their own memory.
        const bool attachment =
            desc.usage & (VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
        allocation_ = ctx.memory().allocate(req, MemoryUsage::GpuOnly, ResourceKind::Optimal, attachment);
        VK_CHECK_MEMORY(vkBindImageMemory(ctx.device(), image_, allocation_.memory, allocation_.offset), desc.name,
                        req.size);
    } catch (const OutOfMemory&) {
        reset();  // a constructor that throws runs no destructor
        throwOutOfMemory(VK_ERROR_OUT_OF_DEVICE_MEMORY, desc.name, req.size);
    }
    ctx.setName(image_, VK_OBJECT_TYPE_IMAGE, desc.name);

    auto makeView = [&](VkImageViewType type, uint32_t baseLevel, uint32_t levels) {
        VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        v.image = image_;
        v.viewType = type;
        v.format = desc.format;
        v.subresourceRange = {aspect(), baseLevel, levels, 0, desc.layers};
        VkImageView view;
        VK_CHECK(vkCreateImageView(ctx.device(), &v, nullptr, &view));
        return view;
    };
    VkImageViewType full = VK_IMAGE_VIEW_TYPE_2D;
    if (desc.cube) full = desc.layers > 6 ? VK_IMAGE_VIEW_TYPE_CUBE_ARRAY : VK_IMAGE_VIEW_TYPE_CUBE;
    else if (desc.layers > 1 || desc.array) full = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    view_ = makeView(full, 0, desc.mipLevels);
    const VkImageViewType perLevel =
        desc.layers > 1 || desc.array ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
    if (desc.mipLevels > 1 || desc.cube)
        for (uint32_t l = 0; l < desc.mipLevels; ++l) levelViews_.push_back(makeView(perLevel, l, 1));
    else
        levelViews_.push_back(view_);
}

Image& Image::operator=(Image&& o) noexcept {
    if (this != &o) {
        reset();
        ctx_ = std::exchange(o.ctx_, nullptr);
        image_ = std::exchange(o.image_, VK_NULL_HANDLE);
        view_ = std::exchange(o.view_, VK_NULL_HANDLE);
        levelViews_ = std::move(o.levelViews_);
        o.levelViews_.clear();
        allocation_ = std::exchange(o.allocation_, Allocation{});
        desc_ = o.desc_;
    }
    return *this;
}

void Image::reset() {
    if (!image_) return;
    for (VkImageView v : levelViews_)
        if (v != view_) vkDestroyImageView(ctx_->device(), v, nullptr);
    levelViews_.clear();
    vkDestroyImageView(ctx_->device(), view_, nullptr);
    vkDestroyImage(ctx_->device(), image_, nullptr);
    ctx_->memory().free(allocation_);
    image_ = VK_NULL_HANDLE;
    view_ = VK_NULL_HANDLE;
}

// --- BufferView -----------------------------------------------------------------------------------------------

BufferView::BufferView(Context& ctx, const Buffer& buffer, VkFormat format, const char* name) : ctx_(&ctx) {
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer.handle();
    info.format = format;
    info.offset = 0;
    info.range = VK_WHOLE_SIZE;
    VK_CHECK(vkCreateBufferView(ctx.device(), &info, nullptr, &view_));
    if (name) ctx.setName(view_, VK_OBJECT_TYPE_BUFFER_VIEW, name);
}

BufferView& BufferView::operator=(BufferView&& o) noexcept {
    if (this != &o) {
        reset();
        ctx_ = std::exchange(o.ctx_, nullptr);
        view_ = std::exchange(o.view_, VK_NULL_HANDLE);
    }
    return *this;
}

void BufferView::reset() {
    if (view_) vkDestroyBufferView(ctx_->device(), view_, nullptr);
    view_ = VK_NULL_HANDLE;
}

// --- Sampler --------------------------------------------------------------------------------------------------

Sampler::Sampler(Context& ctx, const SamplerDesc& desc) : ctx_(&ctx) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = desc.filter;
    info.mipmapMode = desc.mipmap;
    info.addressModeU = desc.addressU;
    info.addressModeV = desc.addressV;
    info.addressModeW = desc.addressW;
    VkPhysicalDeviceFeatures features;
    vkGetPhysicalDeviceFeatures(ctx.physicalDevice(), &features);
    info.anisotropyEnable = desc.maxAnisotropy > 1.0f && features.samplerAnisotropy;
    info.maxAnisotropy = std::min(desc.maxAnisotropy, ctx.properties().limits.maxSamplerAnisotropy);
    info.minLod = 0.0f;
    info.maxLod = desc.maxLod;
    info.compareEnable = desc.compare;
    info.compareOp = desc.compareOp;
    info.borderColor = desc.border;
    VK_CHECK(vkCreateSampler(ctx.device(), &info, nullptr, &sampler_));
    ctx.setName(sampler_, VK_OBJECT_TYPE_SAMPLER, desc.name);
}

Sampler& Sampler::operator=(Sampler&& o) noexcept {
    if (this != &o) {
        reset();
        ctx_ = std::exchange(o.ctx_, nullptr);
        sampler_ = std::exchange(o.sampler_, VK_NULL_HANDLE);
    }
    return *this;
}

void Sampler::reset() {
    if (sampler_) vkDestroySampler(ctx_->device(), sampler_, nullptr);
    sampler_ = VK_NULL_HANDLE;
}

}  // namespace prism::vk
