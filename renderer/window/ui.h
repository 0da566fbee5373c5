// Dear ImGui over the window (Debian's libimgui with its GLFW and Vulkan backends): the context, the render pass
// that draws the UI on a swapchain image after the scene was blitted into it, and one framebuffer per image.
#pragma once
#include <vulkan/vulkan.h>

#include <glm/vec2.hpp>
#include <vector>

struct GLFWwindow;

namespace prism::vk {
class Context;
}

namespace prism::window {

class Swapchain;

class Ui {
public:
    // Installs ImGui's GLFW callbacks (chained after any the caller installed before) and uploads the font.
    Ui(vk::Context& ctx, GLFWwindow* window, const Swapchain& swapchain, float contentScale);
    ~Ui();
    Ui(const Ui&) = delete;
    Ui& operator=(const Ui&) = delete;

    // After every swapchain recreation (the device idle).
    void onSwapchainRecreated(const Swapchain& swapchain);
    // Starts an ImGui frame; the caller builds the panel, then calls render() (every frame, exactly once).
    // `mouse`: a scripted mouse (position in ImGui coordinates, left button down) instead of the real one.
    struct ScriptedMouse {
        float x = 0, y = 0;
        bool down = false;
    };
    void newFrame(const ScriptedMouse* mouse = nullptr);
    // Draws the UI into swapchain image `image` (in COLOR_ATTACHMENT_OPTIMAL; left in PRESENT_SRC_KHR).
    void render(VkCommandBuffer cmd, uint32_t image);
    bool wantsMouse() const;
    glm::vec2 displaySize() const;  // the last frame's, in ImGui coordinates (the widgets' rectangles)
    bool wantsKeyboard() const;

private:
    void createRenderPass(VkFormat format);
    void destroyFramebuffers();

    vk::Context& ctx_;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    VkRenderPass renderPass_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkExtent2D extent_{0, 0};
    std::vector<VkFramebuffer> framebuffers_;
};

}  // namespace prism::window
