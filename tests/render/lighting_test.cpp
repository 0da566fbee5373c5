// Lights, shadows and alpha modes against what they must produce: a blocker's shadow is dark where the
// geometry says and lit (to the analytic value) outside it, for a directional and a spot light; the spot cone
// and the KHR range window follow their formulas; BLEND layers composite in depth order whatever the model
// order; MASK cuts at the cutoff; a draw outside the view is not drawn but shadows what is in it.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "passes/frame_data.h"
#include "render_fixture.h"
#include "scene/camera.h"
#include "scene/procedural.h"

namespace prism {
namespace {

constexpr float kPi = 3.14159265358979323846f;

scene::Material lambert(float albedo) {
    scene::Material m;
    m.baseColorFactor = glm::vec4(albedo, albedo, albedo, 1);
    m.metallicFactor = 0;
    m.specularFactor = 0;  // no specular lobe: the radiance is albedo / pi * E * n.l exactly
    return m;
}

// Top-down orthographic view of the y = 0 floor: pixel (x, y) sees world (x, -z) linearly.
scene::Camera topDown(float halfSize) {
    scene::Camera c = scene::lookAtCamera({0, 10, 0}, {0, 0, 0}, {0, 0, -1});
    c.projection = scene::Projection::Orthographic;
    c.ymag = halfSize;
    c.znear = 0.1f;
    c.zfar = 50.0f;
    return c;
}

glm::vec2 floorPixel(const scene::Camera& cam, glm::vec3 p, uint32_t size) {
    return scene::projectToPixel(cam, p, size, size).pixel;
}

float redAt(const image::Image& img, glm::vec2 px) { return img.at(uint32_t(px.x), uint32_t(px.y), 0); }

TEST(Shadows, DirectionalBlockerCastsItsShadowWhereTheLightSays) {
    scene::Scene s = test::blankScene(256, 256);
    scene::appendModel(s.model, scene::makePlane(8.0f, lambert(0.5f)), glm::mat4(1));
    // A sphere of radius 0.5 centred 1.5 above the floor; the light comes straight down at 45 degrees in x.
    const glm::vec3 centre(0, 1.5f, 0);
    scene::appendModel(s.model, scene::makeSphere(0.5f, 48, lambert(0.5f)), glm::translate(glm::mat4(1), centre));
    scene::Light light;
    light.type = scene::LightType::Directional;
    light.direction = glm::normalize(glm::vec3(1, -1, 0));
    light.intensity = 2.0f;
    light.castShadows = true;
    s.model.lights.push_back(light);
    s.camera = topDown(4.0f);
    test::Rendered r = test::renderScene(s);
    ASSERT_FALSE(r.hdr.empty());
    const float lit = 0.5f / kPi * light.intensity * std::sqrt(0.5f);  // n.l = cos 45
    // The shadow of the centre lands 1.5 along +x; far points are lit (outside the sphere's silhouette seen
    // from above, which covers |x|, |z| < 0.5).
    const glm::vec2 inShadow = floorPixel(s.camera, {1.5f, 0, 0}, 256);
    const glm::vec2 litA = floorPixel(s.camera, {-2.5f, 0, 0}, 256);
    const glm::vec2 litB = floorPixel(s.camera, {1.5f, 0, 2.0f}, 256);
    const glm::vec2 edgeOut = floorPixel(s.camera, {1.5f, 0, 0.85f}, 256);  // beyond the penumbra (radius 0.5)
    EXPECT_LT(redAt(r.hdr, inShadow), 0.02f * lit) << "no shadow under the blocker";
    EXPECT_NEAR(redAt(r.hdr, litA), lit, 0.01f * lit) << "acne or a shadow where there is no blocker";
    EXPECT_NEAR(redAt(r.hdr, litB), lit, 0.01f * lit);
    EXPECT_NEAR(redAt(r.hdr, edgeOut), lit, 0.02f * lit) << "the shadow is wider than the blocker";
    // No peter-panning: the floor right at the blocker's contact-free shadow centre line stays dark from the
    // shadow's near edge (x = 1.5 - 0.5/cos45 ... ) inward; check a point 0.4 inside the near edge.
    const glm::vec2 nearEdgeInside = floorPixel(s.camera, {1.5f - 0.5f * std::sqrt(2.0f) + 0.15f, 0, 0}, 256);
    EXPECT_LT(redAt(r.hdr, nearEdgeInside), 0.1f * lit);
}

// A draw outside the camera's view is left out of the camera's passes, on both shading paths, but still casts
// its shadow into the view; a view with nothing in it draws nothing and shows the background.
TEST(Culling, DrawsOutsideTheViewAreSkippedYetCastTheirShadows) {
    scene::Scene s = test::blankScene(128, 128);
    scene::appendModel(s.model, scene::makePlane(8.0f, lambert(0.5f)), glm::mat4(1));
    // The blocker spans x in [-2.5, -1.5], outside the view's |x| < 1; the light at 45 degrees in x puts its
    // shadow's centre at x = 0, the image's centre.
    scene::appendModel(s.model, scene::makeSphere(0.5f, 24, lambert(0.5f)), glm::translate(glm::mat4(1), {-2, 2, 0}));
    scene::Light light = test::shadowedSun({1, -1, 0}, 2.0f);
    s.model.lights.push_back(light);
    s.camera = topDown(1.0f);
    const float lit = 0.5f / kPi * light.intensity * std::sqrt(0.5f);
    for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
        passes::RenderOptions ro;
        ro.path = path;
        test::Rendered r = test::renderScene(s, false, ro);
        ASSERT_FALSE(r.hdr.empty());
        EXPECT_EQ(r.output.drawCalls, 1u) << "the blocker outside the view was drawn";
        EXPECT_LT(redAt(r.hdr, floorPixel(s.camera, {0, 0, 0}, 128)), 0.02f * lit) << "its shadow is missing";
        EXPECT_NEAR(redAt(r.hdr, floorPixel(s.camera, {0, 0, 0.9f}, 128)), lit, 0.01f * lit);
        // The wireframe overlay draws what the camera's passes drew: the floor once more.
        ro.wireframe = true;
        test::Rendered w = test::renderScene(s, false, ro);
        ASSERT_FALSE(w.hdr.empty());
        EXPECT_EQ(w.output.drawCalls, 2u) << "the overlay drew the blocker outside the view";
    }
    // Nothing in view: the camera looks up, away from both.
    s.camera = scene::lookAtCamera({0, 10, 0}, {0, 20, 0}, {0, 0, -1});
    for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
        passes::RenderOptions ro;
        ro.path = path;
        test::Rendered r = test::renderScene(s, false, ro);
        ASSERT_FALSE(r.hdr.empty());
        EXPECT_EQ(r.output.drawCalls, 0u);
        float maxAlpha = 0;
        for (uint32_t y = 0; y < 128; ++y)
            for (uint32_t x = 0; x < 128; ++x) maxAlpha = std::max(maxAlpha, r.hdr.at(x, y, 3));
        EXPECT_EQ(maxAlpha, 0.0f) << "geometry in an image of the transparent background alone";
    }
}

