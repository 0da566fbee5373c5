// The renderer against closed-form answers: the white furnace (energy conservation with multiple-scattering
// compensation), a Lambertian sphere under a directional light, inverse-square falloff of a point light, and
// the camera conventions (a marker lands on the pixel the projection maths predicts).
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "render_fixture.h"
#include "scene/camera.h"
#include "scene/procedural.h"

namespace prism {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// Pixels whose 3x3 neighbourhood is entirely covered (alpha 1): interior of the silhouettes.
bool interior(const image::Image& img, uint32_t x, uint32_t y) {
    if (x == 0 || y == 0 || x + 1 >= img.width || y + 1 >= img.height) return false;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            if (img.at(x + dx, y + dy, 3) < 0.999f) return false;
    return true;
}

// White furnace: base colour 1 under a uniform environment of radiance 1, no lights, no tone mapping: a sphere
// of any roughness, metal or dielectric, reflects exactly what it receives, so every pixel is 1 (2% allowed).
TEST(Analytic, WhiteFurnace) {
    const float roughness[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f};
    scene::Scene s = test::blankScene(640, 256);
    s.environment.uniform = glm::vec3(1);
    for (int metal = 0; metal < 2; ++metal)
        for (int i = 0; i < 5; ++i) {
            scene::Material m;
            m.baseColorFactor = glm::vec4(1);
            m.metallicFactor = float(metal);
            m.roughnessFactor = roughness[i];
            scene::Model sphere = scene::makeSphere(0.45f, 64, m);
            scene::appendModel(s.model, std::move(sphere),
                               glm::translate(glm::mat4(1), glm::vec3(float(i) - 2.0f, metal ? -0.5f : 0.5f, 0)));
        }
    s.camera = test::frontOrtho(1.0f, 5);
    test::Rendered r = test::renderScene(s);
    ASSERT_FALSE(r.hdr.empty());
    size_t count = 0, bad = 0;
    float worst = 0;
    for (uint32_t y = 0; y < r.hdr.height; ++y)
        for (uint32_t x = 0; x < r.hdr.width; ++x) {
            if (!interior(r.hdr, x, y)) continue;
            ++count;
            for (int c = 0; c < 3; ++c) {
                const float err = std::abs(r.hdr.at(x, y, c) - 1.0f);
                worst = std::max(worst, err);
                if (err > 0.02f) ++bad;
            }
        }
    EXPECT_GT(count, 20000u);  // ten spheres of ~50 px radius
    EXPECT_EQ(bad, 0u) << "worst |L - 1| = " << worst;
    std::printf("white furnace: %zu pixels, worst |L - 1| = %.4f\n", count, worst);
}

// A Lambertian sphere (KHR_materials_specular factor 0 removes the specular lobe) under one directional light
// seen by an orthographic camera: at pixel (x, y) the normal is known in closed form, and the radiance must be
// albedo / pi * E * max(0, n.l).
TEST(Analytic, LambertianSphereUnderDirectionalLight) {
    scene::Scene s = test::blankScene(256, 256);
    scene::Material m;
    m.baseColorFactor = glm::vec4(0.6f, 0.5f, 0.4f, 1);
    m.metallicFactor = 0;
    m.roughnessFactor = 0.5f;
    m.specularFactor = 0;
    const float radius = 0.9f;
    scene::appendModel(s.model, scene::makeSphere(radius, 256, m), glm::mat4(1));
    scene::Light light;
    light.type = scene::LightType::Directional;
    light.direction = glm::normalize(glm::vec3(-0.4f, -0.5f, -0.75f));
    light.intensity = 3.0f;
    s.model.lights.push_back(light);
    s.camera = test::frontOrtho(1.0f, 5);
    test::Rendered r = test::renderScene(s);
    ASSERT_FALSE(r.hdr.empty());
    const glm::vec3 l = -light.direction;
    size_t checked = 0;
    float worst = 0;
    for (uint32_t y = 8; y < 256; y += 7)
        for (uint32_t x = 8; x < 256; x += 7) {
            // Pixel centre in world units (ortho: ymag 1 maps rows to y in [1, -1]).
            const float wx = ((float(x) + 0.5f) / 128.0f - 1.0f), wy = 1.0f - (float(y) + 0.5f) / 128.0f;
            const float rr = (wx * wx + wy * wy) / (radius * radius);
            if (rr > 0.9f) continue;  // keep away from the silhouette (faceting, coverage)
            const glm::vec3 n(wx / radius, wy / radius, std::sqrt(1.0f - rr));
            const float nl = std::max(0.0f, glm::dot(n, l));
            for (int c = 0; c < 3; ++c) {
                const float expected = m.baseColorFactor[c] / kPi * light.intensity * nl;
                const float got = r.hdr.at(x, y, c);
                const float err = std::abs(got - expected);
                worst = std::max(worst, err);
                EXPECT_NEAR(got, expected, 0.01f * expected + 2e-3f) << "pixel " << x << "," << y << " channel " << c;
            }
            ++checked;
        }
    EXPECT_GT(checked, 500u);
    std::printf("lambert: %zu pixels, worst abs error %.5f\n", checked, worst);
}

// KHR_materials_specular: the diffuse lobe is weighted by 1 - max_value(F) of the dielectric Fresnel, not by
// 1 - F per channel (the extension's normative text, "to avoid inverse colors"). A sphere with a cyan specular
// colour (F0 = 0.25 * [0.2, 1, 1] at IOR 3), rendered with a white and a black base colour: the difference of
// the two is the diffuse lobe alone, (1 - max(F(v.h))) E n.l / pi in every channel, under a directional light
// seen by an orthographic camera (v = +Z); and grey under a uniform environment. Per channel, its red had been
// 26% too bright at normal incidence.
TEST(Analytic, AColouredSpecularWeightsTheDiffuseByTheLargestFresnel) {
    auto render = [](float base, bool sun) {
        scene::Scene s = test::blankScene(192, 192);
        scene::Material m;
        m.baseColorFactor = glm::vec4(glm::vec3(base), 1);
        m.metallicFactor = 0;
        m.roughnessFactor = 0.5f;
        m.ior = 3.0f;
        m.specularColorFactor = glm::vec3(0.2f, 1.0f, 1.0f);
        scene::appendModel(s.model, scene::makeSphere(0.9f, 192, m), glm::mat4(1));
        if (sun) {
            scene::Light light;
            light.type = scene::LightType::Directional;
            light.direction = glm::normalize(glm::vec3(-0.4f, -0.5f, -0.75f));
            light.intensity = kPi;
            s.model.lights.push_back(light);
        } else {
            s.environment.uniform = glm::vec3(1);
        }
        s.camera = test::frontOrtho(1.0f, 5);
        return test::renderScene(s);
    };
    const test::Rendered white = render(1, true), black = render(0, true);
    ASSERT_FALSE(white.hdr.empty());
    ASSERT_FALSE(black.hdr.empty());
    const glm::vec3 l = glm::normalize(glm::vec3(0.4f, 0.5f, 0.75f)), v(0, 0, 1), h = glm::normalize(l + v);
    const float w = std::pow(1.0f - glm::dot(v, h), 5.0f);
    float fmax = 0;
    for (float f0 : {0.05f, 0.25f, 0.25f}) fmax = std::max(fmax, f0 + (1 - f0) * w);
    size_t checked = 0;
    for (uint32_t y = 6; y < 192; y += 5)
        for (uint32_t x = 6; x < 192; x += 5) {
            const float wx = (float(x) + 0.5f) / 96.0f - 1.0f, wy = 1.0f - (float(y) + 0.5f) / 96.0f;
            const float rr = (wx * wx + wy * wy) / (0.9f * 0.9f);
            if (rr > 0.9f) continue;
            const glm::vec3 n(wx / 0.9f, wy / 0.9f, std::sqrt(1.0f - rr));
            const float expected = (1 - fmax) * std::max(0.0f, glm::dot(n, l));
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(white.hdr.at(x, y, c) - black.hdr.at(x, y, c), expected, 0.01f * expected + 2e-3f)
                    << "pixel " << x << "," << y << " channel " << c;
            ++checked;
        }
    EXPECT_GT(checked, 700u);
    // Image-based lighting: the diffuse difference is grey, within what the multiple-scattering term's colour
    // adds (< 1%); per channel, red had been ~12% above green.
    const test::Rendered iblWhite = render(1, false), iblBlack = render(0, false);
    for (uint32_t y = 40; y < 152; y += 16)
        for (uint32_t x = 40; x < 152; x += 16) {
            const float r = iblWhite.hdr.at(x, y, 0) - iblBlack.hdr.at(x, y, 0);
            const float g = iblWhite.hdr.at(x, y, 1) - iblBlack.hdr.at(x, y, 1);
            EXPECT_GT(g, 0.5f) << x << "," << y;
            EXPECT_NEAR(r, g, 0.015f * g) << "pixel " << x << "," << y;
        }
}

// Exposure is applied where radiance is shaded, before the half-float targets (whose largest value is 65504):
// a sun of 3e6 lux on the sphere (radiance up to ~5.7e5) and a background colour of 2e5, at -10 EV, come out
// at 1/1024 of their radiance. Applied after the targets, as before, they had turned into Inf (EXR) and NaN
// (black PNG pixels).
TEST(Analytic, ExposureComesBeforeTheHalfFloatTargets) {
    scene::Scene s = test::blankScene(128, 128);
    scene::Material m;
    m.baseColorFactor = glm::vec4(0.6f, 0.5f, 0.4f, 1);
    m.metallicFactor = 0;
    m.specularFactor = 0;
    scene::appendModel(s.model, scene::makeSphere(0.9f, 128, m), glm::mat4(1));
    scene::Light light;
    light.type = scene::LightType::Directional;
    light.direction = glm::vec3(0, 0, -1);  // head-on: n.l = n.z
    light.intensity = 3e6f;
    s.model.lights.push_back(light);
    s.environment.background = scene::BackgroundKind::Color;
    s.environment.backgroundColor = glm::vec3(2e5f);
    s.render.exposure = -10;
    s.camera = test::frontOrtho(1.0f, 5);
    test::Rendered r = test::renderScene(s);
    ASSERT_FALSE(r.hdr.empty());
    const float scale = 1.0f / 1024.0f;
    for (int c = 0; c < 3; ++c) {
        // The centre pixel (n.z ~ 1) and a corner (background only).
        const float centre = m.baseColorFactor[c] / kPi * light.intensity * scale;
        EXPECT_NEAR(r.hdr.at(64, 64, c), centre, 0.01f * centre) << "channel " << c;
        EXPECT_NEAR(r.hdr.at(2, 2, c), 2e5f * scale, 0.002f * 2e5f * scale) << "channel " << c;
    }
    // The tone-mapped image: the background's 195 is white, not the NaN black of an overflowed target.
    test::Rendered ldr = test::renderScene(s, true);
    ASSERT_FALSE(ldr.ldr.empty());
    EXPECT_GT(ldr.ldr.at(2, 2, 0), 0.99f);
    EXPECT_GT(ldr.ldr.at(64, 64, 0), 0.99f);
}

// Float radiance targets (prism-render --exr-float) keep float precision and range on both shading paths: an
// unlit square of colours that half float rounds (0.3333333 to 0.33325, 1234.5678 to 1235) or cannot hold
// (1e6), in front of a background of 3e5, comes back to float's precision. The half targets round them, which
// is what makes the check able to fail.
TEST(Analytic, FloatTargetsKeepFloatPrecision) {
    scene::Scene s = test::blankScene(32, 32);
    s.render.msaa = 4;
    scene::Material m;
    m.unlit = true;
    m.baseColorFactor = glm::vec4(0.3333333f, 1234.5678f, 1e6f, 1);
    // makePlane faces +Y; turn it to face the camera on +Z. Half the frame's height: the square is 16x16 pixels.
    scene::appendModel(s.model, scene::makePlane(1.0f, m),
                       glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0)));
    s.environment.background = scene::BackgroundKind::Color;
    s.environment.backgroundColor = glm::vec3(3e5f, 0.1f, 7.654321f);
    s.camera = test::frontOrtho(1.0f);
    for (auto path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
        passes::RenderOptions o;
        o.path = path;
        const char* name = path == passes::ShadingPath::Forward ? "forward" : "visibility";
        const test::Rendered f = test::renderScene(s, false, o, {}, true, passes::HdrTargets::Float);
        ASSERT_FALSE(f.hdr.empty()) << name;
        EXPECT_EQ(f.output.visibility, path == passes::ShadingPath::Visibility) << name;
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(f.hdr.at(16, 16, c), m.baseColorFactor[c], 1e-6f * m.baseColorFactor[c]) << name << " " << c;
            EXPECT_NEAR(f.hdr.at(1, 1, c), s.environment.backgroundColor[c], 1e-6f * s.environment.backgroundColor[c])
                << name << " " << c;
        }
        const test::Rendered h = test::renderScene(s, false, o);
        ASSERT_FALSE(h.hdr.empty()) << name;
        EXPECT_GT(std::abs(h.hdr.at(16, 16, 0) - 0.3333333f), 1e-5f) << name << ": half targets did not round";
        EXPECT_EQ(h.hdr.at(16, 16, 2), 65504.0f) << name;
        EXPECT_EQ(h.hdr.at(1, 1, 0), 65504.0f) << name;
    }
}

