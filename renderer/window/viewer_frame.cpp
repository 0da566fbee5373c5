// The swapchain and one frame: acquire, record, copy (or blit) into the swapchain image, UI, submit, present;
// screenshots.
#include "window/viewer_impl.h"

namespace prism::window::detail {

Status Viewer::recreateSwapchain() {
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    PRISM_TRY(swapchain_->recreate(uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0)), st_.vsync));
    ui_->onSwapchainRecreated(*swapchain_);
    if (swapchain_->valid()) {
        // Too big for the device: the old size goes on, scaled by the blit into the window.
        if (Status s = renderer_->resize(swapchain_->extent().width, swapchain_->extent().height); !s)
            message("resize: " + s.error());
        if (movingRenderer_) {
            // The main renderer's size, which the moving frames' scale is of.
            Status s = movingRenderer_->resize(renderer_->width(), renderer_->height());
            if (!s || movingRenderer_->width() != renderer_->width() || movingRenderer_->height() != renderer_->height()) {
                message("resize: the moving frames' renderer (one sample per pixel) is gone, they take the scene's "
                        "samples: " + (s ? std::string("its size was refused") : s.error()));
                dropMovingRenderer();
            }
        } else {
            makeMovingRenderer();  // one dropped at a size it could not take may fit this one
        }
        haveImage_ = false;
    }
    framebufferResized_ = false;
    return {};
}

namespace {
bool isBgra8(VkFormat f) { return f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_B8G8R8A8_UNORM; }
bool isRgba8(VkFormat f) { return f == VK_FORMAT_R8G8B8A8_SRGB || f == VK_FORMAT_R8G8B8A8_UNORM; }
}  // namespace

passes::LdrOrder Viewer::ldrOrder() const {
    return isBgra8(swapchain_->format()) ? passes::LdrOrder::Bgra : passes::LdrOrder::Rgba;
}

bool Viewer::copiesFrame() const {
    const VkFormat f = swapchain_->format(), own = renderer_->ldrFormat();
    const bool sameOrder = (isBgra8(f) && isBgra8(own)) || (isRgba8(f) && isRgba8(own));
    return sameOrder && renderer_->width() == swapchain_->extent().width &&
           renderer_->height() == swapchain_->extent().height;
}

Result<std::unique_ptr<passes::Renderer>> Viewer::createRenderer(uint32_t width, uint32_t height, uint32_t msaa) {
    return passes::Renderer::create(*ctx_, width, height, msaa, shadersFromDir_ ? o_.shaderDir : fs::path{},
                                    passes::HdrTargets::Half, ldrOrder());
}

void Viewer::dropMovingRenderer() {
    // The slots it recorded have no timings to take any more (the device is idle when it goes).
    for (uint32_t i = 0; i < kSlots; ++i)
        if (slotRenderer_[i] == movingRenderer_.get()) slotUsed_[i] = false;
    if (shownRenderer_ == movingRenderer_.get()) haveImage_ = false;
    movingRenderer_.reset();
    movingMeasured_ = false;
}

void Viewer::makeMovingRenderer() {
    dropMovingRenderer();
    if (!o_.dynamicResolution || renderer_->samples() <= config::kMovingMsaa) return;
    auto r = createRenderer(renderer_->width(), renderer_->height(), config::kMovingMsaa);
    if (r) movingRenderer_ = std::move(*r);
    else message("no renderer for the moving frames at one sample per pixel, they take the scene's: " + r.error());
}

void Viewer::takeTimings(uint32_t slot) {
    if (!slotUsed_[slot]) return;
    passes::Renderer& renderer = *slotRenderer_[slot];
    auto passes = renderer.passTimes(slot);
    double sceneMs = 0;
    for (const auto& p : passes) sceneMs += p.ms;
    lastSceneMs_ = float(sceneMs);
    // The controller scales the moving frames. With a renderer of their own, a still frame's time (more samples
    // per pixel) overestimates theirs: it only counts until a moving frame has been measured (the first move
    // then starts small, rather than at full size, and grows).
    const bool moving = &renderer == movingRenderer_.get();
    if (!movingRenderer_ || moving || !movingMeasured_)
        dynamicResolution_.measured(slotScale_[slot], float(sceneMs), unscaledMs_);
    movingMeasured_ = movingMeasured_ || moving;
    if (presentTimers_[slot]->supported())
        for (vk::PassTime& t : presentTimers_[slot]->results()) passes.push_back(std::move(t));
    if (!passes.empty()) {
        st_.stats.passes = passes;
        st_.stats.shadowsCached = slotShadowsCached_[slot];
        st_.stats.gpuMs = 0;
        for (const auto& p : passes) st_.stats.gpuMs += p.ms;
    }
    slotUsed_[slot] = false;
}

Viewer::FrameInputs Viewer::frameInputs() const {
    return {st_.camera.camera(), st_.scene.environment, st_.scene.render, st_.scene.model.lights, st_.debugView,
            st_.wireframe};
}