TEST(Shadows, SpotLightConeAndBlocker) {
    scene::Scene s = test::blankScene(256, 256);
    scene::appendModel(s.model, scene::makePlane(8.0f, lambert(0.8f)), glm::mat4(1));
    scene::appendModel(s.model, scene::makeCube(0.4f, lambert(0.8f)),
                       glm::translate(glm::mat4(1), glm::vec3(1.0f, 1.0f, 0)));
    scene::Light spot;
    spot.type = scene::LightType::Spot;
    spot.position = glm::vec3(0, 2, 0);
    spot.direction = glm::vec3(0, -1, 0);
    spot.intensity = 20.0f;
    spot.innerConeAngle = glm::radians(30.0f);
    spot.outerConeAngle = glm::radians(50.0f);
    spot.castShadows = true;
    s.model.lights.push_back(spot);
    s.camera = topDown(4.0f);
    test::Rendered r = test::renderScene(s);
    ASSERT_FALSE(r.hdr.empty());
    // Irradiance on the floor at (x, 0, z) from the spot: I cos(theta) / d^2 times the KHR cone factor.
    auto expected = [&](glm::vec3 p) {
        const glm::vec3 toLight = spot.position - p;
        const float d = glm::length(toLight);
        const glm::vec3 l = toLight / d;
        const float cd = glm::dot(spot.direction, -l);
        const float scale = 1.0f / (std::cos(spot.innerConeAngle) - std::cos(spot.outerConeAngle));
        const float a = std::clamp(cd * scale - std::cos(spot.outerConeAngle) * scale, 0.0f, 1.0f);
        return 0.8f / kPi * spot.intensity * a * a * l.y / (d * d);
    };
    for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(0, 0, 0.8f), glm::vec3(-1.0f, 0, 0), glm::vec3(-1.5f, 0, -1.0f),
                        glm::vec3(0, 0, -2.2f), glm::vec3(-3.0f, 0, 0)}) {
        // Compare at the centre of the pixel that holds p (the cone's falloff is steep: half a pixel matters).
        const glm::vec2 px = glm::floor(floorPixel(s.camera, p, 256)) + 0.5f;
        const glm::vec3 q((px.x / 128.0f - 1.0f) * 4.0f, 0, (px.y / 128.0f - 1.0f) * 4.0f);
        ASSERT_NEAR(glm::distance(floorPixel(s.camera, q, 256), px), 0.0f, 1e-3f);  // the inverse mapping is right
        const float e = expected(q);
        EXPECT_NEAR(redAt(r.hdr, px), e, 0.01f * e + 1e-4f) << p.x << "," << p.z;
    }
    // The cube (top at y = 1.2, x in 0.8..1.2) shadows the floor beyond it, along the ray from the light: the
    // point under the cube's centre projects to x = 1.0 * 2 / (2 - 1.0) = 2.0 for the cube centre height 1.
    const glm::vec3 shadowed(2.0f, 0, 0);
    EXPECT_GT(expected(shadowed), 0.02f);
    EXPECT_LT(redAt(r.hdr, floorPixel(s.camera, shadowed, 256)), 0.05f * expected(shadowed));
}

