// passes/lod.h and the automatic spheres' levels of detail: how many pixels a world unit spans at a draw's
// nearest depth (against the projection's own formula), which level a draw gets, and on the device that a
// sphere grid without "segments" is drawn, shadows included, exactly as the grid of the level chosen, with
// fewer triangles the smaller it is on screen.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "config.h"
#include "passes/lod.h"
#include "render_fixture.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

namespace prism {
namespace {

constexpr uint32_t kW = 640, kH = 360;

glm::mat4 perspective(float fovY, glm::vec3 eye, glm::vec3 target) {
    glm::mat4 proj = glm::perspectiveRH_ZO(fovY, float(kW) / kH, 0.05f, 500.0f);
    proj[1][1] = -proj[1][1];  // Vulkan's y down, as the renderer's cameras
    return proj * glm::lookAtRH(eye, target, glm::vec3(0, 1, 0));
}

scene::Bounds unitBox(glm::vec3 centre) {
    scene::Bounds b;
    b.extend(centre - 0.5f);
    b.extend(centre + 0.5f);
    return b;
}

TEST(Lod, PixelsPerUnitAtTheNearestDepth) {
    const float fov = glm::radians(45.0f);
    // Looking down -Z at a unit box 10 away: its nearest face is at depth 9.5, where the image's height spans
    // 2 x 9.5 tan(fov / 2) units.
    const glm::mat4 vp = perspective(fov, {0, 0, 10}, {0, 0, 0});
    EXPECT_NEAR(passes::pixelsPerUnit(unitBox({0, 0, 0}), vp, kW, kH), kH / (2 * 9.5f * std::tan(fov / 2)), 1e-3f);
    // Off to the side at the same depth: the same scale (it is the depth, not the distance, that counts).
    EXPECT_NEAR(passes::pixelsPerUnit(unitBox({3, 0, 0}), vp, kW, kH), kH / (2 * 9.5f * std::tan(fov / 2)), 1e-3f);
    // Orthographic, 4 units of height: the same at every depth.
    glm::mat4 ortho = glm::orthoRH_ZO(-2.0f * kW / kH, 2.0f * kW / kH, -2.0f, 2.0f, 0.05f, 500.0f);
    ortho[1][1] = -ortho[1][1];
    const glm::mat4 vo = ortho * glm::lookAtRH(glm::vec3(0, 0, 10), glm::vec3(0), glm::vec3(0, 1, 0));
    EXPECT_NEAR(passes::pixelsPerUnit(unitBox({0, 0, 0}), vo, kW, kH), kH / 4.0f, 1e-3f);
    EXPECT_NEAR(passes::pixelsPerUnit(unitBox({0, 0, -50}), vo, kW, kH), kH / 4.0f, 1e-3f);
    // A box around the eye or behind it: no finite scale, so the finest level.
    EXPECT_TRUE(std::isinf(passes::pixelsPerUnit(unitBox({0, 0, 10}), vp, kW, kH)));
    EXPECT_TRUE(std::isinf(passes::pixelsPerUnit(unitBox({0, 0, 20}), vp, kW, kH)));
}

TEST(Lod, TheCoarsestLevelUnderThePixelErrorIsDrawn) {
    gpu::DrawItem d;
    d.worldBounds = unitBox({0, 0, 0});
    d.firstIndex = 0;
    d.indexCount = 300;
    d.error = 0.001f;
    d.lods = {{300, 30, 10, 0.01f}, {330, 3, 20, 0.1f}};
    const float fov = glm::radians(45.0f);
    auto levelAt = [&](float depth) {  // depth of the box's near face
        return passes::withLevelFor(d, perspective(fov, {0, 0, depth + 0.5f}, {0, 0, 0}), kW, kH);
    };
    auto depthFor = [&](float error) {  // where `error` spans exactly the pixel error
        return error * kH / (2 * std::tan(fov / 2)) / config::kLodPixelError;
    };
    EXPECT_EQ(levelAt(depthFor(0.1f) * 1.01f).firstIndex, 330u);
    EXPECT_EQ(levelAt(depthFor(0.1f) * 1.01f).vertexOffset, 20);
    EXPECT_EQ(levelAt(depthFor(0.1f) * 1.01f).indexCount, 3u);
    EXPECT_EQ(levelAt(depthFor(0.1f) * 0.99f).firstIndex, 300u);
    EXPECT_FLOAT_EQ(levelAt(depthFor(0.1f) * 0.99f).error, 0.01f);
    EXPECT_EQ(levelAt(depthFor(0.01f) * 0.99f).firstIndex, 0u);
    EXPECT_EQ(levelAt(depthFor(0.01f) * 0.99f).indexCount, 300u);
    EXPECT_TRUE(levelAt(1000.0f).lods.empty()) << "a frame's draw keeps no levels";
    // A level kept for a moving view: a still frame never draws it; a moving one draws it, and any level, where
    // its error spans less than the moving view's pixel error.
    d.lods.push_back({333, 3, 30, 1.0f, true});
    auto movingAt = [&](float depth) {
        return passes::withLevelFor(d, perspective(fov, {0, 0, depth + 0.5f}, {0, 0, 0}), kW, kH, true);
    };
    auto movingDepthFor = [&](float error) { return depthFor(error) * config::kLodPixelError / config::kMovingLodPixelError; };
    EXPECT_EQ(levelAt(1e6f).firstIndex, 330u);
    EXPECT_EQ(movingAt(movingDepthFor(1.0f) * 1.01f).firstIndex, 333u);
    EXPECT_EQ(movingAt(movingDepthFor(1.0f) * 0.99f).firstIndex, 330u);
    EXPECT_EQ(movingAt(movingDepthFor(0.1f) * 0.99f).firstIndex, 300u);
    EXPECT_EQ(movingAt(movingDepthFor(0.01f) * 1.01f).firstIndex, 300u);
    EXPECT_EQ(movingAt(movingDepthFor(0.01f) * 0.99f).firstIndex, 0u);
    d.lods.pop_back();
    // Without levels, the draw as it is.
    d.lods.clear();
    EXPECT_EQ(levelAt(1000.0f).indexCount, 300u);
}

scene::Scene gridScene(const std::string& segments, uint32_t w, uint32_t h, float radius) {
    const std::string text = R"({"models": [{"shape": "sphereGrid", "rows": 3, "columns": 3)" + segments + R"(},
        {"shape": "plane", "size": 20, "translation": [0, -2, 0]}],
      "camera": {"orbit": {"target": [0, 0, 0], "theta": 20, "phi": 80, "radius": )" + std::to_string(radius) + R"(}},
      "lights": [{"type": "directional", "direction": [0.5, -0.7, -0.5], "intensity": 2, "shadows": true}],
      "render": {"width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) + R"(, "msaa": 4}})";
    auto s = scene::parseScene(text, "grid.json");
    EXPECT_TRUE(s.ok()) << s.error();
    return std::move(s).value();
}

