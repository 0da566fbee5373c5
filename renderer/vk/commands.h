// Command helpers: synchronization2 barriers, and one-shot staging uploads and readbacks.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <vector>

#include "vk/resources.h"

namespace prism::vk {

class Context;

// One image layout transition with explicit stages and accesses (sync2).
struct ImageBarrier {
    VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED, newLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 srcStage = VK_PIPELINE_STAGE_2_NONE, dstStage = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 srcAccess = VK_ACCESS_2_NONE, dstAccess = VK_ACCESS_2_NONE;
};
void imageBarrier(VkCommandBuffer cmd, const Image& image, const ImageBarrier& b);
void imageBarrier(VkCommandBuffer cmd, const Image& image, const VkImageSubresourceRange& range, const ImageBarrier& b);
// An image Prism does not own (a swapchain's).
void imageBarrier(VkCommandBuffer cmd, VkImage image, const VkImageSubresourceRange& range, const ImageBarrier& b);
// Global memory barrier (buffer writes → reads, compute → compute, ...).
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// Host data → device-local buffer, through a staging buffer; waits for completion.
void uploadBuffer(Context& ctx, const Buffer& dst, std::span<const uint8_t> bytes, VkDeviceSize dstOffset = 0);
// Device buffer → host bytes; waits for completion.
std::vector<uint8_t> readbackBuffer(Context& ctx, const Buffer& src);

// Uploads tightly packed texel data for every level, each level holding all layers (KTX2 order: level, then
// layer/face, then rows). `levels` may be fewer than the image's: the rest is left undefined. The image ends in
// `finalLayout`, visible to `dstStage`.
void uploadImage(Context& ctx, const Image& image, std::span<const std::vector<uint8_t>> levels,
                 VkImageLayout finalLayout, VkPipelineStageFlags2 dstStage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);

// Bytes of one level, all layers, tightly packed.
VkDeviceSize imageLevelBytes(const Image& image, uint32_t level);

// Recorded into a caller's submission, so that uploads and readbacks join the work they feed or follow:
// - the first `levels` levels (each with all layers, tightly packed one after another from `srcOffset` in
//   `src`) into an image in any layout; the whole image ends in `finalLayout`, visible to `dstStage`;
void recordImageUpload(VkCommandBuffer cmd, const Buffer& src, VkDeviceSize srcOffset, const Image& image,
                       uint32_t levels, VkImageLayout finalLayout, VkPipelineStageFlags2 dstStage);
// - one level (all layers) of an image in `layout` (GENERAL or TRANSFER_SRC_OPTIMAL) to `dst` at `dstOffset`.
//   The caller orders it after the writes (a barrier to COPY) and before the host reads (COPY to HOST).
void recordImageReadback(VkCommandBuffer cmd, const Image& image, uint32_t level, VkImageLayout layout,
                         const Buffer& dst, VkDeviceSize dstOffset);

// Reads one level (all layers, tightly packed) of an image currently in `layout`; the image is returned to it.
std::vector<uint8_t> readbackImage(Context& ctx, const Image& image, uint32_t level, VkImageLayout layout);

}  // namespace prism::vk
