// The debug views and the wireframe overlay against what they must show: environment-only plus lights-only
// is the full shading; the world-normal view is the sphere's signed normals; the tangent-space normal view of a
// surface without a normal map is the flat normal; a transformed normal map gives the same world normal through
// generated tangents and through the frame from uv derivatives; the shadow view is the shadow test's visibility
// (0 under the blocker, 1 in the open); the wireframe changes only pixels on projected triangle edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "render_fixture.h"
#include "scene/camera.h"
#include "scene/procedural.h"
#include "scene/tangents.h"
#include "shared/frame.h"

namespace prism {
namespace {

scene::Scene litSpheres() {
    scene::Scene s = test::blankScene(192, 108);
    s.environment.uniform = glm::vec3(0.6f, 0.5f, 0.4f);
    scene::appendModel(s.model, scene::makeSphereGrid(2, 3, 1.2f, 0.5f, glm::vec4(0.9f, 0.7f, 0.4f, 1), 32),
                       glm::mat4(1));
    s.model.lights.push_back(test::shadowedSun(glm::vec3(-1, -1, -1)));
    s.camera = scene::frameBounds(s.model.bounds(), 192.0f / 108.0f);
    return s;
}

test::Rendered renderView(const scene::Scene& s, uint32_t view) {
    passes::RenderOptions ro;
    ro.debugView = view;
    return test::renderScene(s, false, ro);
}

TEST(DebugViews, EnvironmentOnlyPlusLightsOnlyIsTheFullShading) {
    const scene::Scene s = litSpheres();
    const test::Rendered full = renderView(s, gpu::kDebugNone);
    const test::Rendered ibl = renderView(s, gpu::kDebugIblOnly);
    const test::Rendered direct = renderView(s, gpu::kDebugDirectOnly);
    ASSERT_FALSE(full.hdr.empty() || ibl.hdr.empty() || direct.hdr.empty());
    double worst = 0, iblShare = 0, directShare = 0;
    size_t covered = 0;
    for (uint32_t y = 0; y < full.hdr.height; ++y)
        for (uint32_t x = 0; x < full.hdr.width; ++x) {
            if (full.hdr.at(x, y, 3) < 1.0f) continue;  // geometry only (the background is transparent)
            ++covered;
            for (uint32_t c = 0; c < 3; ++c) {
                const float f = full.hdr.at(x, y, c), a = ibl.hdr.at(x, y, c), b = direct.hdr.at(x, y, c);
                // The images are half floats: ~1e-3 relative each.
                worst = std::max(worst, double(std::abs(f - (a + b))) / std::max(1.0, double(f)));
                iblShare += a;
                directShare += b;
            }
        }
    ASSERT_GT(covered, 2000u);
    EXPECT_LT(worst, 4e-3) << "ibl-only + direct-only differs from the full shading";
    EXPECT_GT(iblShare, 0.1 * directShare) << "the environment contributes nothing in ibl-only";
    EXPECT_GT(directShare, 0.1 * iblShare) << "the light contributes nothing in direct-only";
}

TEST(DebugViews, WorldNormalsAreTheSignedNormalsOfTheSphere) {
    // A unit sphere seen along -Z through an orthographic camera: the pixel at world (x, y) shows the normal
    // (x, y, sqrt(1 - x^2 - y^2)). Its negative components had been clamped to 0 with radiance's floor (so were
    // the EXR layer N.X N.Y N.Z).
    constexpr uint32_t kSize = 128;
    constexpr float kYmag = 1.1f;
    scene::Scene s = test::blankScene(kSize, kSize);
    scene::appendModel(s.model, scene::makeSphere(1.0f, 96), glm::mat4(1));
    s.camera = test::frontOrtho(kYmag);
    const test::Rendered r = renderView(s, gpu::kDebugWorldNormal);
    ASSERT_FALSE(r.hdr.empty());
    size_t covered = 0;
    double worstDeg = 0;
    glm::vec3 lo(1), hi(-1);
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            const glm::vec2 p = (glm::vec2(x, y) + 0.5f) / float(kSize) * 2.0f - 1.0f;
            const glm::vec2 w(p.x * kYmag, -p.y * kYmag);
            if (glm::length(w) > 0.95f) continue;  // the silhouette's pixels are partly covered, or flat-faceted
            ASSERT_EQ(r.hdr.at(x, y, 3), 1.0f) << x << "," << y;
            ++covered;
            const glm::vec3 n(r.hdr.at(x, y, 0), r.hdr.at(x, y, 1), r.hdr.at(x, y, 2));
            const glm::vec3 truth(w, std::sqrt(1.0f - glm::dot(w, w)));
            EXPECT_NEAR(glm::length(n), 1.0f, 2e-3f) << x << "," << y;
            const double c = std::clamp(double(glm::dot(glm::normalize(n), truth)), -1.0, 1.0);
            worstDeg = std::max(worstDeg, std::acos(c) * 180.0 / 3.14159265358979);
            lo = glm::min(lo, n);
            hi = glm::max(hi, n);
        }
    EXPECT_GT(covered, 8000u);
    EXPECT_LT(worstDeg, 1.5);  // 96 segments: the interpolated normals of the facets, half-float texels
    EXPECT_LT(lo.x, -0.8f);
    EXPECT_LT(lo.y, -0.8f);
    EXPECT_GT(hi.x, 0.8f);
    EXPECT_GT(hi.y, 0.8f);
}

// With 4 samples the depth of a pixel on a silhouette is the mean over its covered samples of depths on the
// surface: a unit sphere 6 in front of the eye spans view depths 5 to 35/6 (its rim). The depth had been taken at
// the pixel centre, extrapolated past the rim off the triangle (6.45, beyond the sphere's centre).
TEST(DebugViews, DepthAtMsaaSilhouettesLiesOnTheSurface) {
    scene::Scene s = test::blankScene(160, 160);
    s.render.msaa = 4;
    scene::appendModel(s.model, scene::makeSphere(1.0f, 96), glm::mat4(1));
    s.camera = scene::lookAtCamera({0, 0, 6}, {0, 0, 0});
    s.camera.yfov = glm::radians(30.0f);
    const test::Rendered r = renderView(s, gpu::kDebugDepth);
    ASSERT_FALSE(r.hdr.empty());
    float lo = 1e30f, hi = 0;
    size_t edges = 0;
    for (uint32_t y = 0; y < r.hdr.height; ++y)
        for (uint32_t x = 0; x < r.hdr.width; ++x) {
            const float a = r.hdr.at(x, y, 3);
            if (a <= 0) continue;
            if (a < 1) ++edges;
            const float depth = r.hdr.at(x, y, 0) / a;
            lo = std::min(lo, depth);
            hi = std::max(hi, depth);
        }
    EXPECT_GT(edges, 100u);
    EXPECT_GT(lo, 5.0f - 0.01f);
    // The mesh's rim facets reach a ring (3.75 degrees of latitude) past the true rim: depth up to 5.898; half-float
    // texels are 1/256 apart at 4..8.
    EXPECT_LT(hi, 5.898f + 0.01f);
}

TEST(DebugViews, DataViewsShowTheirValuesWithoutExposureOrToneCurve) {
    // A base-colour view under ACES at +2 EV: the PNG holds the base colour, sRGB-encoded (it had been the
    // colour times 4 through ACES, 0.93 for 0.5).
    scene::Scene s = test::blankScene(64, 64);
    scene::Material m;
    m.baseColorFactor = {0.5f, 0.25f, 0.1f, 1};
    scene::appendModel(s.model, scene::makeSphere(1.0f, 32, m), glm::mat4(1));
    s.camera = test::frontOrtho(1.2f);
    s.render.tonemap = scene::ToneMapper::Aces;
    s.render.exposure = 2;
    passes::RenderOptions ro;
    ro.debugView = gpu::kDebugBaseColor;
    const test::Rendered r = test::renderScene(s, true, ro);
    ASSERT_FALSE(r.ldr.empty());
    auto srgb = [](float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; };
    for (uint32_t c = 0; c < 3; ++c)
        EXPECT_NEAR(r.ldr.at(32, 32, c), srgb(m.baseColorFactor[int(c)]), 1.0f / 255.0f) << "channel " << c;
    // The ibl-only view is an image of light: exposed and tone-mapped as the image is.
    s.environment.uniform = glm::vec3(0.2f);
    ro.debugView = gpu::kDebugIblOnly;
    const test::Rendered lit = test::renderScene(s, true, ro);
    ro.debugView = gpu::kDebugNone;
    const test::Rendered full = test::renderScene(s, true, ro);
    ASSERT_FALSE(lit.ldr.empty() || full.ldr.empty());
    EXPECT_NEAR(lit.ldr.at(32, 32, 0), full.ldr.at(32, 32, 0), 1.0f / 255.0f);
}

// A floor (y = -1) seen from the origin along -Z through a 60-degree camera: the lower edge of the view meets it
// at depth 1/tan(30 deg), and its far edge is at depth 500.
scene::Scene floorView() {
    scene::Scene s = test::blankScene(64, 64);
    scene::appendModel(s.model, scene::makePlane(1000.0f), glm::translate(glm::mat4(1), glm::vec3(0, -1, 0)));
    s.camera = scene::lookAtCamera({0, 0, 0}, {0, 0, -1});
    s.camera.yfov = glm::radians(60.0f);
    s.camera.znear = 0.1f;
    s.camera.zfar = 0;
    return s;
}

TEST(DebugViews, DepthRangeIsTheDepthOfTheBoundsInsideTheView) {
    passes::FrameOptions fo;
    fo.width = fo.height = 64;
    fo.debugView = gpu::kDebugDepth;
    scene::Scene s = floorView();
    glm::vec4 r = passes::buildFrame(s, {}, fo).frame.depthRange;
    EXPECT_NEAR(r.x, 1.0f / std::tan(glm::radians(30.0f)), 1e-4f);  // not the near plane: the floor's box holds the eye
    EXPECT_NEAR(r.y, 500.0f, 1e-2f);
    // A sphere wholly in view: its box's nearest and farthest faces.
    s.model = {};
    scene::appendModel(s.model, scene::makeSphere(0.5f, 16), glm::translate(glm::mat4(1), glm::vec3(0.3f, 0, -5)));
    r = passes::buildFrame(s, {}, fo).frame.depthRange;
    EXPECT_NEAR(r.x, 4.5f, 1e-4f);
    EXPECT_NEAR(r.y, 5.5f, 1e-4f);
    // Half of it cut by the view's left edge: the part inside.
    s.model = {};
    scene::appendModel(s.model, scene::makeSphere(0.5f, 16), glm::translate(glm::mat4(1), glm::vec3(-2.0f, 0, -3)));
    r = passes::buildFrame(s, {}, fo).frame.depthRange;  // the left plane x = -z tan(30 deg) enters the box at z = -3.46
    EXPECT_NEAR(r.x, (2.0f - 0.5f) / std::tan(glm::radians(30.0f)), 1e-3f);
    EXPECT_NEAR(r.y, 3.5f, 1e-4f);
}

TEST(DebugViews, DepthViewShowsTheVisibleDepthRangeAsGrey) {
    // The EXR keeps the view depth as it is; the display gets it as grey, white at the range's near end to black
    // at its far end by inverse depth. The view had been the raw depth, clamped: white beyond 1 scene unit.
    const scene::Scene s = floorView();
    passes::RenderOptions ro;
    ro.debugView = gpu::kDebugDepth;
    const test::Rendered r = test::renderScene(s, true, ro);
    ASSERT_FALSE(r.ldr.empty() || r.hdr.empty());
    const float z0 = 1.0f / std::tan(glm::radians(30.0f)), z1 = 500.0f;
    float lo = 1, hi = 0;
    size_t covered = 0;
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            if (y < 32) {  // above the horizon: nothing, transparent
                EXPECT_EQ(r.hdr.at(x, y, 3), 0.0f) << x << "," << y;
                EXPECT_EQ(r.ldr.at(x, y, 3), 0.0f) << x << "," << y;
                continue;
            }
            ++covered;
            ASSERT_EQ(r.hdr.at(x, y, 3), 1.0f) << x << "," << y;
            // The floor at pixel row y: a ray tan(30 deg) * (2 (y + 0.5) / 64 - 1) below the horizon.
            const float below = std::tan(glm::radians(30.0f)) * ((float(y) + 0.5f) / 32.0f - 1.0f);
            const float depth = r.hdr.at(x, y, 0);
            EXPECT_NEAR(depth, 1.0f / below, 2e-3f / below) << x << "," << y;  // half floats
            const float grey = std::clamp((1.0f / depth - 1.0f / z1) / (1.0f / z0 - 1.0f / z1), 0.0f, 1.0f);
            EXPECT_NEAR(r.ldr.at(x, y, 0), grey, 1.5f / 255.0f) << x << "," << y;
            lo = std::min(lo, r.ldr.at(x, y, 0));
            hi = std::max(hi, r.ldr.at(x, y, 0));
        }
    EXPECT_EQ(covered, 32u * 64u);
    EXPECT_GT(hi, 0.95f);  // the bottom row, nearly the range's near end
    EXPECT_LT(lo, 0.02f);  // the row at the horizon, depth 111
}

