// The window's swapchain: images the frame loop blits the renderer's tone-mapped image into and draws the UI
// over, recreated on resize (and for a vsync change). A zero-sized surface (minimised window) has no swapchain:
// valid() is false until the window has a size again.
#pragma once
#include <vulkan/vulkan.h>

#include <vector>

#include "core/result.h"

namespace prism::vk {
class Context;
}

namespace prism::window {

class Swapchain {
public:
    Swapchain(vk::Context& ctx, VkSurfaceKHR surface) : ctx_(ctx), surface_(surface) {}
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // (Re)creates the swapchain for a framebuffer of width x height (the surface's current extent wins when it
    // fixes one). The device must be idle. vsync: FIFO; otherwise MAILBOX, else IMMEDIATE, else FIFO.
    Status recreate(uint32_t width, uint32_t height, bool vsync);

    bool valid() const { return swapchain_ != VK_NULL_HANDLE; }
    VkSwapchainKHR handle() const { return swapchain_; }
    VkFormat format() const { return format_; }
    VkExtent2D extent() const { return extent_; }
    VkPresentModeKHR presentMode() const { return presentMode_; }
    uint32_t imageCount() const { return uint32_t(images_.size()); }
    uint32_t minImageCount() const { return minImageCount_; }
    bool canCapture() const { return capture_; }  // images can be copied from (TRANSFER_SRC usage)
    VkImage image(uint32_t i) const { return images_[i]; }
    VkImageView view(uint32_t i) const { return views_[i]; }
    // Signalled by the submission that renders image i, waited on by its present: one per image, because a
    // present's wait is only known to be over when that image is acquired again.
    VkSemaphore renderDone(uint32_t i) const { return renderDone_[i]; }

private:
    void destroyViews();

    vk::Context& ctx_;
    VkSurfaceKHR surface_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkExtent2D extent_{0, 0};
    VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
    uint32_t minImageCount_ = 2;
    bool capture_ = false;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkSemaphore> renderDone_;
};

}  // namespace prism::window
