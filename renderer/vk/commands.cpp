#include "vk/commands.h"

#include <cstring>

#include "vk/check.h"
#include "vk/context.h"

namespace prism::vk {

void imageBarrier(VkCommandBuffer cmd, const Image& image, const VkImageSubresourceRange& range, const ImageBarrier& b) {
    imageBarrier(cmd, image.handle(), range, b);
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range, const ImageBarrier& b) {
    VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    barrier.srcStageMask = b.srcStage;
    barrier.srcAccessMask = b.srcAccess;
    barrier.dstStageMask = b.dstStage;
    barrier.dstAccessMask = b.dstAccess;
    barrier.oldLayout = b.oldLayout;
    barrier.newLayout = b.newLayout;
    barrier.srcQueueFamilyIndex = barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = image;
    barrier.subresourceRange = range;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
}

void imageBarrier(VkCommandBuffer cmd, const Image& image, const ImageBarrier& b) {
    imageBarrier(cmd, image, image.allRange(), b);
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
    VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    barrier.srcStageMask = srcStage;
    barrier.srcAccessMask = srcAccess;
    barrier.dstStageMask = dstStage;
    barrier.dstAccessMask = dstAccess;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
}

namespace {

Buffer stagingBuffer(Context& ctx, VkDeviceSize size, bool upload) {
    return Buffer(ctx, {size, upload ? VK_BUFFER_USAGE_TRANSFER_SRC_BIT : VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        upload ? MemoryUsage::Upload : MemoryUsage::Readback, upload ? "staging upload" : "staging readback"});
}

VkAccessFlags2 accessFor(VkImageLayout layout) {
    switch (layout) {
        case VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL: return VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
        case VK_IMAGE_LAYOUT_GENERAL: return VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
        case VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL: return VK_ACCESS_2_TRANSFER_READ_BIT;
        case VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL: return VK_ACCESS_2_TRANSFER_WRITE_BIT;
        case VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL:
            return VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
        case VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL:
            return VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
        default: return VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
    }
}

}  // namespace

VkDeviceSize imageLevelBytes(const Image& image, uint32_t level) {
    return VkDeviceSize(image.width(level)) * image.height(level) * image.desc().layers *
           formatTexelSize(image.desc().format);
}

void recordImageUpload(VkCommandBuffer cmd, const Buffer& src, VkDeviceSize srcOffset, const Image& image,
                       uint32_t levels, VkImageLayout finalLayout, VkPipelineStageFlags2 dstStage) {
    std::vector<VkBufferImageCopy> regions;
    for (uint32_t l = 0; l < levels; ++l) {
        VkBufferImageCopy r{};
        r.bufferOffset = srcOffset;
        r.imageSubresource = {image.aspect(), l, 0, image.desc().layers};
        r.imageExtent = {image.width(l), image.height(l), 1};
        regions.push_back(r);
        srcOffset += imageLevelBytes(image, l);
    }
    imageBarrier(cmd, image, {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                              VK_PIPELINE_STAGE_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                              VK_ACCESS_2_TRANSFER_WRITE_BIT});
    if (!regions.empty())
        vkCmdCopyBufferToImage(cmd, src.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               uint32_t(regions.size()), regions.data());
    imageBarrier(cmd, image, {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, finalLayout, VK_PIPELINE_STAGE_2_COPY_BIT,
                              dstStage, VK_ACCESS_2_TRANSFER_WRITE_BIT, accessFor(finalLayout)});
}

void recordImageReadback(VkCommandBuffer cmd, const Image& image, uint32_t level, VkImageLayout layout,
                         const Buffer& dst, VkDeviceSize dstOffset) {
    VkBufferImageCopy r{};
    r.bufferOffset = dstOffset;
    r.imageSubresource = {image.aspect(), level, 0, image.desc().layers};
    r.imageExtent = {image.width(level), image.height(level), 1};
    vkCmdCopyImageToBuffer(cmd, image.handle(), layout, dst.handle(), 1, &r);
}

void uploadBuffer(Context& ctx, const Buffer& dst, std::span<const uint8_t> bytes, VkDeviceSize dstOffset) {
    if (bytes.empty()) return;
    if (dst.mapped()) {  // host-visible: no staging needed
        std::memcpy(static_cast<uint8_t*>(dst.mapped()) + dstOffset, bytes.data(), bytes.size());
        return;
    }
    Buffer staging = stagingBuffer(ctx, bytes.size(), true);
    std::memcpy(staging.mapped(), bytes.data(), bytes.size());
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        VkBufferCopy region{0, dstOffset, bytes.size()};
        vkCmdCopyBuffer(cmd, staging.handle(), dst.handle(), 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
    });
}

std::vector<uint8_t> readbackBuffer(Context& ctx, const Buffer& src) {
    std::vector<uint8_t> out(src.size());
    if (src.mapped()) {
        std::memcpy(out.data(), src.mapped(), out.size());
        return out;
    }
    Buffer staging = stagingBuffer(ctx, src.size(), false);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferCopy region{0, 0, src.size()};
        vkCmdCopyBuffer(cmd, src.handle(), staging.handle(), 1, &region);
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    });
    std::memcpy(out.data(), staging.mapped(), out.size());
    return out;
}

void uploadImage(Context& ctx, const Image& image, std::span<const std::vector<uint8_t>> levels,
                 VkImageLayout finalLayout, VkPipelineStageFlags2 dstStage) {
    VkDeviceSize total = 0;
    for (uint32_t l = 0; l < levels.size(); ++l) {
        if (levels[l].size() != imageLevelBytes(image, l))
            vkFailed(VK_ERROR_UNKNOWN, "uploadImage: level data size does not match the image", __FILE__, __LINE__);
        total += levels[l].size();
    }
    Buffer staging = stagingBuffer(ctx, std::max<VkDeviceSize>(total, 1), true);
    VkDeviceSize offset = 0;
    for (const std::vector<uint8_t>& level : levels) {
        std::memcpy(static_cast<uint8_t*>(staging.mapped()) + offset, level.data(), level.size());
        offset += level.size();
    }
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        recordImageUpload(cmd, staging, 0, image, uint32_t(levels.size()), finalLayout, dstStage);
    });
}

std::vector<uint8_t> readbackImage(Context& ctx, const Image& image, uint32_t level, VkImageLayout layout) {
    const VkDeviceSize bytes = imageLevelBytes(image, level);
    Buffer staging = stagingBuffer(ctx, bytes, false);
    const VkImageSubresourceRange range{image.aspect(), level, 1, 0, image.desc().layers};
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        imageBarrier(cmd, image, range, {layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                                         VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                                         VK_ACCESS_2_TRANSFER_READ_BIT});
        recordImageReadback(cmd, image, level, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging, 0);
        imageBarrier(cmd, image, range, {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout, VK_PIPELINE_STAGE_2_COPY_BIT,
                                         VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                         accessFor(layout)});
        memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
    });
    std::vector<uint8_t> out(bytes);
    std::memcpy(out.data(), staging.mapped(), bytes);
    return out;
}

}  // namespace prism::vk