// A point light in front of a Lambertian wall: the irradiance at the foot of the perpendicular is I / d^2.
TEST(Analytic, PointLightInverseSquare) {
    for (float d : {1.0f, 2.0f, 4.0f}) {
        scene::Scene s = test::blankScene(64, 64);
        scene::Material m;
        m.baseColorFactor = glm::vec4(0.8f, 0.8f, 0.8f, 1);
        m.metallicFactor = 0;
        m.specularFactor = 0;
        // makePlane faces +Y; turn it to face +Z.
        scene::appendModel(s.model, scene::makePlane(40.0f, m),
                           glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0)));
        scene::Light light;
        light.type = scene::LightType::Point;
        light.position = glm::vec3(0, 0, d);
        light.intensity = 10.0f;
        s.model.lights.push_back(light);
        s.camera = test::frontOrtho(0.05f, 10);
        test::Rendered r = test::renderScene(s);
        ASSERT_FALSE(r.hdr.empty());
        // Centre pixels: distance d (to within the patch's 0.05 / d relative offset, < 0.2%).
        const float got = 0.25f * (r.hdr.at(31, 31, 0) + r.hdr.at(32, 31, 0) + r.hdr.at(31, 32, 0) + r.hdr.at(32, 32, 0));
        const float expected = 0.8f / kPi * light.intensity / (d * d);
        EXPECT_NEAR(got, expected, 0.005f * expected) << "distance " << d;
    }
}

