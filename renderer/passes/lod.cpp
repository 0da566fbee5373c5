#include "passes/lod.h"

#include <algorithm>
#include <limits>

#include "config.h"

namespace prism::passes {

float pixelsPerUnit(const scene::Bounds& b, const glm::mat4& viewProj, uint32_t width, uint32_t height) {
    // Clip w is linear in the position, so its least over the box is at a corner. A length d across the view at
    // clip w moves clip x by at most |row 0| d, and NDC x (half the image's width) by that over w.
    const glm::vec4 row0(viewProj[0][0], viewProj[1][0], viewProj[2][0], viewProj[3][0]);
    const glm::vec4 row1(viewProj[0][1], viewProj[1][1], viewProj[2][1], viewProj[3][1]);
    const glm::vec4 row3(viewProj[0][3], viewProj[1][3], viewProj[2][3], viewProj[3][3]);
    float w = std::numeric_limits<float>::max();
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
        w = std::min(w, glm::dot(glm::vec3(row3), c) + row3.w);
    }
    if (!(w > 1e-6f)) return std::numeric_limits<float>::infinity();
    const float across = std::max(glm::length(glm::vec3(row0)) * float(width), glm::length(glm::vec3(row1)) * float(height));
    return across * 0.5f / w;
}

gpu::DrawItem withLevelFor(const gpu::DrawItem& draw, const glm::mat4& viewProj, uint32_t width, uint32_t height,
                           bool moving) {
    gpu::DrawItem out = draw;
    out.lods.clear();
    if (draw.lods.empty()) return out;
    const float scale = pixelsPerUnit(draw.worldBounds, viewProj, width, height);
    const float limit = moving ? config::kMovingLodPixelError : config::kLodPixelError;
    for (auto l = draw.lods.rbegin(); l != draw.lods.rend(); ++l)  // coarsest first
        if ((moving || !l->moving) && l->error * scale < limit) {
            out.firstIndex = l->firstIndex;
            out.indexCount = l->indexCount;
            out.vertexOffset = l->vertexOffset;
            out.error = l->error;
            break;
        }
    return out;
}

}  // namespace prism::passes