TEST(DebugViews, TangentNormalWithoutANormalMapIsFlat) {
    const test::Rendered r = renderView(litSpheres(), gpu::kDebugTangentNormal);
    ASSERT_FALSE(r.hdr.empty());
    size_t covered = 0;
    for (uint32_t y = 0; y < r.hdr.height; ++y)
        for (uint32_t x = 0; x < r.hdr.width; ++x) {
            if (r.hdr.at(x, y, 3) < 1.0f) continue;
            ++covered;
            ASSERT_NEAR(r.hdr.at(x, y, 0), 0.5f, 1e-3f) << x << "," << y;
            ASSERT_NEAR(r.hdr.at(x, y, 1), 0.5f, 1e-3f) << x << "," << y;
            ASSERT_NEAR(r.hdr.at(x, y, 2), 1.0f, 1e-3f) << x << "," << y;
        }
    EXPECT_GT(covered, 2000u);
}

// A quad facing +Z, u along +X and v down it (v = 1 - y, as glTF images run), with a constant tilted normal map
// whose normal texture KHR_texture_transform turns, as `transform` says; tangents generated as the importer
// does (scene/tangents.h, from the normal texture's coordinates) when `tangents`, else none (the shader's
// frame from uv derivatives).
scene::Scene tiltedNormalMapQuad(const scene::TextureTransform& transform, glm::u8vec3 texel, bool tangents) {
    scene::Scene s = test::blankScene(32, 32);
    scene::Primitive p;
    for (glm::vec2 xy : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        scene::Vertex v;
        v.position = glm::vec3(xy, 0);
        v.uv0 = glm::vec2(xy.x + 1, 1 - xy.y) * 0.5f;
        p.vertices.push_back(v);
        p.bounds.extend(v.position);
    }
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = 0;
    if (tangents) scene::generateTangents(p.vertices, p.indices, 0, transform);
    p.hasTangents = tangents;
    scene::Model m;
    m.meshes.push_back({"quad", {std::move(p)}});
    m.instances.push_back({0, glm::mat4(1), "quad"});
    scene::TextureImage image{"tilted", 2, 2, std::vector<uint8_t>(16, 255), false, true};
    for (size_t i = 0; i < 16; i += 4) {
        image.rgba8[i] = texel.x;
        image.rgba8[i + 1] = texel.y;
        image.rgba8[i + 2] = texel.z;
    }
    m.images.push_back(std::move(image));
    m.samplers.push_back({});
    m.textures.push_back({0, 0});
    scene::Material material;
    material.normal.texture = 0;
    material.normal.transform = transform;
    m.materials.push_back(material);
    scene::appendModel(s.model, std::move(m), glm::mat4(1));
    s.camera = test::frontOrtho(1.2f);
    return s;
}

