// Levels of detail: which of a draw's levels (gpu::DrawItem::lods) a frame draws.
#pragma once
#include <cstdint>

#include <glm/glm.hpp>

#include "gpu/gpu_scene.h"

namespace prism::passes {

// Image pixels one world unit spans at the nearest point of `bounds` seen through `viewProj` into an image of
// width x height (across the view, the larger of the two axes' scales); infinity when the box reaches the eye
// plane.
float pixelsPerUnit(const scene::Bounds& bounds, const glm::mat4& viewProj, uint32_t width, uint32_t height);

// `draw` with its geometry replaced by the coarsest level whose error spans less than config::kLodPixelError
// pixels (the draw as it is when no level does, or when it has none); its lods are left out of the copy. A
// frame of a moving view (`moving`) may also take the levels kept for such frames (gpu::DrawLod::moving), and
// allows config::kMovingLodPixelError.
gpu::DrawItem withLevelFor(const gpu::DrawItem& draw, const glm::mat4& viewProj, uint32_t width, uint32_t height,
                           bool moving = false);

}  // namespace prism::passes