// 3 x 3 spheres of s segments and a plane.
uint64_t gridTriangles(uint32_t s) { return 9ull * s * (s - 2) + 2; }

TEST(Lod, AutomaticSpheresDrawTheLevelTheirSizeAsksFor) {
    struct Case {
        float radius;       // orbit radius
        uint32_t segments;  // the level the pixel error asks for at 320x180
    };
    // At orbit radius 6, a sphere's nearest point is ~5.4 away, where a unit spans 90 / (5.4 tan 22.5) = 40
    // pixels: the 24-segment level's error (0.0085) spans 0.34 pixels: 24. At 1.9 the front spheres are 0.9
    // away and ask for 48.
    for (const Case c : {Case{6.0f, 24}, Case{1.9f, 48}}) {
        SCOPED_TRACE(c.radius);
        const scene::Scene automatic = gridScene("", 320, 180, c.radius);
        const scene::Scene fixed = gridScene(", \"segments\": " + std::to_string(c.segments), 320, 180, c.radius);
        test::Rendered a = test::renderScene(automatic, true);
        test::Rendered f = test::renderScene(fixed, true);
        ASSERT_FALSE(a.ldr.empty());
        ASSERT_FALSE(f.ldr.empty());
        if (c.segments == 24) {
            EXPECT_EQ(a.output.triangles, gridTriangles(24));
            // Every pixel as the fixed grid's: the shadow pass drew the same level as the camera's passes.
            EXPECT_EQ(a.ldr.pixels, f.ldr.pixels);
        } else {
            // Near the eye the front spheres take the finest level (48) and those further off may not.
            EXPECT_GT(a.output.triangles, gridTriangles(32));
            EXPECT_LE(a.output.triangles, gridTriangles(48));
        }
    }
}

// A moving view's frame (the window's, RenderOptions::moving) may draw the levels kept for it, under the larger
// pixel error; the shadow pass draws the same. A still frame of the same view never does (the test above), nor
// does a grid of given segments, which has no other level.
TEST(Lod, OnlyAMovingViewsFramesDrawTheLevelsKeptForThem) {
    // At orbit radius 8 the nearest sphere is ~7.4 away, where a unit spans 90 / (7.4 tan 22.5) = 29 pixels at
    // 320x180: the 12-segment level's error (0.0323) spans 0.95 pixels, under config::kMovingLodPixelError (at
    // radius 6 the nearest sphere's, 1.29 pixels at 5.4 away, is not: it takes 16).
    static_assert(config::kMovingLodPixelError == 1.5f, "the levels below are the ones this pixel error asks for");
    passes::RenderOptions moving;
    moving.moving = true;
    const scene::Scene automatic = gridScene("", 320, 180, 8.0f);
    test::Rendered still = test::renderScene(automatic, true);
    test::Rendered m = test::renderScene(automatic, true, moving);
    test::Rendered f = test::renderScene(gridScene(", \"segments\": 12", 320, 180, 8.0f), true);
    ASSERT_FALSE(still.ldr.empty());
    ASSERT_FALSE(m.ldr.empty());
    ASSERT_FALSE(f.ldr.empty());
    EXPECT_EQ(still.output.triangles, gridTriangles(24));
    EXPECT_EQ(m.output.triangles, gridTriangles(12));
    EXPECT_EQ(m.ldr.pixels, f.ldr.pixels) << "the moving frame is the 12-segment grid's picture, shadows included";
    EXPECT_NE(m.ldr.pixels, still.ldr.pixels);
    // Given segments: the one level, moving or not.
    const scene::Scene fixed = gridScene(", \"segments\": 24", 320, 180, 8.0f);
    test::Rendered fm = test::renderScene(fixed, true, moving);
    EXPECT_EQ(fm.output.triangles, gridTriangles(24));
    EXPECT_EQ(fm.ldr.pixels, still.ldr.pixels);
}

}  // namespace
}  // namespace prism