// The world normal of a normal map read through KHR_texture_transform: the texel's x points along growing
// transformed u, its y up the transformed image. A texel (a, b, c) on the quad above is (b, -a, c) in the world
// under a quarter turn (u' = v grows along -Y, -v' = u along +X) and (-a, b, c) under a scale of [-1, 1]; the
// same through generated tangents and through the frame from derivatives. The generated tangents had ignored
// the transform: (a, b, c) through them, (b, -a, c) or (-a, b, c) without them.
TEST(DebugViews, WorldNormalOfATransformedNormalMapIsTheSameWithAndWithoutTangents) {
    const glm::u8vec3 texel(191, 166, 224);  // tilted towards +x and +y
    const glm::vec3 tn = glm::vec3(texel) / 255.0f * 2.0f - 1.0f;
    struct Case {
        const char* name;
        scene::TextureTransform transform;
        glm::vec3 world;
    };
    for (const Case& c : {Case{"none", {}, tn},
                          Case{"quarter turn", {.rotation = 1.5707963267948966f}, {tn.y, -tn.x, tn.z}},
                          Case{"mirrored u", {.scale = {-1, 1}}, {-tn.x, tn.y, tn.z}}})
        for (bool tangents : {true, false}) {
            SCOPED_TRACE(testing::Message() << c.name << (tangents ? ", generated tangents" : ", no tangents"));
            const test::Rendered r =
                renderView(tiltedNormalMapQuad(c.transform, texel, tangents), gpu::kDebugWorldNormal);
            ASSERT_FALSE(r.hdr.empty());
            const glm::vec3 expected = glm::normalize(c.world);
            for (uint32_t y = 4; y < 28; y += 3)
                for (uint32_t x = 4; x < 28; x += 3) {
                    ASSERT_EQ(r.hdr.at(x, y, 3), 1.0f) << x << "," << y;
                    const glm::vec3 n(r.hdr.at(x, y, 0), r.hdr.at(x, y, 1), r.hdr.at(x, y, 2));
                    // Half-float texels; a normal map packed into alpha channels rebuilds z from x and y.
                    ASSERT_LT(glm::distance(n, expected), 0.01f)
                        << x << "," << y << ": " << n.x << " " << n.y << " " << n.z;
                }
        }
}

