// The Renderer's interface for the window: resize() gives the same image as a renderer made at that size,
// reloadShaders() swaps in recompiled pipelines and keeps the old ones on a compile error (also for a shader of
// a pipeline not in use), a failed first use is not tried again before a reload, and the shadow maps are kept
// across frames exactly while nothing they depend on changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "passes/debug_views.h"
#include "render_fixture.h"
#include "scene/camera.h"
#include "scene/procedural.h"

namespace prism {
namespace {

namespace fs = std::filesystem;

scene::Scene sphereScene(uint32_t w, uint32_t h) {
    scene::Scene s = test::blankScene(w, h);
    s.environment.uniform = glm::vec3(0.5f);
    s.environment.background = scene::BackgroundKind::Color;
    s.environment.backgroundColor = glm::vec3(0.1f, 0.2f, 0.3f);
    scene::appendModel(s.model, scene::makeSphere(0.5f, 32), glm::mat4(1));
    s.camera = scene::frameBounds(s.model.bounds(), float(w) / float(h));
    return s;
}

struct Gpu {
    std::optional<gpu::GpuEnvironment> env;
    std::unique_ptr<gpu::GpuScene> scene;
};

Gpu upload(const scene::Scene& s) {
    Gpu g;
    gpu::EnvironmentOptions eo;
    eo.useCache = false;
    auto env = gpu::loadEnvironment(test::gpu(), s.environment, eo);
    EXPECT_TRUE(env.ok()) << (env.ok() ? "" : env.error());
    if (env) g.env = std::move(*env);
    auto gs = gpu::GpuScene::create(test::gpu(), s.model);
    EXPECT_TRUE(gs.ok()) << (gs.ok() ? "" : gs.error());
    if (gs) g.scene = std::move(*gs);
    return g;
}

image::Image renderLdr(passes::Renderer& r, const scene::Scene& s, const Gpu& g) {
    passes::RenderOptions ro;
    auto out = r.render(s, *g.scene, *g.env, ro);
    EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error());
    return out ? out->ldr : image::Image();
}

TEST(RendererApi, ResizeGivesTheImageOfARendererMadeAtThatSize) {
    scene::Scene big = sphereScene(96, 64);
    const Gpu g = upload(big);
    ASSERT_TRUE(g.scene && g.env);
    auto r = passes::Renderer::create(test::gpu(), 96, 64, 4);
    ASSERT_TRUE(r.ok()) << r.error();
    ASSERT_EQ(renderLdr(**r, big, g).width, 96u);
    ASSERT_TRUE((*r)->resize(40, 30).ok());
    scene::Scene small = sphereScene(40, 30);
    const image::Image resized = renderLdr(**r, small, g);
    auto fresh = passes::Renderer::create(test::gpu(), 40, 30, 4);
    ASSERT_TRUE(fresh.ok()) << fresh.error();
    const image::Image expected = renderLdr(**fresh, small, g);
    ASSERT_EQ(resized.width, 40u);
    ASSERT_EQ(resized.height, 30u);
    EXPECT_EQ(resized.pixels, expected.pixels);
    EXPECT_FALSE((*r)->resize(0, 30).ok());
}

// The window's byte order (LdrOrder::Bgra, copied into a B8G8R8A8 swapchain): the image holds BGRA, and
// readLdr() gives the same RGBA pixels as the default order, also with the wireframe overlay drawn into it.
TEST(RendererApi, BgraOrderReadsBackTheSamePixels) {
    scene::Scene s = sphereScene(96, 64);
    const Gpu g = upload(s);
    ASSERT_TRUE(g.scene && g.env);
    auto rgba = passes::Renderer::create(test::gpu(), 96, 64, 4);
    auto bgra = passes::Renderer::create(test::gpu(), 96, 64, 4, {}, passes::HdrTargets::Half, passes::LdrOrder::Bgra);
    ASSERT_TRUE(rgba.ok() && bgra.ok());
    EXPECT_EQ((*rgba)->ldrFormat(), VK_FORMAT_R8G8B8A8_SRGB);
    EXPECT_EQ((*bgra)->ldrFormat(), VK_FORMAT_B8G8R8A8_SRGB);
    for (bool wireframe : {false, true}) {
        passes::RenderOptions ro;
        ro.wireframe = wireframe;
        auto a = (*rgba)->render(s, *g.scene, *g.env, ro);
        auto b = (*bgra)->render(s, *g.scene, *g.env, ro);
        ASSERT_TRUE(a.ok() && b.ok());
        ASSERT_FALSE(a->ldr.empty());
        // The background (0.1, 0.2, 0.3) is not grey: a swapped pair of channels would show.
        EXPECT_NE(a->ldr.at(0, 0, 0), a->ldr.at(0, 0, 2));
        EXPECT_EQ(a->ldr.pixels, b->ldr.pixels) << "wireframe " << wireframe;
    }
}

// A size whose targets the device cannot hold (lavapipe: one allocation at most 2 GiB; the MSAA colour image
// at 16384x16384 x4 is 8.6 GB) fails with the reason and leaves the renderer at its old size, rendering as before.
TEST(RendererApi, AResizeTheDeviceCannotHoldKeepsTheOldSize) {
    scene::Scene s = sphereScene(96, 64);
    const Gpu g = upload(s);
    ASSERT_TRUE(g.scene && g.env);
    auto r = passes::Renderer::create(test::gpu(), 96, 64, 4);
    ASSERT_TRUE(r.ok()) << r.error();
    const image::Image before = renderLdr(**r, s, g);
    const Status huge = (*r)->resize(16384, 16384);
    ASSERT_FALSE(huge.ok());
    EXPECT_NE(huge.error().find("16384x16384: out of device memory for"), std::string::npos) << huge.error();
    EXPECT_NE(huge.error().find("keeping 96x64"), std::string::npos) << huge.error();
    EXPECT_EQ((*r)->width(), 96u);
    EXPECT_EQ((*r)->height(), 64u);
    const image::Image after = renderLdr(**r, s, g);
    ASSERT_EQ(after.width, 96u);
    EXPECT_EQ(after.pixels, before.pixels);
}

// A sphere over a floor with one shadow-casting sun: the shadow maps are cached across frames.
scene::Scene shadowScene() {
    scene::Scene s = sphereScene(96, 64);
    scene::appendModel(s.model, scene::makePlane(4.0f), glm::translate(glm::mat4(1), glm::vec3(0, -0.5f, 0)));
    s.model.lights.push_back(test::shadowedSun(glm::vec3(-0.3f, -1, -0.2f)));
    s.camera = scene::frameBounds(s.model.bounds(), 96.0f / 64.0f);
    return s;
}

Result<passes::RenderOutput> renderFrame(passes::Renderer& r, const scene::Scene& s, const Gpu& g,
                                         bool cacheShadows = true) {
    passes::RenderOptions ro;
    ro.cacheShadows = cacheShadows;
    return r.render(s, *g.scene, *g.env, ro);
}

bool hasPass(const passes::RenderOutput& out, const std::string& name) {
    for (const auto& p : out.passes)
        if (p.name == name) return true;
    return false;
}

TEST(RendererApi, ShadowMapsAreKeptWhileTheirInputsAreUnchanged) {
    scene::Scene s = shadowScene();
    const Gpu g = upload(s);
    ASSERT_TRUE(g.scene && g.env);
    auto r = passes::Renderer::create(test::gpu(), 96, 64, 4);
    ASSERT_TRUE(r.ok()) << r.error();
    auto first = renderFrame(**r, s, g);
    ASSERT_TRUE(first.ok()) << first.error();
    EXPECT_TRUE(first->shadowsRendered);
    EXPECT_TRUE(hasPass(*first, "shadow"));

    // Same scene, lights and view: the maps are reused, and the picture is the same.
    auto second = renderFrame(**r, s, g);
    ASSERT_TRUE(second.ok());
    EXPECT_FALSE(second->shadowsRendered);
    EXPECT_FALSE(hasPass(*second, "shadow"));
    EXPECT_EQ(second->ldr.pixels, first->ldr.pixels);
    // Light colour and exposure do not touch the maps either.
    s.model.lights[0].color = glm::vec3(1, 0.5f, 0.5f);
    s.render.exposure = 0.5f;
    auto tinted = renderFrame(**r, s, g);
    ASSERT_TRUE(tinted.ok());
    EXPECT_FALSE(tinted->shadowsRendered);
    EXPECT_NE(tinted->ldr.pixels, first->ldr.pixels);

    // A new light direction re-renders them: the image equals a fresh renderer's, whose maps are new.
    s.model.lights[0].direction = glm::normalize(glm::vec3(0.4f, -1, 0.3f));
    auto moved = renderFrame(**r, s, g);
    ASSERT_TRUE(moved.ok());
    EXPECT_TRUE(moved->shadowsRendered);
    auto fresh = passes::Renderer::create(test::gpu(), 96, 64, 4);
    ASSERT_TRUE(fresh.ok());
    auto reference = renderFrame(**fresh, s, g);
    ASSERT_TRUE(reference.ok());
    EXPECT_EQ(moved->ldr.pixels, reference->ldr.pixels) << "stale shadow maps after the light moved";
    EXPECT_NE(moved->ldr.pixels, tinted->ldr.pixels);

    // So does a view that changes the directional fit (it covers the part of the scene the camera sees: here a
    // close-up of the sphere and its shadow), and another GpuScene of the same model.
    scene::Bounds closeUp;
    closeUp.min = glm::vec3(-0.6f, -0.5f, -0.6f);
    closeUp.max = glm::vec3(0.6f, 0.5f, 0.6f);
    s.camera = scene::frameBounds(closeUp, 96.0f / 64.0f);
    auto turned = renderFrame(**r, s, g);
    ASSERT_TRUE(turned.ok());
    EXPECT_TRUE(turned->shadowsRendered);
    auto freshCloseUp = renderFrame(**fresh, s, g);
    ASSERT_TRUE(freshCloseUp.ok());
    EXPECT_EQ(turned->ldr.pixels, freshCloseUp->ldr.pixels);
    const Gpu other = upload(s);
    ASSERT_TRUE(other.scene);
    auto reuploaded = renderFrame(**r, s, other);
    ASSERT_TRUE(reuploaded.ok());
    EXPECT_TRUE(reuploaded->shadowsRendered);
    EXPECT_EQ(reuploaded->ldr.pixels, turned->ldr.pixels);

    // cacheShadows = false renders them every frame.
    auto uncached = renderFrame(**r, s, other, false);
    ASSERT_TRUE(uncached.ok());
    EXPECT_TRUE(uncached->shadowsRendered);
    EXPECT_EQ(uncached->ldr.pixels, turned->ldr.pixels);
}

TEST(RendererApi, ReloadShadersSwapsPipelinesAndKeepsTheOldOnesOnError) {
    const fs::path dir = test::scratchDir("renderer-reload") / "shaders";
    fs::remove_all(dir);
    fs::copy(fs::path(PRISM_SOURCE_DIR) / "shaders", dir, fs::copy_options::recursive);
    const scene::Scene s = sphereScene(48, 32);
    const Gpu g = upload(s);
    ASSERT_TRUE(g.scene && g.env);
    auto r = passes::Renderer::create(test::gpu(), 48, 32, 1);
    ASSERT_TRUE(r.ok()) << r.error();
    const image::Image before = renderLdr(**r, s, g);
    EXPECT_TRUE((*r)->shaderFiles().empty()) << "embedded SPIR-V reads no files";

    const fs::path composite = dir / "render/composite.glsl";
    std::stringstream text;
    text << std::ifstream(composite).rdbuf();
    std::ofstream(composite) << text.str() << "\nthis is not GLSL\n";
    const Status broken = (*r)->reloadShaders(dir);
    ASSERT_FALSE(broken.ok());
    EXPECT_NE(broken.error().find("composite.glsl:"), std::string::npos) << broken.error();
    EXPECT_EQ(renderLdr(**r, s, g).pixels, before.pixels) << "a failed reload changed the pipelines";

    // A working edit: the composite writes red 0.
    std::string fixed = text.str();
    const std::string from = "outLdr = vec4(toneMap(straight, toneMapper()), a);";
    const size_t at = fixed.find(from);
    ASSERT_NE(at, std::string::npos) << "composite.glsl changed; update this test's edit";
    fixed.replace(at, from.size(), "outLdr = vec4(0.0, toneMap(straight, toneMapper()).gb, a);");
    std::ofstream(composite) << fixed;
    const Status ok = (*r)->reloadShaders(dir);
    ASSERT_TRUE(ok.ok()) << ok.error();
    EXPECT_FALSE((*r)->shaderFiles().empty());
    const image::Image after = renderLdr(**r, s, g);
    float maxRed = 0;
    for (size_t i = 0; i < after.pixels.size(); i += 4) maxRed = std::max(maxRed, after.pixels[i]);
    EXPECT_EQ(maxRed, 0.0f);
    EXPECT_NE(after.pixels, before.pixels);
}

// A copy of the source shaders to edit, under this test's scratch directory.
fs::path shaderCopy(const char* name) {
    const fs::path dir = test::scratchDir(name) / "shaders";
    fs::remove_all(dir);
    fs::copy(fs::path(PRISM_SOURCE_DIR) / "shaders", dir, fs::copy_options::recursive);
    return dir;
}

std::string readText(const fs::path& p) {
    std::stringstream text;
    text << std::ifstream(p).rdbuf();
    return text.str();
}

Result<passes::RenderOutput> renderWith(passes::Renderer& r, const scene::Scene& s, const Gpu& g, uint32_t debugView,
                                        bool wireframe) {
    passes::RenderOptions ro;
    ro.debugView = debugView;
    ro.wireframe = wireframe;
    return r.render(s, *g.scene, *g.env, ro);
}

// A reload compiles and checks every shader the renderer may use, not only those of the pipelines in use: a
// broken debug-view, wireframe or visibility shader (also another sample count's shade pass, which an MSAA
// change would use) is the reload's error (it had been reported as reloaded, and the view later showed the
// plain image); the last good pipelines stay, and a view switched on after the failed reload uses them.
TEST(RendererApi, ReloadChecksTheShadersOfPipelinesNotInUse) {
    const fs::path dir = shaderCopy("renderer-reload-unused");
    const scene::Scene s = sphereScene(48, 32);
    const Gpu g = upload(s);
    ASSERT_TRUE(g.scene && g.env);
    auto r = passes::Renderer::create(test::gpu(), 48, 32, 1);
    ASSERT_TRUE(r.ok()) << r.error();
    uint32_t normal = 0;
    ASSERT_TRUE(passes::parseDebugView("normal", normal));
    ASSERT_EQ(renderLdr(**r, s, g).width, 48u);  // the plain frame: no debug, wireframe or visibility pipeline
    const Status good = (*r)->reloadShaders(dir);
    ASSERT_TRUE(good.ok()) << good.error();

    // The visibility path's (the test device has it: VisibilityPath tests), also another sample count's shade
    // pass (an MSAA pick's).
    std::vector<std::string> files = {"render/forward_debug.frag", "render/wireframe.frag", "render/vis.frag",
                                      "render/classify_1.comp"};
    const auto& limits = test::gpu().properties().limits;
    if (limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts &
        limits.sampledImageColorSampleCounts & limits.sampledImageDepthSampleCounts & VK_SAMPLE_COUNT_4_BIT)
        files.push_back("render/shade_4.comp");
    for (const std::string& name : files) {
        SCOPED_TRACE(name);
        const fs::path file = dir / name;
        const std::string text = readText(file);
        std::ofstream(file) << text << "\nthis is not GLSL\n";
        const Status broken = (*r)->reloadShaders(dir);
        std::ofstream(file) << text;
        ASSERT_FALSE(broken.ok()) << "a broken " << name << " was reloaded";
        EXPECT_NE(broken.error().find(fs::path(name).filename().string() + ":"), std::string::npos) << broken.error();
    }
    // The views switched on now are made of the last good shaders, those the good reload checked.
    auto debug = renderWith(**r, s, g, normal, true);
    ASSERT_TRUE(debug.ok()) << debug.error();
    auto fromDir = passes::Renderer::create(test::gpu(), 48, 32, 1, dir);
    ASSERT_TRUE(fromDir.ok()) << fromDir.error();
    auto expected = renderWith(**fromDir, s, g, normal, true);
    ASSERT_TRUE(expected.ok()) << expected.error();
    EXPECT_EQ(debug->ldr.pixels, expected->ldr.pixels);
}

// A pipeline made on first use that failed (a broken shader in the folder the renderer was made from) gives
// its error again without compiling until the next reload (a window asks every frame: it had recompiled the
// shader every frame), and the reload after the fix makes it.
TEST(RendererApi, AFailedFirstUseIsNotTriedAgainUntilTheNextReload) {
    const fs::path dir = shaderCopy("renderer-first-use");
    const fs::path file = dir / "render/forward_debug.frag";
    const std::string text = readText(file);
    std::ofstream(file) << text << "\nthis is not GLSL\n";
    const scene::Scene s = sphereScene(48, 32);
    const Gpu g = upload(s);
    ASSERT_TRUE(g.scene && g.env);
    auto r = passes::Renderer::create(test::gpu(), 48, 32, 1, dir);
    ASSERT_TRUE(r.ok()) << r.error();
    uint32_t normal = 0;
    ASSERT_TRUE(passes::parseDebugView("normal", normal));
    auto failed = renderWith(**r, s, g, normal, false);
    ASSERT_FALSE(failed.ok());
    EXPECT_NE(failed.error().find("forward_debug.frag:"), std::string::npos) << failed.error();
    std::ofstream(file) << text;  // fixed on disk, not reloaded
    auto again = renderWith(**r, s, g, normal, false);
    ASSERT_FALSE(again.ok()) << "the failed pipeline was made again without a reload";
    EXPECT_EQ(again.error(), failed.error());
    const Status reload = (*r)->reloadShaders(dir);
    ASSERT_TRUE(reload.ok()) << reload.error();
    auto fixed = renderWith(**r, s, g, normal, false);
    EXPECT_TRUE(fixed.ok()) << fixed.error();
}

}  // namespace
}  // namespace prism