// Casters past the shadow-map array: one warning naming every light left without a shadow (it had been a line
// each), and the first PRISM_MAX_SHADOWS keep theirs.
TEST(Shadows, CastersPastTheLimitShareOneWarning) {
    scene::Scene s = test::blankScene(64, 64);
    s.model = scene::makeSphere(0.5f, 16);
    for (int i = 0; i < PRISM_MAX_SHADOWS + 3; ++i) {
        scene::Light sun = test::shadowedSun({-0.5f, -1.0f, -0.1f * float(i)});
        sun.name = "sun" + std::to_string(i);
        s.model.lights.push_back(sun);
    }
    s.camera = scene::lookAtCamera({0, 0, 3}, {0, 0, 0});
    passes::FrameOptions fo;
    fo.width = fo.height = 64;
    const passes::FrameData fd = passes::buildFrame(s, {}, fo);
    EXPECT_EQ(fd.shadows.size(), size_t(PRISM_MAX_SHADOWS));
    ASSERT_EQ(fd.warnings.size(), 1u);
    const std::string want = "more than " + std::to_string(PRISM_MAX_SHADOWS) + " shadow casters: lights 'sun" +
                             std::to_string(PRISM_MAX_SHADOWS) + "', 'sun" + std::to_string(PRISM_MAX_SHADOWS + 1) +
                             "', 'sun" + std::to_string(PRISM_MAX_SHADOWS + 2) + "' rendered without a shadow";
    EXPECT_EQ(fd.warnings[0], want);
}

// Lights past PRISM_MAX_LIGHTS are left out, named in one warning (it had given their count alone).
TEST(Lights, LightsPastTheLimitAreNamed) {
    scene::Scene s = test::blankScene(16, 16);
    s.model = scene::makeSphere(0.5f, 8);
    for (int i = 0; i < PRISM_MAX_LIGHTS + 2; ++i) {
        scene::Light l;
        l.type = scene::LightType::Point;
        l.name = "lamp" + std::to_string(i);
        s.model.lights.push_back(l);
    }
    s.camera = scene::lookAtCamera({0, 0, 3}, {0, 0, 0});
    passes::FrameOptions fo;
    fo.width = fo.height = 16;
    const passes::FrameData fd = passes::buildFrame(s, {}, fo);
    EXPECT_EQ(fd.frame.counts.x, uint32_t(PRISM_MAX_LIGHTS));
    ASSERT_EQ(fd.warnings.size(), 1u);
    EXPECT_EQ(fd.warnings[0], std::to_string(PRISM_MAX_LIGHTS + 2) + " lights: only the first " +
                                  std::to_string(PRISM_MAX_LIGHTS) + " are rendered; left out: 'lamp" +
                                  std::to_string(PRISM_MAX_LIGHTS) + "', 'lamp" + std::to_string(PRISM_MAX_LIGHTS + 1) +
                                  "'");
}

