#include "window/ui.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "vk/check.h"
#include "vk/context.h"
#include "window/swapchain.h"

namespace prism::window {
namespace {

void checkImguiVk(VkResult r) { VK_CHECK(r); }

}  // namespace

Ui::Ui(vk::Context& ctx, GLFWwindow* window, const Swapchain& swapchain, float contentScale) : ctx_(ctx) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini beside the user's files
    ImGui::StyleColorsDark();
    // HiDPI: the font and every size scale with the monitor's content scale.
    if (contentScale > 1.0f) {
        ImGui::GetStyle().ScaleAllSizes(contentScale);
        io.FontGlobalScale = contentScale;
    }
    ImGui_ImplGlfw_InitForVulkan(window, true);

    // The font atlas and each texture ImGui draws need one combined image sampler set.
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
    VkDescriptorPoolCreateInfo pi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pi.maxSets = 16;
    pi.poolSizeCount = 1;
    pi.pPoolSizes = &size;
    VK_CHECK(vkCreateDescriptorPool(ctx_.device(), &pi, nullptr, &pool_));
    onSwapchainRecreated(swapchain);
}

Ui::~Ui() {
    VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
    if (format_ != VK_FORMAT_UNDEFINED) ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    destroyFramebuffers();
    if (renderPass_) vkDestroyRenderPass(ctx_.device(), renderPass_, nullptr);
    vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr);
}

void Ui::createRenderPass(VkFormat format) {
    VkAttachmentDescription a{};
    a.format = format;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the scene is already there
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    a.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    // The blit's barrier before the pass already made the image ready for colour writes; this orders the
    // UI's load after it and the present's read after the store (the present waits on a semaphore).
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo ri{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    ri.attachmentCount = 1;
    ri.pAttachments = &a;
    ri.subpassCount = 1;
    ri.pSubpasses = &sub;
    ri.dependencyCount = 1;
    ri.pDependencies = &dep;
    VK_CHECK(vkCreateRenderPass(ctx_.device(), &ri, nullptr, &renderPass_));
}

void Ui::destroyFramebuffers() {
    for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(ctx_.device(), f, nullptr);
    framebuffers_.clear();
}

void Ui::onSwapchainRecreated(const Swapchain& swapchain) {
    destroyFramebuffers();
    if (!swapchain.valid()) return;
    if (swapchain.format() != format_) {  // first time, or the surface's format changed: a new pass, re-init
        if (format_ != VK_FORMAT_UNDEFINED) ImGui_ImplVulkan_Shutdown();
        if (renderPass_) vkDestroyRenderPass(ctx_.device(), renderPass_, nullptr);
        createRenderPass(swapchain.format());
        format_ = swapchain.format();
        ImGui_ImplVulkan_InitInfo info{};
        info.Instance = ctx_.instance();
        info.PhysicalDevice = ctx_.physicalDevice();
        info.Device = ctx_.device();
        info.QueueFamily = ctx_.queueFamily();
        info.Queue = ctx_.queue();
        info.PipelineCache = ctx_.pipelineCache();
        info.DescriptorPool = pool_;
        info.MinImageCount = std::max(2u, swapchain.minImageCount());
        info.ImageCount = std::max(info.MinImageCount, swapchain.imageCount());
        info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
        info.CheckVkResultFn = checkImguiVk;
        ImGui_ImplVulkan_Init(&info, renderPass_);
        ctx_.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
        ImGui_ImplVulkan_DestroyFontUploadObjects();
    } else {
        ImGui_ImplVulkan_SetMinImageCount(std::max(2u, swapchain.minImageCount()));
    }
    extent_ = swapchain.extent();
    for (uint32_t i = 0; i < swapchain.imageCount(); ++i) {
        VkImageView view = swapchain.view(i);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = renderPass_;
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = extent_.width;
        fi.height = extent_.height;
        fi.layers = 1;
        VkFramebuffer fb;
        VK_CHECK(vkCreateFramebuffer(ctx_.device(), &fi, nullptr, &fb));
        framebuffers_.push_back(fb);
    }
}

void Ui::newFrame(const ScriptedMouse* mouse) {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();  // reads the real mouse into io
    if (mouse) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(mouse->x, mouse->y);
        io.MouseDown[0] = mouse->down;
    }
    ImGui::NewFrame();
}

void Ui::render(VkCommandBuffer cmd, uint32_t image) {
    ImGui::Render();
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    bi.renderPass = renderPass_;
    bi.framebuffer = framebuffers_[image];
    bi.renderArea = {{0, 0}, extent_};
    vkCmdBeginRenderPass(cmd, &bi, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
}

glm::vec2 Ui::displaySize() const {
    const ImVec2 d = ImGui::GetIO().DisplaySize;
    return {d.x, d.y};
}

bool Ui::wantsMouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool Ui::wantsKeyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

}  // namespace prism::window
