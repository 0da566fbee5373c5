// RenderOptions::extent, the window's dynamic resolution: a frame smaller than the renderer's targets, in their
// top-left corner, is the render of the same view at that size (on both shading paths), and its shadow maps are
// rendered into the top-left square of the layer at the frame's scale (FrameOptions::shadowTexels), which the
// lookups find where the full-size map has its shadows.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "config.h"
#include "image/compare.h"
#include "passes/frame_data.h"
#include "render_fixture.h"
#include "scene/scene_file.h"

namespace prism {
namespace {

scene::Scene gridScene(uint32_t w, uint32_t h, bool shadows) {
    const std::string text = R"({"models": [{"shape": "sphereGrid", "rows": 3, "columns": 3, "segments": 24},
        {"shape": "plane", "size": 20, "translation": [0, -2, 0]}],
      "camera": {"orbit": {"target": [0, 0, 0], "theta": 20, "phi": 70, "radius": 6}},
      "environment": {"procedural": "studio", "intensity": 0.2},
      "lights": [{"type": "directional", "direction": [0.5, -0.7, -0.5], "intensity": 4, "shadows": )" +
                             std::string(shadows ? "true" : "false") + R"(}],
      "render": {"width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) + R"(, "msaa": 4}})";
    auto s = scene::parseScene(text, "grid.json");
    EXPECT_TRUE(s.ok()) << s.error();
    return std::move(s).value();
}

// The top-left w x h of `img`.
image::Image topLeft(const image::Image& img, uint32_t w, uint32_t h) {
    image::Image out(w, h, img.channels);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w * img.channels; ++x)
            out.pixels[size_t(y) * w * img.channels + x] = img.pixels[size_t(y) * img.width * img.channels + x];
    return out;
}

TEST(FrameExtent, ASmallerFrameIsTheRenderAtThatSize) {
    for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
        SCOPED_TRACE(path == passes::ShadingPath::Forward ? "forward" : "visibility");
        passes::RenderOptions ro;
        ro.path = path;
        const test::Rendered small = test::renderScene(gridScene(160, 90, false), true, ro);
        ro.extent = {160, 90};
        const test::Rendered inBig = test::renderScene(gridScene(320, 180, false), true, ro);
        ASSERT_FALSE(small.ldr.empty());
        ASSERT_EQ(inBig.ldr.width, 320u);
        EXPECT_EQ(small.output.visibility, path == passes::ShadingPath::Visibility);
        EXPECT_EQ(inBig.output.visibility, small.output.visibility);
        // Byte for byte: every pass drew the frame's size (viewport, rectangles, levels of detail, the sky).
        EXPECT_EQ(topLeft(inBig.ldr, 160, 90).pixels, small.ldr.pixels);
        EXPECT_EQ(topLeft(inBig.hdr, 160, 90).pixels, small.hdr.pixels);
        EXPECT_EQ(inBig.output.triangles, small.output.triangles);
    }
}

TEST(FrameExtent, ASmallerFramesShadowsAreTheSameShadowsCoarser) {
    // The shadow map of the half-size frame: a 1024-texel square of the 2048 layer.
    passes::RenderOptions ro;
    ro.path = passes::ShadingPath::Forward;
    const test::Rendered full = test::renderScene(gridScene(160, 90, true), true, ro);
    const test::Rendered unshadowed = test::renderScene(gridScene(160, 90, false), true, ro);
    ro.extent = {160, 90};
    const test::Rendered half = test::renderScene(gridScene(320, 180, true), true, ro);
    ASSERT_FALSE(full.ldr.empty());
    ASSERT_FALSE(half.ldr.empty());
    const image::Image scaled = topLeft(half.ldr, 160, 90);
    auto a = image::compareImages(scaled, full.ldr);
    auto b = image::compareImages(scaled, unshadowed.ldr);
    auto c = image::compareImages(full.ldr, unshadowed.ldr);
    ASSERT_TRUE(a && b && c);
    // The shadows are there, where the full map puts them: the coarser map differs from the full one only along
    // the shadows' edges, far less than either differs from the image without shadows.
    EXPECT_GT(a->psnr, 30.0) << "against the full-size map";
    EXPECT_LT(c->psnr, 25.0) << "the shadows' own difference";
    EXPECT_GT(a->psnr, b->psnr + 8.0) << "against no shadows, " << b->psnr;
}

// Frames of one view rendered one after another by one w x h renderer, at the extents given (0x0: full size),
// with the light direction `lights[i]` for frame i; what each frame rendered and its picture.
std::vector<passes::RenderOutput> renderFrames(uint32_t w, uint32_t h, const std::vector<VkExtent2D>& extents,
                                               const std::vector<glm::vec3>& lights) {
    scene::Scene s = gridScene(w, h, true);
    std::vector<passes::RenderOutput> out;
    gpu::EnvironmentOptions eo;
    eo.useCache = false;
    auto env = gpu::loadEnvironment(test::gpu(), s.environment, eo);
    auto gs = gpu::GpuScene::create(test::gpu(), s.model);
    auto r = passes::Renderer::create(test::gpu(), w, h, 4);
    EXPECT_TRUE(env.ok() && gs.ok() && r.ok());
    if (!env || !gs || !r) return out;
    for (size_t i = 0; i < extents.size(); ++i) {
        s.model.lights[0].direction = glm::normalize(lights[i]);
        passes::RenderOptions ro;
        ro.path = passes::ShadingPath::Forward;
        ro.readLdr = true;
        ro.extent = extents[i];
        auto f = (*r)->render(s, **gs, *env, ro);
        EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error());
        if (!f) return {};
        out.push_back(std::move(*f));
    }
    return out;
}