TEST(Lights, RangeWindowFollowsTheKhrFormula) {
    for (float range : {0.0f, 3.0f}) {
        scene::Scene s = test::blankScene(64, 64);
        scene::Material m = lambert(0.7f);
        scene::appendModel(s.model, scene::makePlane(40.0f, m),
                           glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0)));
        scene::Light light;
        light.type = scene::LightType::Point;
        light.position = glm::vec3(0, 0, 2.0f);
        light.intensity = 8.0f;
        light.range = range;
        s.model.lights.push_back(light);
        s.camera = test::frontOrtho(0.02f, 10);
        test::Rendered r = test::renderScene(s);
        ASSERT_FALSE(r.hdr.empty());
        const float d = 2.0f;
        // The extension's recommended window, not squared (it had been: 0.64 instead of 0.80 here).
        const float window = range > 0 ? std::clamp(1.0f - std::pow(d / range, 4.0f), 0.0f, 1.0f) : 1.0f;
        const float expected = 0.7f / kPi * light.intensity * window / (d * d);
        EXPECT_NEAR(r.hdr.at(32, 32, 0), expected, 0.005f * expected) << "range " << range;
    }
}

// A double-sided quad facing +Z with a constant normal map tilted 30 degrees: from behind, its shading normal is
// the front's reversed (glTF: back faces "must have their normals reversed"), what the same tilt built as
// geometry gives. It had been the front's mirrored in the surface plane (the tangent kept, the bitangent flipped
// twice), on both frames and both paths.
TEST(DoubleSided, BackFacesAreShadedWithTheFrontNormalReversed) {
    constexpr float kAlbedo = 0.7f, kE = 2.0f;
    scene::Model quad;
    {
        scene::Material m = lambert(kAlbedo);
        m.doubleSided = true;
        m.normal.texture = 0;
        quad = scene::makePlane(2.0f, m);
        scene::TextureImage im;
        im.name = "tilted";
        im.width = im.height = 4;
        const glm::vec3 tn(std::sin(glm::radians(30.0f)), 0.0f, std::cos(glm::radians(30.0f)));
        for (int i = 0; i < 16; ++i) {
            for (int c = 0; c < 3; ++c) im.rgba8.push_back(uint8_t(std::lround((tn[c] * 0.5f + 0.5f) * 255.0f)));
            im.rgba8.push_back(255);
        }
        im.usedAsLinear = true;
        quad.images.push_back(im);
        quad.samplers.push_back(scene::Sampler{});
        quad.textures.push_back(scene::Texture{0, 0});
    }
    auto view = [&](bool fromBehind, bool tangents, uint32_t debugView, passes::ShadingPath path, glm::vec3 toLight) {
        scene::Scene s = test::blankScene(32, 32);
        scene::Model m = quad;
        m.meshes[0].primitives[0].hasTangents &= tangents;
        // The plane faces +Y; turned to face +Z.
        scene::appendModel(s.model, std::move(m), glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0)));
        scene::Light sun;
        sun.direction = -toLight;
        sun.intensity = kE;
        s.model.lights.push_back(sun);
        s.camera = scene::lookAtCamera({0, 0, fromBehind ? -5.0f : 5.0f}, {0, 0, 0});
        s.camera.projection = scene::Projection::Orthographic;
        s.camera.ymag = 0.5f;
        s.camera.znear = 0.1f;
        s.camera.zfar = 20.0f;
        passes::RenderOptions ro;
        ro.debugView = debugView;
        ro.path = path;
        const test::Rendered r = test::renderScene(s, false, ro);
        EXPECT_FALSE(r.hdr.empty());
        return r.hdr.empty() ? glm::vec3(-9) : glm::vec3(r.hdr.at(16, 16, 0), r.hdr.at(16, 16, 1), r.hdr.at(16, 16, 2));
    };
    ASSERT_TRUE(quad.meshes[0].primitives[0].hasTangents);
    for (bool tangents : {true, false}) {
        const char* frame = tangents ? "tangents" : "derived frame";
        const glm::vec3 front = view(false, tangents, gpu::kDebugWorldNormal, passes::ShadingPath::Forward, {0, 0, 1});
        const glm::vec3 back = view(true, tangents, gpu::kDebugWorldNormal, passes::ShadingPath::Forward, {0, 0, 1});
        EXPECT_NEAR(front.z, std::cos(glm::radians(30.0f)), 0.01f) << frame << ": the map does not tilt the front";
        EXPECT_NEAR(glm::length(glm::vec2(front)), 0.5f, 0.01f) << frame;
        EXPECT_LT(glm::length(back + front), 0.01f) << frame << ": back " << back.x << " " << back.y << " " << back.z
                                                    << ", front " << front.x << " " << front.y << " " << front.z;
        // Lit along the reversed normal from behind: n.l = 1 (the mirrored normal had given 0.5).
        for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility}) {
            const float lit = view(true, tangents, gpu::kDebugNone, path, -front).r;
            EXPECT_NEAR(lit, kAlbedo / kPi * kE, 0.01f * kAlbedo / kPi * kE)
                << frame << (path == passes::ShadingPath::Forward ? ", forward" : ", visibility");
        }
    }
}