// The sky depends on the view direction alone: a camera far from the origin with the smallest near plane the
// scene file allows sees the same background as one at the origin with an ordinary near plane. (Rebuilt from a
// point 1000 near planes in front of the eye, the ray had lost its direction to float rounding: at 4000 units
// with near 1e-6 the background was a mosaic.)
TEST(Analytic, TheSkyDependsOnTheViewDirectionAlone) {
    const glm::vec3 dir = glm::normalize(glm::vec3(-1.0f, 0.3f, -0.6f));
    test::Rendered r[2];
    for (int k = 0; k < 2; ++k) {
        scene::Scene s = test::blankScene(160, 100);
        s.environment.source = scene::EnvironmentSource::Procedural;
        s.environment.background = scene::BackgroundKind::Skybox;
        s.camera = scene::lookAtCamera(glm::vec3(0), dir);
        if (k == 1) {  // the same rotation, moved away
            s.camera.world[3] = glm::vec4(4000.0f, 30.0f, -2500.0f, 1.0f);
            s.camera.znear = 1e-6f;
        }
        r[k] = test::renderScene(s);
        ASSERT_FALSE(r[k].hdr.empty());
    }
    float worst = 0.0f;
    for (size_t i = 0; i < r[0].hdr.pixels.size(); ++i) {
        const float a = r[0].hdr.pixels[i], b = r[1].hdr.pixels[i];
        worst = std::max(worst, std::abs(a - b) / std::max(std::abs(a), 1e-3f));
    }
    EXPECT_LE(worst, 2e-3f);
}