TEST(FrameExtent, SmallerFramesSampleTheKeptFullSizeShadowMaps) {
    // A moving window view asks for another scale every frame. The full-size maps of the frame before still hold
    // its shadows: no shadow pass, and the picture is the render at its size (whose maps are full size too).
    const glm::vec3 sun(0.5f, -0.7f, -0.5f), turned(0.4f, -0.8f, -0.3f);
    const auto alone = renderFrames(160, 90, {{0, 0}}, {sun});
    ASSERT_EQ(alone.size(), 1u);
    const auto frames = renderFrames(320, 180, {{0, 0}, {160, 90}, {200, 112}, {0, 0}}, {sun, sun, sun, sun});
    ASSERT_EQ(frames.size(), 4u);
    EXPECT_TRUE(frames[0].shadowsRendered);
    EXPECT_FALSE(frames[1].shadowsRendered) << "the full-size maps were valid";
    EXPECT_FALSE(frames[2].shadowsRendered);
    EXPECT_FALSE(frames[3].shadowsRendered);
    EXPECT_EQ(topLeft(frames[1].ldr, 160, 90).pixels, alone[0].ldr.pixels);
    EXPECT_EQ(frames[3].ldr.pixels, frames[0].ldr.pixels);

    // Maps rendered at a smaller scale (the light moved during the motion) serve no larger frame: a larger
    // scale and the full-size frame after it render their own, and the full-size picture is the headless one.
    const auto moved = renderFrames(320, 180, {{0, 0}, {160, 90}, {160, 90}, {200, 112}, {0, 0}}, {sun, turned, turned, turned, turned});
    ASSERT_EQ(moved.size(), 5u);
    EXPECT_TRUE(moved[1].shadowsRendered) << "the light moved";
    EXPECT_FALSE(moved[2].shadowsRendered) << "the same scale";
    EXPECT_TRUE(moved[3].shadowsRendered) << "a larger scale than the kept maps'";
    EXPECT_TRUE(moved[4].shadowsRendered) << "full size";
    const auto headless = renderFrames(320, 180, {{0, 0}}, {turned});
    ASSERT_EQ(headless.size(), 1u);
    EXPECT_EQ(moved[4].ldr.pixels, headless[0].ldr.pixels);
}

TEST(FrameExtent, ShadowTexelsMapTheLightsViewOntoTheLayersTopLeftSquare) {
    scene::Scene s = gridScene(320, 180, true);
    passes::EnvironmentInfo env;
    passes::FrameOptions fo;
    fo.width = 320;
    fo.height = 180;
    fo.shadowMapSize = 2048;
    const passes::FrameData whole = passes::buildFrame(s, env, fo);
    fo.shadowTexels = 512;
    const passes::FrameData square = passes::buildFrame(s, env, fo);
    ASSERT_EQ(whole.shadows.size(), 1u);
    ASSERT_EQ(square.shadows.size(), 1u);
    EXPECT_EQ(whole.shadows[0].texels, 2048u);
    EXPECT_EQ(square.shadows[0].texels, 512u);
    EXPECT_FLOAT_EQ(whole.frame.shadows[0].params.w, 1.0f);
    EXPECT_FLOAT_EQ(square.frame.shadows[0].params.w, 0.25f);
    // A texel of the quarter-size map spans 4x the world (to the fit's padding, a few texels of the map).
    EXPECT_NEAR(square.frame.shadows[0].params.y / whole.frame.shadows[0].params.y, 4.0f, 4.0f * 16.0f / 512.0f);
    // The scene's points (the box's corners, its centre) land in the square at a quarter of their place in the
    // whole layer (as above, to the padding) and at the same depth.
    const scene::Bounds b = s.model.bounds();
    for (int i = 0; i < 9; ++i) {
        const glm::vec3 p = i == 8 ? b.center()
                                   : glm::vec3((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y,
                                               (i & 4) ? b.max.z : b.min.z);
        const glm::vec4 cw = whole.shadows[0].viewProj * glm::vec4(p, 1.0f);
        const glm::vec4 cs = square.shadows[0].viewProj * glm::vec4(p, 1.0f);
        const glm::vec2 uw = glm::vec2(cw) / cw.w * 0.5f + 0.5f, us = glm::vec2(cs) / cs.w * 0.5f + 0.5f;
        SCOPED_TRACE(i);
        EXPECT_NEAR(us.x, uw.x * 0.25f, 0.25f * 16.0f / 512.0f);
        EXPECT_NEAR(us.y, uw.y * 0.25f, 0.25f * 16.0f / 512.0f);
        EXPECT_NEAR(cs.z / cs.w, cw.z / cw.w, 1e-5f);
        if (i == 8) {  // the grid's centre, in view: inside the square (corners out of view may lie beyond)
            EXPECT_GT(us.x, 0.0f);
            EXPECT_LT(us.x, 0.25f);
            EXPECT_GT(us.y, 0.0f);
            EXPECT_LT(us.y, 0.25f);
        }
    }
}

}  // namespace
}  // namespace prism