// A floor whose node scales its normal's axis to 0 is the same floor: lit as at scale 1 (the inverse transpose of
// a singular matrix had made its normals non-finite and the floor black), on both paths.
TEST(Transforms, AFlatNodeScaledToZeroAlongItsNormalIsLitAsUnscaled) {
    constexpr float kAlbedo = 0.7f, kE = 2.0f;
    for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility})
        for (float sy : {1.0f, 0.0f}) {
            scene::Scene s = test::blankScene(32, 32);
            scene::appendModel(s.model, scene::makePlane(4.0f, lambert(kAlbedo)),
                               glm::scale(glm::mat4(1), glm::vec3(1, sy, 1)));
            scene::Light sun;
            sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
            sun.intensity = kE;
            s.model.lights.push_back(sun);
            s.camera = topDown(1.0f);
            passes::RenderOptions ro;
            ro.path = path;
            const test::Rendered r = test::renderScene(s, false, ro);
            ASSERT_FALSE(r.hdr.empty());
            const float expected = kAlbedo / kPi * kE * -sun.direction.y;
            EXPECT_NEAR(r.hdr.at(16, 16, 0), expected, 0.005f * expected)
                << "scale y " << sy << (path == passes::ShadingPath::Forward ? ", forward" : ", visibility");
        }
}

// Two half-transparent quads, red in front of green: the result is red over green over black whichever comes
// first in the model (the renderer sorts BLEND draws back to front).
TEST(AlphaModes, BlendLayersCompositeInDepthOrder) {
    for (int order = 0; order < 2; ++order) {
        scene::Scene s = test::blankScene(32, 32);
        s.environment.uniform = glm::vec3(1);  // lit by a white environment; unlit materials ignore it anyway
        scene::Material red, green;
        red.unlit = green.unlit = true;
        red.alphaMode = green.alphaMode = scene::AlphaMode::Blend;
        red.baseColorFactor = glm::vec4(1, 0, 0, 0.5f);
        green.baseColorFactor = glm::vec4(0, 1, 0, 0.5f);
        const glm::mat4 face = glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0));
        scene::Model front = scene::makePlane(4.0f, red), back = scene::makePlane(4.0f, green);
        const glm::mat4 frontAt = glm::translate(glm::mat4(1), glm::vec3(0, 0, 1)) * face;
        const glm::mat4 backAt = face;
        if (order == 0) {
            scene::appendModel(s.model, std::move(front), frontAt);
            scene::appendModel(s.model, std::move(back), backAt);
        } else {
            scene::appendModel(s.model, std::move(back), backAt);
            scene::appendModel(s.model, std::move(front), frontAt);
        }
        s.camera = test::frontOrtho(1.0f, 5);
        test::Rendered r = test::renderScene(s);
        ASSERT_FALSE(r.hdr.empty());
        // Premultiplied: red 0.5 over green 0.5 over nothing = (0.5, 0.25, 0, alpha 0.75).
        EXPECT_NEAR(r.hdr.at(16, 16, 0), 0.5f, 2e-3f) << "order " << order;
        EXPECT_NEAR(r.hdr.at(16, 16, 1), 0.25f, 2e-3f) << "order " << order;
        EXPECT_NEAR(r.hdr.at(16, 16, 3), 0.75f, 2e-3f) << "order " << order;
    }
}

TEST(AlphaModes, MaskCutsAtTheCutoff) {
    for (float alpha : {0.4f, 0.6f}) {
        scene::Scene s = test::blankScene(16, 16);
        scene::Material m;
        m.unlit = true;
        m.alphaMode = scene::AlphaMode::Mask;
        m.alphaCutoff = 0.5f;
        m.baseColorFactor = glm::vec4(0.2f, 0.4f, 0.6f, alpha);
        scene::appendModel(s.model, scene::makePlane(4.0f, m),
                           glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0)));
        s.camera = test::frontOrtho(1.0f, 5);
        test::Rendered r = test::renderScene(s);
        ASSERT_FALSE(r.hdr.empty());
        if (alpha < 0.5f) {
            EXPECT_EQ(r.hdr.at(8, 8, 3), 0.0f) << "below the cutoff must be cut";
        } else {
            EXPECT_EQ(r.hdr.at(8, 8, 3), 1.0f) << "MASK is opaque above the cutoff";
            EXPECT_NEAR(r.hdr.at(8, 8, 2), 0.6f, 2e-3f);
        }
    }
}

}  // namespace
}  // namespace prism