TEST(DebugViews, ShadowViewIsTheVisibility) {
    // The directional blocker of lighting_test: a sphere 1.5 above a floor, light at 45 degrees in x.
    scene::Scene s = test::blankScene(256, 256);
    scene::Material grey;
    scene::appendModel(s.model, scene::makePlane(8.0f, grey), glm::mat4(1));
    scene::appendModel(s.model, scene::makeSphere(0.5f, 48, grey), glm::translate(glm::mat4(1), glm::vec3(0, 1.5f, 0)));
    scene::Light light;
    light.direction = glm::normalize(glm::vec3(1, -1, 0));
    light.castShadows = true;
    s.model.lights.push_back(light);
    s.camera = scene::lookAtCamera({0, 10, 0}, {0, 0, 0}, {0, 0, -1});
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ymag = 4.0f;
    s.camera.znear = 0.1f;
    s.camera.zfar = 50.0f;
    const test::Rendered r = renderView(s, gpu::kDebugShadow);
    ASSERT_FALSE(r.hdr.empty());
    auto at = [&](glm::vec3 p) {
        const glm::vec2 px = scene::projectToPixel(s.camera, p, 256, 256).pixel;
        return r.hdr.at(uint32_t(px.x), uint32_t(px.y), 0);
    };
    EXPECT_LT(at({1.5f, 0, 0}), 0.02f) << "the blocker's shadow is not black";
    EXPECT_NEAR(at({-2.5f, 0, 0}), 1.0f, 1e-3f) << "open floor is not white";
    EXPECT_NEAR(at({1.5f, 0, 2.0f}), 1.0f, 1e-3f);

    // Without shadowed lights the view is white everywhere there is geometry.
    s.model.lights[0].castShadows = false;
    const test::Rendered none = renderView(s, gpu::kDebugShadow);
    EXPECT_NEAR(none.hdr.at(128, 200, 0), 1.0f, 1e-3f);
}

