// The two sources of the diffuse image-based light (scene key environment.irradiance) on a Lambertian sphere,
// against the CPU references of tests/reference (no shared code with the bake or the shaders):
// - a sky that is itself band-limited to order 2, whose irradiance has a closed form that SH9 holds exactly,
//   so both sources must give it;
// - a sky with a bright lobe, where the order-2 band limit is visible: the SH9 render must follow the SH9 of
//   the sky and the cube render its exact irradiance (the two references differ, so the test tells which
//   source the renderer used).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "image/image.h"
#include "reference/reference.h"
#include "render_fixture.h"
#include "scene/procedural.h"

namespace prism {
namespace {

constexpr glm::vec3 kAlbedo{0.8f, 0.6f, 0.4f};
constexpr float kRadius = 0.9f;

// An equirect EXR of the radiance function (the reference's texel directions, which are the bake's).
reference::EquirectImage writeSky(const fs::path& path, const std::function<glm::dvec3(const glm::dvec3&)>& radiance) {
    const reference::EquirectImage env = reference::makeEquirect(256, 128, radiance);
    image::Image img(uint32_t(env.width), uint32_t(env.height), 3);
    for (size_t i = 0; i < env.rgb.size(); ++i) img.pixels[i] = env.rgb[i];
    image::ExrOptions o;
    o.half = false;
    EXPECT_TRUE(image::writeExr(path, img, o).ok());
    return env;
}

// The Lambertian sphere (KHR_materials_specular factor 0: no specular lobe) seen by an orthographic camera, lit
// by the environment alone: the pixel with normal n has radiance albedo * E(n) / pi.
test::Rendered renderSphere(const fs::path& sky, scene::IrradianceSource source, float exposure = 0.0f) {
    scene::Scene s = test::blankScene(192, 192);
    s.environment.source = scene::EnvironmentSource::Hdr;
    s.environment.file = sky;
    s.environment.irradiance = source;
    s.environment.background = scene::BackgroundKind::Skybox;
    s.render.exposure = exposure;
    scene::Material m;
    m.baseColorFactor = glm::vec4(kAlbedo, 1);
    m.metallicFactor = 0;
    m.roughnessFactor = 1;
    m.specularFactor = 0;
    scene::appendModel(s.model, scene::makeSphere(kRadius, 192, m), glm::mat4(1));
    s.camera = test::frontOrtho(1.0f, 5);
    return test::renderScene(s);
}

// The sampled pixels of the sphere, away from the silhouette (faceting, coverage), with their normals.
struct Samples {
    std::vector<glm::uvec2> pixels;
    std::vector<glm::dvec3> normals;
};
Samples sphereSamples(uint32_t size) {
    Samples out;
    for (uint32_t y = 4; y < size; y += 6)
        for (uint32_t x = 4; x < size; x += 6) {
            const double wx = (x + 0.5) / (size / 2.0) - 1.0, wy = 1.0 - (y + 0.5) / (size / 2.0);
            const double rr = (wx * wx + wy * wy) / (kRadius * kRadius);
            if (rr > 0.85) continue;
            out.pixels.push_back({x, y});
            out.normals.push_back({wx / kRadius, wy / kRadius, std::sqrt(1.0 - rr)});
        }
    return out;
}

// The worst relative error of the render against albedo * E(n) / pi at the samples.
double worstError(const test::Rendered& r, const Samples& s, const std::vector<glm::dvec3>& irradiance) {
    double worst = 0;
    for (size_t i = 0; i < s.pixels.size(); ++i)
        for (uint32_t c = 0; c < 3; ++c) {
            const double expected = kAlbedo[c] * irradiance[i][c];
            worst = std::max(worst, std::abs(r.hdr.at(s.pixels[i].x, s.pixels[i].y, c) - expected) / expected);
        }
    return worst;
}

TEST(Irradiance, BandLimitedSkyGivesTheClosedFormWithTheCubeAndWithSh9) {
    // L(d) = a + b d.y + c (d.x^2 - d.z^2): orders 0, 1 and 2 only. The clamped-cosine convolution scales order l
    // by A_l / pi = 1, 2/3, 1/4 (Ramamoorthi & Hanrahan 2001), so E(n)/pi = a + 2/3 b n.y + c/4 (n.x^2 - n.z^2).
    const glm::dvec3 a(1.0, 0.8, 0.6), b(0.5, 0.3, 0.2), c(0.4, 0.3, 0.3);
    const fs::path sky = test::scratchDir("irradiance-band-limited") / "sky.exr";
    writeSky(sky, [&](const glm::dvec3& d) { return a + b * d.y + c * (d.x * d.x - d.z * d.z); });
    const Samples samples = sphereSamples(192);
    std::vector<glm::dvec3> exact;
    for (const glm::dvec3& n : samples.normals)
        exact.push_back(a + (2.0 / 3.0) * b * n.y + 0.25 * c * (n.x * n.x - n.z * n.z));
    for (scene::IrradianceSource source : {scene::IrradianceSource::Cube, scene::IrradianceSource::Sh9}) {
        const test::Rendered r = renderSphere(sky, source);
        ASSERT_FALSE(r.hdr.empty());
        const double worst = worstError(r, samples, exact);
        const char* name = source == scene::IrradianceSource::Sh9 ? "sh9" : "cube";
        std::printf("band-limited sky, %s: %zu pixels, worst relative error %.4f\n", name, samples.pixels.size(), worst);
        EXPECT_GT(samples.pixels.size(), 400u);
        EXPECT_LT(worst, 0.01) << name;
    }
}

// A sky far brighter than half floats hold (radiance ~1e6, an unclipped sun's order), at -20 EV: the cubes are
// uploaded divided by a power of two and the frame multiplies it back, so both sources still give the closed
// form, and the skybox its radiance. The cubes had saturated at 65504 (the cube render came out at 1/20 of it).
// Rendered twice: the bake, then the cache entry it wrote (float cubes where the bake exceeds half floats).
TEST(Irradiance, ASkyBrighterThanHalfFloatsKeepsItsEnergy) {
    const double k = 1e6, ev = -20.0, exposed = k * std::exp2(ev);
    const glm::dvec3 a(1.0, 0.8, 0.6), b(0.5, 0.3, 0.2), c(0.4, 0.3, 0.3);
    const fs::path sky = test::scratchDir("irradiance-bright") / "sky.exr";
    writeSky(sky, [&](const glm::dvec3& d) { return k * (a + b * d.y + c * (d.x * d.x - d.z * d.z)); });
    const Samples samples = sphereSamples(192);
    std::vector<glm::dvec3> exact;
    for (const glm::dvec3& n : samples.normals)
        exact.push_back(exposed * (a + (2.0 / 3.0) * b * n.y + 0.25 * c * (n.x * n.x - n.z * n.z)));
    for (scene::IrradianceSource source :
         {scene::IrradianceSource::Cube, scene::IrradianceSource::Cube, scene::IrradianceSource::Sh9}) {
        const test::Rendered r = renderSphere(sky, source, float(ev));
        ASSERT_FALSE(r.hdr.empty());
        const double worst = worstError(r, samples, exact);
        const char* name = source == scene::IrradianceSource::Sh9 ? "sh9" : "cube";
        std::printf("sky of 1e6 at -20 EV, %s: worst relative error %.4f\n", name, worst);
        EXPECT_LT(worst, 0.01) << name;
        // The corner sees the sky straight behind the sphere, d = -z: a - c.
        for (uint32_t ch = 0; ch < 3; ++ch) {
            const double sky0 = exposed * (a[ch] - c[ch]);
            EXPECT_NEAR(r.hdr.at(1, 1, ch), sky0, 0.01 * sky0) << name << " channel " << ch;
        }
    }
}

TEST(Irradiance, Sh9FollowsTheBandLimitAndTheCubeTheExactIrradiance) {
    // A bright lobe towards +Y (and a little +X): far from band-limited.
    const glm::dvec3 lobe = glm::normalize(glm::dvec3(0.3, 1.0, 0.0));
    const fs::path sky = test::scratchDir("irradiance-lobe") / "sky.exr";
    const reference::EquirectImage env = writeSky(sky, [&](const glm::dvec3& d) {
        const double k = std::max(0.0, glm::dot(d, lobe));
        return glm::dvec3(0.2, 0.25, 0.3) + glm::dvec3(10.0, 8.5, 7.0) * std::pow(k, 32.0);
    });
    const Samples samples = sphereSamples(192);
    const reference::SH9 sh = reference::referenceSH9(env);
    std::vector<glm::dvec3> bandLimited;
    for (const glm::dvec3& n : samples.normals) bandLimited.push_back(reference::evalSH9(sh, n));
    const std::vector<glm::dvec3> exact = reference::referenceIrradianceBatch(env, samples.normals);

    const test::Rendered withSh = renderSphere(sky, scene::IrradianceSource::Sh9);
    const test::Rendered withCube = renderSphere(sky, scene::IrradianceSource::Cube);
    ASSERT_FALSE(withSh.hdr.empty());
    ASSERT_FALSE(withCube.hdr.empty());
    const double shToSh = worstError(withSh, samples, bandLimited), shToExact = worstError(withSh, samples, exact);
    const double cubeToExact = worstError(withCube, samples, exact), cubeToSh = worstError(withCube, samples, bandLimited);
    std::printf("lobe sky: sh9 render against SH9 %.4f, against E %.4f; cube render against E %.4f, against SH9 %.4f\n",
                shToSh, shToExact, cubeToExact, cubeToSh);
    EXPECT_LT(shToSh, 0.01);
    EXPECT_LT(cubeToExact, 0.01);
    // The sky is discriminating: each render is far from the other source's reference.
    EXPECT_GT(shToExact, 0.05);
    EXPECT_GT(cubeToSh, 0.05);
}

}  // namespace
}  // namespace prism
