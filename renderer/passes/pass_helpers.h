// Helpers shared by the renderer's translation units (renderer.cpp: the frame, visibility.cpp: the visibility
// path). Internal to renderer/passes.
#pragma once
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "config.h"
#include "gpu/gpu_scene.h"
#include "shared/frame.h"

namespace prism::passes::detail {

// The first barrier of a shared render target in a frame: everything the previous frame (possibly still in
// flight) did with it happens before, its contents are discarded.
inline constexpr VkPipelineStageFlags2 kPreviousFrame = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
inline constexpr VkAccessFlags2 kPreviousWrites = VK_ACCESS_2_MEMORY_WRITE_BIT;

// The shadow maps are sampled by the forward pass and by the visibility path's shade pass.
inline constexpr VkPipelineStageFlags2 kShadowReaders =
    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

inline constexpr VkFormat kVisFormat = VK_FORMAT_R32_SFLOAT;  // lavapipe has no multisampled integer colour targets
// Triangle ids are stored as floats, exact up to 2^24; a frame with more opaque and mask triangles is drawn
// with the forward pass.
inline constexpr uint64_t kMaxVisTriangles = (1u << 24) - 1;

inline gpu::DrawPush drawPush(const gpu::DrawItem& d) {
    gpu::DrawPush p{};
    p.world = d.world;
    p.normal0 = d.normalMatrix[0];
    p.normal1 = d.normalMatrix[1];
    p.normal2 = d.normalMatrix[2];
    p.flags = (d.hasTangents ? gpu::kDrawHasTangents : 0u) | (d.mirrored ? gpu::kDrawMirrored : 0u);
    return p;
}

// A reversed-Z depth attachment, cleared to 0 (far).
inline VkRenderingAttachmentInfo depthAttachment(VkImageView view, VkAttachmentStoreOp store) {
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = view;
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = store;
    da.clearValue.depthStencil = {0.0f, 0};
    return da;
}

// Dynamic rendering over the whole w x h target (the attachments must outlive vkCmdBeginRendering).
inline VkRenderingInfo renderingInfo(uint32_t w, uint32_t h, std::span<const VkRenderingAttachmentInfo> colors,
                                     const VkRenderingAttachmentInfo* depth) {
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {w, h}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = uint32_t(colors.size());
    ri.pColorAttachments = colors.data();
    ri.pDepthAttachment = depth;
    return ri;
}

// The scene's vertex and index buffers, for every draw of a pass.
inline void bindGeometry(VkCommandBuffer cmd, const gpu::GpuScene& gs) {
    VkBuffer vb = gs.vertexBuffer().handle();
    VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
    vkCmdBindIndexBuffer(cmd, gs.indexBuffer().handle(), 0, VK_INDEX_TYPE_UINT32);
}

inline void setViewport(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
    VkViewport vp{0, 0, float(w), float(h), 0, 1};
    VkRect2D sc{{0, 0}, {w, h}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
}

// Back-face culling unless double-sided; a mirrored transform turns counter-clockwise faces clockwise.
inline void setCulling(VkCommandBuffer cmd, const gpu::DrawItem& d) {
    vkCmdSetCullMode(cmd, d.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
    vkCmdSetFrontFace(cmd, d.mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
}

// The pixels a draw can cover: its world bounds projected, 2 pixels wider (samples lie inside their pixel). The
// box is clipped to the plane just in front of the eye first, so that a ground plane reaching behind the camera
// still gives the rows it can cover instead of the whole image: every corner in front is projected, and every
// edge that crosses the plane adds its crossing, which projects far outside the image on the side that the
// edge's part in front reaches towards.
inline VkRect2D screenRect(const scene::Bounds& b, const glm::mat4& viewProj, uint32_t width, uint32_t height) {
    const VkRect2D whole{{0, 0}, {width, height}};
    constexpr float kInFront = 1e-6f;  // clip w: points nearer are not drawn (the near plane is further)
    glm::vec4 c[8];
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
        c[i] = viewProj * glm::vec4(corner, 1.0f);
    }
    glm::vec2 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    bool any = false;
    auto add = [&](const glm::vec4& p) {
        const glm::vec2 pixel = (glm::vec2(p) / p.w * 0.5f + 0.5f) * glm::vec2(width, height);
        lo = glm::min(lo, pixel);
        hi = glm::max(hi, pixel);
        any = true;
    };
    for (int i = 0; i < 8; ++i) {
        if (c[i].w >= kInFront) add(c[i]);
        for (int axis = 1; axis < 8; axis <<= 1) {  // the edges from corner i to the corner across each axis
            const int j = i | axis;
            if (j == i) continue;
            const float wi = c[i].w, wj = c[j].w;
            if ((wi >= kInFront) == (wj >= kInFront)) continue;
            glm::vec4 crossing = glm::mix(c[i], c[j], (kInFront - wi) / (wj - wi));
            crossing.w = kInFront;
            add(crossing);
        }
    }
    if (!any) return {{0, 0}, {0, 0}};  // wholly behind the eye
    if (!std::isfinite(lo.x) || !std::isfinite(lo.y) || !std::isfinite(hi.x) || !std::isfinite(hi.y)) return whole;
    const float x0 = std::clamp(std::floor(lo.x) - 2.0f, 0.0f, float(width));
    const float y0 = std::clamp(std::floor(lo.y) - 2.0f, 0.0f, float(height));
    const float x1 = std::clamp(std::ceil(hi.x) + 2.0f, 0.0f, float(width));
    const float y1 = std::clamp(std::ceil(hi.y) + 2.0f, 0.0f, float(height));
    return {{int32_t(x0), int32_t(y0)}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
}

// The estimated costs of the two shading paths for a frame's opaque and mask draws (config.h says how), added a
// draw at a time from its screen rectangle, triangles and whether its material samples textures.
struct PathCosts {
    double forward = 0, visibility = 0;
    void add(const VkRect2D& rect, uint64_t triangles, bool textured) {
        const double pixels = double(rect.extent.width) * rect.extent.height, t = double(triangles);
        forward += pixels * config::kForwardPixelCost +
                   t * (textured ? config::kForwardTexturedTriangleCost : config::kForwardTriangleCost);
        visibility += pixels * (textured ? config::kVisibilityTexturedPixelCost : config::kVisibilityPixelCost) +
                      t * (textured ? config::kVisibilityTexturedTriangleCost : config::kVisibilityTriangleCost);
    }
};

// The smallest rectangle holding every non-empty one; an empty one when there is none.
inline VkRect2D boundingRect(std::span<const VkRect2D> rects) {
    int32_t x0 = std::numeric_limits<int32_t>::max(), y0 = x0, x1 = 0, y1 = 0;
    for (const VkRect2D& r : rects) {
        if (r.extent.width == 0 || r.extent.height == 0) continue;
        x0 = std::min(x0, r.offset.x);
        y0 = std::min(y0, r.offset.y);
        x1 = std::max(x1, r.offset.x + int32_t(r.extent.width));
        y1 = std::max(y1, r.offset.y + int32_t(r.extent.height));
    }
    if (x1 <= x0 || y1 <= y0) return {{0, 0}, {0, 0}};
    return {{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
}

// A pass's render area over the rectangles: boundingRect, or one pixel when there is none, since a render area
// must not be empty and a pass that draws nothing need not clear more (nothing reads outside the rectangles).
inline VkRect2D renderAreaOver(std::span<const VkRect2D> rects) {
    const VkRect2D r = boundingRect(rects);
    return r.extent.width == 0 ? VkRect2D{{0, 0}, {1, 1}} : r;
}

// The rest of a width x height image around a rectangle inside it, as up to four non-empty bands (the rows
// above and below it, then the columns left and right of it): with the rectangle, they cover every pixel once.
// The whole image when the rectangle is empty.
inline std::vector<VkRect2D> bandsAround(VkRect2D r, uint32_t width, uint32_t height) {
    if (r.extent.width == 0 || r.extent.height == 0) return {{{0, 0}, {width, height}}};
    const uint32_t x0 = uint32_t(r.offset.x), y0 = uint32_t(r.offset.y);
    const uint32_t x1 = x0 + r.extent.width, y1 = y0 + r.extent.height;
    const VkRect2D bands[4] = {{{0, 0}, {width, y0}},
                               {{0, int32_t(y1)}, {width, height - y1}},
                               {{0, int32_t(y0)}, {x0, r.extent.height}},
                               {{int32_t(x1), int32_t(y0)}, {width - x1, r.extent.height}}};
    std::vector<VkRect2D> out;
    for (const VkRect2D& b : bands)
        if (b.extent.width > 0 && b.extent.height > 0) out.push_back(b);
    return out;
}

}  // namespace prism::passes::detail
