// passes/pass_helpers.h. The screen rectangle of a draw's world bounds, which bounds what the visibility path
// classifies and shades, and where the forward pass clears and draws and the composite reads the image: it must
// hold every pixel the box can cover (else geometry is lost), and a box reaching behind the eye must still give
// a rectangle smaller than the image where it is (a ground plane's rows above the horizon). And the estimated
// costs that choose between the shading paths, on the draws they were fitted to.
#include <gtest/gtest.h>

#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "passes/pass_helpers.h"

namespace prism {
namespace {

using passes::detail::PathCosts;
using passes::detail::screenRect;

constexpr uint32_t kW = 1280, kH = 720;
constexpr float kNear = 0.05f;

// A Vulkan projection (y down the image), as the renderer's cameras make.
glm::mat4 viewProj(glm::vec3 eye, glm::vec3 target) {
    glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(45.0f), float(kW) / kH, kNear, 500.0f);
    proj[1][1] = -proj[1][1];
    return proj * glm::lookAtRH(eye, target, glm::vec3(0, 1, 0));
}

bool inside(const VkRect2D& r, glm::vec2 p) {
    return p.x >= float(r.offset.x) && p.x <= float(r.offset.x + int32_t(r.extent.width)) &&
           p.y >= float(r.offset.y) && p.y <= float(r.offset.y + int32_t(r.extent.height));
}

// Every point of random boxes (many of them around and behind the eye) that is in front of the near plane and
// on the image projects inside the box's rectangle.
TEST(ScreenRect, HoldsEveryVisiblePointOfTheBox) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pos(-6.0f, 6.0f), size(0.01f, 8.0f), t(0.0f, 1.0f);
    const glm::mat4 vp = viewProj({0.3f, 0.5f, 2.0f}, {0, 0, -1});
    int checked = 0;
    for (int box = 0; box < 400; ++box) {
        scene::Bounds b;
        const glm::vec3 lo(pos(rng), pos(rng), pos(rng)), extent(size(rng), size(rng), size(rng));
        b.extend(lo);
        b.extend(lo + extent);
        const VkRect2D r = screenRect(b, vp, kW, kH);
        for (int k = 0; k < 500; ++k) {
            const glm::vec3 p = b.min + (b.max - b.min) * glm::vec3(t(rng), t(rng), t(rng));
            const glm::vec4 c = vp * glm::vec4(p, 1.0f);
            if (c.w < kNear) continue;  // clipped by the near plane
            const glm::vec2 pixel = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(kW, kH);
            if (pixel.x < 0 || pixel.y < 0 || pixel.x > kW || pixel.y > kH) continue;  // off the image
            ASSERT_TRUE(inside(r, pixel)) << "box " << box << ": pixel " << pixel.x << ", " << pixel.y
                                          << " outside " << r.offset.x << ", " << r.offset.y << " + "
                                          << r.extent.width << " x " << r.extent.height;
            ++checked;
        }
    }
    EXPECT_GT(checked, 5000);
}

// The default scene's floor (100 x 100 at y = -3) reaches behind the camera: its rectangle starts at the horizon,
// not at the top of the image, and spans the width and the rows down to the bottom.
TEST(ScreenRect, AGroundPlaneBehindTheEyeStopsAtTheHorizon) {
    scene::Bounds floor;
    floor.extend(glm::vec3(-50, -3, -50));
    floor.extend(glm::vec3(50, -3, 50));
    const VkRect2D r = screenRect(floor, viewProj({0, 0.78f, 8.97f}, {0, 0, 0}), kW, kH);
    EXPECT_EQ(r.offset.x, 0);
    EXPECT_EQ(r.extent.width, kW);
    EXPECT_EQ(r.offset.y + int32_t(r.extent.height), int32_t(kH));
    // The far edge (z = -50, 59 away, 3.78 below the eye, whose view looks down by 5 degrees) is about 1.2 degrees
    // above the image centre: row ~340 of 720.
    EXPECT_GT(r.offset.y, 300);
    EXPECT_LT(r.offset.y, 360);
}