bool Viewer::drawFrame(bool renderScene, bool scaled) {
    if (!swapchain_->valid()) return false;
    const uint32_t slot = uint32_t(frame_ % kSlots);
    VkDevice dev = ctx_->device();
    VK_CHECK(vkWaitForFences(dev, 1, &fences_[slot], VK_TRUE, UINT64_MAX));
    takeTimings(slot);
    uint32_t image = 0;
    VkResult r = vkAcquireNextImageKHR(dev, swapchain_->handle(), UINT64_MAX, acquired_[slot], VK_NULL_HANDLE, &image);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        framebufferResized_ = true;
        return false;
    }
    if (r != VK_SUBOPTIMAL_KHR) VK_CHECK(r);
    VK_CHECK(vkResetFences(dev, 1, &fences_[slot]));

    ui_->newFrame(scriptedMouse_ ? &*scriptedMouse_ : nullptr);
    drawPanel(st_);

    VkCommandBuffer cmd = cmds_[slot];
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    if (renderScene) {
        scene::Scene& s = st_.scene;
        s.camera = st_.camera.camera();
        passes::RenderOptions ro;
        ro.debugView = st_.debugView;
        ro.wireframe = st_.wireframe;
        ro.readLdr = false;
        ro.cacheShadows = o_.cacheShadows;
        ro.path = o_.path;
        const uint32_t fullW = renderer_->width(), fullH = renderer_->height();
        ro.extent = {fullW, fullH};
        if (scaled) dynamicResolution_.extent(fullW, fullH, ro.extent.width, ro.extent.height);
        ro.moving = scaled;  // coarser levels of detail too, for a frame shown once
        // The controller's scale of this frame: the square root of its share of the pixels (the axes round
        // apart, and a 1-pixel-wide window keeps its width); --json's smallestScale is per axis.
        const float sx = float(ro.extent.width) / float(fullW), sy = float(ro.extent.height) / float(fullH);
        slotScale_[slot] = std::sqrt(sx * sy);
        if (ro.extent.width != fullW || ro.extent.height != fullH) {
            ++scaledFrames_;
            smallestScale_ = std::min({smallestScale_, sx, sy});
        }
        shown_ = ro.extent;
        st_.stats.frameWidth = ro.extent.width;
        st_.stats.frameHeight = ro.extent.height;
        passes::Renderer& renderer = scaled && movingRenderer_ ? *movingRenderer_ : *renderer_;
        slotRenderer_[slot] = shownRenderer_ = &renderer;
        const passes::FrameStats fs = renderer.record(cmd, slot, s, *gpuScene_, *env_, ro);
        if (frame_ == 0)
            for (const auto& w : fs.warnings) PRISM_WARN("%s: %s", o_.scenePath.string().c_str(), w.c_str());
        // A pipeline the frame needed and could not make (a broken shader of a view switched on): the frame went
        // without it. The panel and stderr say so when it starts, not every frame.
        for (const std::string& u : fs.unavailable)
            if (std::find(unavailable_.begin(), unavailable_.end(), u) == unavailable_.end()) {
                st_.shaderStatus = u;
                st_.shaderError = true;
                message(u);
            }
        unavailable_ = fs.unavailable;
        st_.stats.drawCalls = fs.drawCalls;
        slotShadowsCached_[slot] = fs.shadowMaps > 0 && !fs.shadowsRendered;
        st_.stats.triangles = fs.triangles;
        if (ro.moving) {
            movingTriangles_ = movingTriangles_ == 0 ? fs.triangles : std::min(movingTriangles_, fs.triangles);
            movingSamples_ = renderer.samples();
        }
        slotUsed_[slot] = true;
        haveImage_ = true;
    }
    vk::GpuTimer& presentTimer = *presentTimers_[slot];
    if (presentTimer.supported()) {
        presentTimer.reset(cmd);
        presentTimer.begin(cmd, "blit + panel");
    }
    const VkImage target = swapchain_->image(image);
    const VkExtent2D e = swapchain_->extent();
    const VkImageSubresourceRange colour{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    auto barrier = [&](VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                       VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
        vk::imageBarrier(cmd, target, colour, {from, to, srcStage, dstStage, srcAccess, dstAccess});
    };
    // The acquire semaphore is waited at the transfer stage: the copy (or blit) is the image's first use.
    barrier(VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
            VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    if (haveImage_ && copiesFrame() && !shownScaled()) {
        // The renderer's image is the swapchain's size and byte order: a copy (sRGB codes as they are; also
        // right for a UNORM swapchain, which shows the codes the display expects).
        VkImageCopy region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.extent = {e.width, e.height, 1};
        vkCmdCopyImage(cmd, shownRenderer_->ldrImage().handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    } else if (haveImage_) {
        const vk::Image& shown = shownRenderer_->ldrImage();
        // A smaller frame's edge texels repeated past it, so that the linear blit clamps at its edge (it reads a
        // texel beyond the region, which held an older picture).
        const std::vector<interact::TexelCopy> edges =
            interact::upscaleEdgeCopies(shown_.width, shown_.height, shown.width(), shown.height());
        if (!edges.empty()) {
            const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            vk::imageBarrier(cmd, shown.handle(), all,
                             {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                              VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_NONE,
                              VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT});
            std::vector<VkImageCopy> copies;
            for (const interact::TexelCopy& c : edges) {
                VkImageCopy ic{};
                ic.srcSubresource = ic.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
                ic.srcOffset = {int32_t(c.srcX), int32_t(c.srcY), 0};
                ic.dstOffset = {int32_t(c.dstX), int32_t(c.dstY), 0};
                ic.extent = {c.width, c.height, 1};
                copies.push_back(ic);
            }
            vkCmdCopyImage(cmd, shown.handle(), VK_IMAGE_LAYOUT_GENERAL, shown.handle(), VK_IMAGE_LAYOUT_GENERAL,
                           uint32_t(copies.size()), copies.data());
            vk::imageBarrier(cmd, shown.handle(), all,
                             {VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                              VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                              VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
        }
        VkImageBlit region{};
        region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        // The frame the image holds: all of it, or a moving view's smaller one in its top-left corner.
        region.srcOffsets[1] = {int32_t(shown_.width), int32_t(shown_.height), 1};
        region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.dstOffsets[1] = {int32_t(e.width), int32_t(e.height), 1};
        const bool same = shown_.width == e.width && shown_.height == e.height;
        vkCmdBlitImage(cmd, shown.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region, same ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
    } else {
        VkClearColorValue grey{{0.05f, 0.05f, 0.05f, 1.0f}};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &grey, 1, &range);
    }
    barrier(VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
            VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    ui_->render(cmd, image);  // ends in PRESENT_SRC_KHR
    if (presentTimer.supported()) presentTimer.end(cmd);
    // A capture: the presented pixels (scene and panel) copied out before the present.
    vk::Buffer captured;
    const bool capture = !pendingCaptures_.empty() && swapchain_->canCapture();
    if (capture) {
        captured = vk::Buffer(*ctx_, {VkDeviceSize(e.width) * e.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                      vk::MemoryUsage::Readback, "window capture"});
        barrier(VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {e.width, e.height, 1};
        vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, captured.handle(), 1, &region);
        barrier(VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE);
    }
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = acquired_[slot];
    wait.stageMask = VK_PIPELINE_STAGE_2_TRANSFER_BIT;
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = swapchain_->renderDone(image);
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cbi.commandBuffer = cmd;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.waitSemaphoreInfoCount = 1;
    si.pWaitSemaphoreInfos = &wait;
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cbi;
    si.signalSemaphoreInfoCount = 1;
    si.pSignalSemaphoreInfos = &signal;
    VK_CHECK(vkQueueSubmit2(ctx_->queue(), 1, &si, fences_[slot]));

    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    VkSemaphore done = swapchain_->renderDone(image);
    pi.pWaitSemaphores = &done;
    pi.swapchainCount = 1;
    VkSwapchainKHR sc = swapchain_->handle();
    pi.pSwapchains = &sc;
    pi.pImageIndices = &image;
    r = vkQueuePresentKHR(ctx_->queue(), &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) framebufferResized_ = true;
    else VK_CHECK(r);
    if (!pendingCaptures_.empty()) {
        std::vector<fs::path> files;
        files.swap(pendingCaptures_);
        if (!capture) {
            scriptWriteFailed("capture: this window's surface cannot be read back");
        } else {
            VK_CHECK(vkDeviceWaitIdle(dev));
            const auto* bytes = static_cast<const uint8_t*>(captured.mapped());
            const bool bgra = swapchain_->format() == VK_FORMAT_B8G8R8A8_SRGB ||
                              swapchain_->format() == VK_FORMAT_B8G8R8A8_UNORM;
            image::Image shot(e.width, e.height, 4);
            for (size_t i = 0; i < size_t(e.width) * e.height; ++i)
                for (int c = 0; c < 4; ++c)
                    shot.pixels[i * 4 + c] = float(bytes[i * 4 + (bgra && c < 3 ? 2 - c : c)]) / 255.0f;
            for (const fs::path& f : files) {
                Status s = refuseInput(f, false);
                if (s) s = image::writePng(f, shot);
                if (!s) scriptWriteFailed("capture: " + s.error());
                else message("captured " + f.string());
            }
        }
    }
    return true;
}

Status Viewer::screenshot(const fs::path& path) {
    if (!haveImage_) return fail("%s: no frame rendered yet", path.string().c_str());
    PRISM_TRY(refuseInput(path, false));
    // The picture is the view as it is now (a save in the same frame writes that camera) at full size: rendered
    // now when the last frame showed another view (input since, F12 or the exit in the middle of a move) or was
    // a moving view's smaller frame.
    FrameInputs inputs = frameInputs();
    if (shownScaled() || !lastRendered_ || *lastRendered_ != inputs) {
        if (!drawFrame(true) || shownScaled())
            return fail("%s: no full-size frame could be presented", path.string().c_str());
        lastRendered_ = std::move(inputs);
        ++renderedFrames_;
    }
    VK_CHECK(vkDeviceWaitIdle(ctx_->device()));
    return image::writePng(path, renderer_->readLdr());
}

}  // namespace prism::window::detail
