// Which features of the surface shading each draw's pipeline keeps (shaders/shared/features.h): the value of the
// specialization constant kSurfaceFeatures of the forward and shade pipelines, which the renderer makes per
// distinct value on first use.
#pragma once
#include <cstdint>
#include <vector>

#include "shared/frame.h"
#include "shared/material.h"

namespace prism::gpu {
struct DrawItem;
}

namespace prism::passes {

// What the frame asks of every draw: local lights, shadow maps, where diffuse environment light comes from, and
// the number of punctual lights.
uint32_t frameFeatures(const gpu::Frame& frame);

// The frame's features plus those the draw's material and vertices use.
uint32_t drawFeatures(uint32_t frameBits, const gpu::DrawItem& draw, const gpu::Material& material);

// Per draw, its pipeline's features. When the draws need more than `maxVariants` distinct values, every draw
// gets their union: one pipeline to compile instead of many (on lavapipe each compile costs ~0.1-0.3 s).
std::vector<uint32_t> featureKeys(const std::vector<gpu::DrawItem>& draws, const std::vector<gpu::Material>& materials,
                                  uint32_t frameBits, uint32_t maxVariants);

}  // namespace prism::passes