TEST(ScreenRect, ABoxWhollyBehindTheEyeCoversNothing) {
    scene::Bounds b;
    b.extend(glm::vec3(-1, -1, 4));
    b.extend(glm::vec3(1, 1, 6));
    const VkRect2D r = screenRect(b, viewProj({0, 0, 0}, {0, 0, -1}), kW, kH);
    EXPECT_EQ(uint64_t(r.extent.width) * r.extent.height, 0u);
}

TEST(ScreenRect, ABoxInFrontIsItsProjectedCornersWidenedByTwoPixels) {
    scene::Bounds b;
    b.extend(glm::vec3(-0.5f, -0.5f, -0.5f));
    b.extend(glm::vec3(0.5f, 0.5f, 0.5f));
    const glm::mat4 vp = viewProj({0, 0, 5}, {0, 0, 0});
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (int i = 0; i < 8; ++i) {
        const glm::vec4 c = vp * glm::vec4((i & 1) ? 0.5f : -0.5f, (i & 2) ? 0.5f : -0.5f, (i & 4) ? 0.5f : -0.5f, 1);
        const glm::vec2 pixel = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(kW, kH);
        lo = glm::min(lo, pixel);
        hi = glm::max(hi, pixel);
    }
    const VkRect2D r = screenRect(b, vp, kW, kH);
    EXPECT_EQ(r.offset.x, int32_t(std::floor(lo.x)) - 2);
    EXPECT_EQ(r.offset.y, int32_t(std::floor(lo.y)) - 2);
    EXPECT_EQ(r.offset.x + int32_t(r.extent.width), int32_t(std::ceil(hi.x)) + 2);
    EXPECT_EQ(r.offset.y + int32_t(r.extent.height), int32_t(std::ceil(hi.y)) + 2);
}

VkRect2D rect(uint32_t w, uint32_t h) { return {{0, 0}, {w, h}}; }

// The default scene at 1280x720 (its rectangles as the renderer computes them): 25 untextured spheres of 2208
// triangles and a 2-triangle floor below the horizon. Measured: forward 97-114 ms, visibility 156-177.
TEST(PathCosts, TheDefaultSceneTakesTheForwardPass) {
    PathCosts c;
    for (int i = 0; i < 25; ++i) c.add(rect(120, 130), 2208, false);
    c.add(rect(1280, 383), 2, false);
    EXPECT_LT(c.forward, c.visibility);
}

// DamagedHelmet framed: one textured draw of 15452 triangles over 500x452 pixels (visibility 52-57 ms, forward
// 61-73); orbit radius 1.5 (the rectangle is the image): forward 276 against 345.
TEST(PathCosts, AFramedTexturedHelmetTakesTheVisibilityPathAndACloseUpTheForwardPass) {
    PathCosts framed, closeUp;
    framed.add(rect(500, 452), 15452, true);
    EXPECT_LT(framed.visibility, framed.forward);
    closeUp.add(rect(1280, 720), 15452, true);
    EXPECT_LT(closeUp.forward, closeUp.visibility);
}

// NormalTangentTest and WaterBottle: textured but coarse (forward 40.7 and 31.6 ms, visibility 49.8 and 47).
TEST(PathCosts, CoarseTexturedModelsTakeTheForwardPass) {
    PathCosts normalTangent, waterBottle;
    normalTangent.add(rect(498, 436), 7774, true);
    EXPECT_LT(normalTangent.forward, normalTangent.visibility);
    waterBottle.add(rect(292, 607), 4510, true);
    EXPECT_LT(waterBottle.forward, waterBottle.visibility);
}

// Untextured, the framed helmet's mesh is not fine enough for the visibility path; a much finer one is.
TEST(PathCosts, AnUntexturedMeshNeedsMoreTrianglesAPixel) {
    PathCosts plain, fine;
    plain.add(rect(500, 452), 15452, false);
    EXPECT_LT(plain.forward, plain.visibility);
    fine.add(rect(500, 452), 65536, false);
    EXPECT_LT(fine.visibility, fine.forward);
}

}  // namespace
}  // namespace prism
