// The visibility path of Renderer::record (see renderer.h): the visibility pass, then per draw the classify
// and shade dispatches over its work lists (shaders/render/vis*.frag, classify.glsl, shade.glsl).
#include <cstring>

#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "passes/pass_helpers.h"
#include "passes/renderer.h"
#include "shared/material.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace prism::passes {
using namespace detail;

void Renderer::recordVisibility(VkCommandBuffer cmd, uint32_t slot, const gpu::GpuScene& gs,
                                const gpu::GpuEnvironment& env, const std::vector<gpu::DrawItem>& draws,
                                const std::vector<uint32_t>& list, const std::vector<VkRect2D>& rects,
                                const std::vector<uint32_t>& features, FrameStats& out) {
    const vk::Buffer& frameUbo = frameBuffers_[slot];
    vk::GpuTimer& timer = *timers_[slot];

    // The frame's draw records, one uniform buffer range each, and where each draw's triangles start in the ids.
    const VkDeviceSize align = std::max<VkDeviceSize>(ctx_.properties().limits.minUniformBufferOffsetAlignment, 16);
    const VkDeviceSize stride = (sizeof(gpu::VisDraw) + align - 1) / align * align;
    const VkDeviceSize tableBytes = std::max<VkDeviceSize>(list.size(), 1) * stride;
    if (!visDraws_[slot] || visDraws_[slot].size() < tableBytes)
        visDraws_[slot] = vk::Buffer(ctx_, {tableBytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUsage::Upload,
                                            "visibility draws"});
    std::vector<uint32_t> firstTriangle(list.size());
    uint32_t triangles = 0;
    for (size_t k = 0; k < list.size(); ++k) {
        const gpu::DrawItem& d = draws[list[k]];
        gpu::VisDraw v{};
        v.world = d.world;
        v.normal0 = d.normalMatrix[0];
        v.normal1 = d.normalMatrix[1];
        v.normal2 = d.normalMatrix[2];
        v.geometry = {d.firstIndex, uint32_t(d.vertexOffset), triangles, d.indexCount / 3};
        v.flags = {drawPush(d).flags, 0, 0, 0};
        std::memcpy(static_cast<uint8_t*>(visDraws_[slot].mapped()) + k * stride, &v, sizeof v);
        firstTriangle[k] = triangles;
        triangles += d.indexCount / 3;
    }

    if (!visIds_)
        visIds_ = vk::Image(ctx_, {kVisFormat, width_, height_, 1, 1, false, samples_,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, "visibility ids"});

    // --- visibility: the triangle of every sample ---
    timer.begin(cmd, "visibility");
    const VkPipelineStageFlags2 depthStages =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    vk::imageBarrier(cmd, visIds_,
                     {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kPreviousFrame,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, kPreviousWrites,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
    vk::imageBarrier(cmd, depth_,
                     {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, kPreviousFrame,
                      depthStages, kPreviousWrites,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT});
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = visIds_.view();
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    ca.clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};  // id 0: no triangle
    // Depth is stored: the shade pass groups samples by it.
    const VkRenderingAttachmentInfo da = depthAttachment(depth_.view(), VK_ATTACHMENT_STORE_OP_STORE);
    // Only the draws' rectangles are cleared and drawn: classify and shade read nothing outside them, and
    // nothing else reads these images (on lavapipe the clear of a 1280x720 frame's 4 samples costs ~3 ms).
    VkRenderingInfo ri = renderingInfo(frame_.width, frame_.height, {&ca, 1}, &da);
    ri.renderArea = renderAreaOver(rects);
    vkCmdBeginRendering(cmd, &ri);
    setViewport(cmd, frame_.width, frame_.height);
    vkCmdSetScissor(cmd, 0, 1, &ri.renderArea);
    const vk::Pipeline* bound = nullptr;
    for (size_t k = 0; k < list.size(); ++k) {
        const gpu::DrawItem& d = draws[list[k]];
        const bool mask = d.alphaMode == scene::AlphaMode::Mask;
        const vk::Pipeline& p = mask ? vis_->visMask : vis_->visOpaque;
        if (bound != &p) p.bind(cmd), bound = &p;
        setCulling(cmd, d);
        vk::Descriptors ds(p);
        if (mask) bindMaterial(ds, slot, gs, d);
        else ds.buffer(gpu::kBindingFrame, frameUbo);
        ds.texelBuffer(gpu::kBindingVertices, gs.vertexTexels());
        ds.texelBuffer(gpu::kBindingIndices, gs.indexTexels());
        ds.push(cmd);
        // Non-indexed, from the draw's first index: gl_VertexIndex / 3 is the triangle (render/vis_vertex.glsl).
        gpu::DrawPush push = drawPush(d);
        push.firstTriangle = firstTriangle[k] - d.firstIndex / 3;  // wraps; the shader's sum does too
        push.vertexOffset = d.vertexOffset;
        p.pushConstants(cmd, push);
        vkCmdDraw(cmd, d.indexCount, 1, d.firstIndex, 0);
        ++out.drawCalls;
        out.triangles += d.indexCount / 3;
    }
    vkCmdEndRendering(cmd);
    timer.end(cmd);

    // --- shade: one dispatch per draw, each adding its surfaces into the cleared resolved image ---
    timer.begin(cmd, "shade");
    vk::imageBarrier(cmd, visIds_,
                     {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                      VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    vk::imageBarrier(cmd, depth_,
                     {VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                      depthStages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    vk::imageBarrier(cmd, resolved_,
                     {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kPreviousFrame,
                      VK_PIPELINE_STAGE_2_CLEAR_BIT, kPreviousWrites, VK_ACCESS_2_TRANSFER_WRITE_BIT});
    const VkClearColorValue transparent{{0.0f, 0.0f, 0.0f, 0.0f}};
    const VkImageSubresourceRange range = resolved_.allRange();
    vkCmdClearColorImage(cmd, resolved_.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &transparent, 1, &range);
    vk::imageBarrier(cmd, resolved_,
                     {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT});
    // The work lists: per draw, A (pixels with its samples) and B (pixels with samples left after one shade),
    // each as long as the draw's rectangle has pixels.
    const uint32_t headerCount = uint32_t(2 * list.size());
    std::vector<uint32_t> base(list.size());
    VkDeviceSize entries = 0;
    for (size_t k = 0; k < list.size(); ++k) {
        base[k] = uint32_t(entries);
        entries += 2 * VkDeviceSize(rects[k].extent.width) * rects[k].extent.height;
    }
    const VkDeviceSize workBytes = headerCount * sizeof(gpu::VisListHeader) + std::max<VkDeviceSize>(entries, 1) * 8;
    if (!visWork_[slot] || visWork_[slot].size() < workBytes)
        visWork_[slot] = vk::Buffer(ctx_, {workBytes,
                                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                               VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                           vk::MemoryUsage::GpuOnly, "visibility work lists"});
    const VkPipelineStageFlags2 workStages =
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT;
    const VkAccessFlags2 workAccess = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                                      VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT;
    // Each dispatch reads what the one before wrote: the lists, and the output pixels two draws share.
    auto after = [&] { vk::memoryBarrier(cmd, workStages, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, workStages, workAccess); };
    if (!list.empty()) {
        std::vector<gpu::VisListHeader> headers(headerCount, gpu::VisListHeader{0, 1, 1, 0});
        vk::memoryBarrier(cmd, kPreviousFrame, kPreviousWrites | VK_ACCESS_2_MEMORY_READ_BIT,
                          VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        // vkCmdUpdateBuffer takes at most 64 KiB a call (2048 draws' headers): the rest in more calls.
        const VkDeviceSize bytes = headers.size() * sizeof(gpu::VisListHeader), chunk = 65536;
        for (VkDeviceSize at = 0; at < bytes; at += chunk)
            vkCmdUpdateBuffer(cmd, visWork_[slot].handle(), at, std::min(chunk, bytes - at),
                              reinterpret_cast<const uint8_t*>(headers.data()) + at);
        vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, workStages, workAccess);
    }
    for (size_t k = 0; k < list.size(); ++k) {
        const gpu::DrawItem& d = draws[list[k]];
        const VkRect2D r = rects[k];
        if (r.extent.width == 0 || r.extent.height == 0) continue;
        gpu::VisPush push{};
        push.rect = {uint32_t(r.offset.x), uint32_t(r.offset.y), r.extent.width, r.extent.height};
        push.capacity = r.extent.width * r.extent.height;
        push.headerCount = headerCount;
        const uint32_t listA = uint32_t(2 * k), listB = listA + 1;
        const uint32_t baseA = base[k], baseB = base[k] + push.capacity;

        const vk::Pipeline& cp = vis_->classify;
        cp.bind(cmd);
        vk::Descriptors cds(cp);
        cds.image(gpu::kBindingVisIds, visIds_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, pointSampler_.handle());
        cds.buffer(gpu::kBindingVisDraw, visDraws_[slot], k * stride, sizeof(gpu::VisDraw));
        cds.buffer(gpu::kBindingVisWork, visWork_[slot]);
        cds.push(cmd);
        push.outList = listA;
        push.outBase = baseA;
        cp.pushConstants(cmd, push);
        vkCmdDispatch(cmd, (r.extent.width + 7) / 8, (r.extent.height + 7) / 8, 1);
        after();

        const vk::Pipeline& sp = shadePipeline(features[list[k]]);
        sp.bind(cmd);
        vk::Descriptors ds(sp);
        bindSurface(ds, slot, gs, env, d);
        ds.image(gpu::kBindingVisIds, visIds_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, pointSampler_.handle());
        ds.image(gpu::kBindingVisDepth, depth_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, pointSampler_.handle());
        ds.image(gpu::kBindingVisOut, resolved_.view(), VK_IMAGE_LAYOUT_GENERAL);
        ds.buffer(gpu::kBindingVisDraw, visDraws_[slot], k * stride, sizeof(gpu::VisDraw));
        ds.texelBuffer(gpu::kBindingVertices, gs.vertexTexels());
        ds.texelBuffer(gpu::kBindingIndices, gs.indexTexels());
        ds.buffer(gpu::kBindingVisWork, visWork_[slot]);
        ds.push(cmd);
        // List A: the first surface of each pixel; what is left goes to list B, which takes every surface left.
        struct Pass {
            uint32_t list, base, clusters;
        };
        for (const Pass& pass : {Pass{listA, baseA, 1u}, Pass{listB, baseB, uint32_t(samples_)}}) {
            push.inList = pass.list;
            push.inBase = pass.base;
            push.outList = listB;
            push.outBase = baseB;
            push.maxClusters = pass.clusters;
            sp.pushConstants(cmd, push);
            vkCmdDispatchIndirect(cmd, visWork_[slot].handle(), pass.list * sizeof(gpu::VisListHeader));
            after();
        }
        ++out.shadeDispatches;
    }
    timer.end(cmd);
}

}  // namespace prism::passes
