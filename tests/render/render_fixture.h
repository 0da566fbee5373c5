// Shared by the renderer's GPU tests: render a scene::Scene on the validated test context and get the
// linear HDR (and tone-mapped) images back.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "image/image.h"
#include "passes/renderer.h"
#include "scene/scene.h"
#include "gpu_test.h"

namespace prism::test {

struct Rendered {
    image::Image hdr, ldr;
    passes::RenderOutput output;
};

// A scene to build test cases in: w x h, one sample, no tone mapping, a black uniform environment and a
// transparent background (alpha 0 off the geometry).
inline scene::Scene blankScene(uint32_t w, uint32_t h) {
    scene::Scene s;
    s.render.width = w;
    s.render.height = h;
    s.render.msaa = 1;
    s.render.tonemap = scene::ToneMapper::None;
    s.environment.source = scene::EnvironmentSource::Uniform;
    s.environment.uniform = glm::vec3(0);
    s.environment.background = scene::BackgroundKind::Transparent;
    return s;
}

// A directional light travelling along `direction` (normalised here) that casts a shadow.
inline scene::Light shadowedSun(glm::vec3 direction, float intensity = 3.0f) {
    scene::Light sun;
    sun.direction = glm::normalize(direction);
    sun.intensity = intensity;
    sun.castShadows = true;
    return sun;
}

// An orthographic camera at (0, 0, z) looking down -Z, half height ymag.
inline scene::Camera frontOrtho(float ymag, float z = 5.0f) {
    scene::Camera c;
    c.projection = scene::Projection::Orthographic;
    c.ymag = ymag;
    c.znear = 0.01f;
    c.zfar = 100.0f;
    c.world = glm::mat4(1);
    c.world[3] = glm::vec4(0, 0, z, 1);
    return c;
}

// Renders `scene` at its render settings (with `options`' debug view / wireframe; HDR read back unless
// `readHdr` is false, which leaves the composite without its EXR output; `targets`: the radiance targets'
// format). The environment cache lives in a per-process scratch directory.
inline Rendered renderScene(const scene::Scene& scene, bool readLdr = false,
                            const passes::RenderOptions& options = {}, const gpu::GpuSceneOptions& sceneOptions = {},
                            bool readHdr = true, passes::HdrTargets targets = passes::HdrTargets::Half) {
    Rendered r;
    vk::Context& ctx = gpu();
    gpu::EnvironmentOptions eo;
    static const std::filesystem::path cache = scratchDir("render-env-cache");
    eo.cacheDir = cache;
    auto env = gpu::loadEnvironment(ctx, scene.environment, eo);
    EXPECT_TRUE(env.ok()) << (env.ok() ? "" : env.error());
    if (!env) return r;
    auto gs = gpu::GpuScene::create(ctx, scene.model, sceneOptions);
    EXPECT_TRUE(gs.ok()) << (gs.ok() ? "" : gs.error());
    if (!gs) return r;
    auto renderer =
        passes::Renderer::create(ctx, scene.render.width, scene.render.height, scene.render.msaa, {}, targets);
    EXPECT_TRUE(renderer.ok()) << (renderer.ok() ? "" : renderer.error());
    if (!renderer) return r;
    passes::RenderOptions ro = options;
    ro.readHdr = readHdr;
    ro.readLdr = readLdr;
    auto out = (*renderer)->render(scene, **gs, *env, ro);
    EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error());
    if (!out) return r;
    r.hdr = out->hdr;
    r.ldr = out->ldr;
    r.output = std::move(*out);
    return r;
}

}  // namespace prism::test