// Camera conventions end to end: small emissive markers at known world points land where projectToPixel says,
// for an orbit camera (perspective) and a lookAt camera.
TEST(Analytic, MarkersLandWhereTheProjectionSays) {
    const glm::vec3 points[] = {{0, 0, 0}, {1, 0.5f, 0}, {-1, -0.5f, 0.5f}, {0.3f, 1.0f, -1.0f}};
    const scene::Camera cams[] = {scene::orbitCamera({0, 0, 0}, 30.0f, 70.0f, 6.0f),
                                  scene::lookAtCamera({2, 1, 5}, {0, 0, 0})};
    for (const scene::Camera& cam : cams) {
        scene::Scene s = test::blankScene(320, 200);
        s.camera = cam;
        scene::Material m;
        m.unlit = true;
        for (const glm::vec3& p : points)
            scene::appendModel(s.model, scene::makeSphere(0.05f, 16, m), glm::translate(glm::mat4(1), p));
        // One marker at a time would need many renders: instead find each marker's blob near its prediction.
        test::Rendered r = test::renderScene(s);
        ASSERT_FALSE(r.hdr.empty());
        for (const glm::vec3& p : points) {
            const scene::PixelPoint pp = scene::projectToPixel(cam, p, 320, 200);
            ASSERT_TRUE(pp.inFront);
            double sx = 0, sy = 0, sw = 0;
            for (int y = int(pp.pixel.y) - 12; y <= int(pp.pixel.y) + 12; ++y)
                for (int x = int(pp.pixel.x) - 12; x <= int(pp.pixel.x) + 12; ++x) {
                    if (x < 0 || y < 0 || x >= 320 || y >= 200) continue;
                    const float a = r.hdr.at(uint32_t(x), uint32_t(y), 3);
                    sx += a * (x + 0.5);
                    sy += a * (y + 0.5);
                    sw += a;
                }
            ASSERT_GT(sw, 3.0) << "no marker near the predicted pixel " << pp.pixel.x << "," << pp.pixel.y;
            EXPECT_NEAR(sx / sw, pp.pixel.x, 0.75) << "marker " << p.x << "," << p.y << "," << p.z;
            EXPECT_NEAR(sy / sw, pp.pixel.y, 0.75) << "marker " << p.x << "," << p.y << "," << p.z;
        }
    }
}

}  // namespace
}  // namespace prism