// Distance from p to the segment a-b.
float segmentDistance(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
    const glm::vec2 ab = b - a;
    const float t = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-12f), 0.0f, 1.0f);
    return glm::length(p - (a + t * ab));
}

TEST(Wireframe, ChangesOnlyPixelsOnTriangleEdges) {
    scene::Scene s = test::blankScene(160, 120);
    s.environment.uniform = glm::vec3(0.3f);
    s.environment.background = scene::BackgroundKind::Color;
    const glm::mat4 tilt = glm::rotate(glm::mat4(1), glm::radians(70.0f), glm::vec3(1, 0, 0));
    scene::appendModel(s.model, scene::makePlane(2.0f), tilt);
    s.camera = test::frontOrtho(1.2f);
    const test::Rendered plain = test::renderScene(s, true);
    passes::RenderOptions ro;
    ro.wireframe = true;
    const test::Rendered wire = test::renderScene(s, true, ro);
    ASSERT_FALSE(plain.ldr.empty() || wire.ldr.empty());

    // Every edge of every triangle, projected.
    std::vector<std::pair<glm::vec2, glm::vec2>> edges;
    for (const scene::Instance& inst : s.model.instances)
        for (const scene::Primitive& p : s.model.meshes[inst.mesh].primitives)
            for (size_t i = 0; i + 2 < p.indices.size(); i += 3)
                for (int e = 0; e < 3; ++e) {
                    auto px = [&](uint32_t k) {
                        const glm::vec3 w = glm::vec3(inst.world * glm::vec4(p.vertices[p.indices[k]].position, 1));
                        return scene::projectToPixel(s.camera, w, 160, 120).pixel;
                    };
                    edges.emplace_back(px(uint32_t(i) + e), px(uint32_t(i) + (e + 1) % 3));
                }
    ASSERT_FALSE(edges.empty());
    size_t changed = 0;
    for (uint32_t y = 0; y < 120; ++y)
        for (uint32_t x = 0; x < 160; ++x) {
            bool differs = false;
            for (uint32_t c = 0; c < 3; ++c) differs |= plain.ldr.at(x, y, c) != wire.ldr.at(x, y, c);
            if (!differs) continue;
            ++changed;
            const glm::vec2 centre(x + 0.5f, y + 0.5f);
            float nearest = 1e9f;
            for (const auto& [a, b] : edges) nearest = std::min(nearest, segmentDistance(centre, a, b));
            ASSERT_LT(nearest, 1.5f) << "pixel " << x << "," << y << " changed away from every edge";
        }
    // The outline of the plane alone is some 2 x (160 + 50) pixels long.
    EXPECT_GT(changed, 300u) << "the wireframe drew (almost) nothing";
}

}  // namespace
}  // namespace prism
