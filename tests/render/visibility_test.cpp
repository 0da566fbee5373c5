// The visibility path (render/vis.frag, classify.glsl, shade.glsl) against the forward pass: the same scenes
// rendered both ways give the same picture, up to the internal edges of a mesh (which the visibility path shades
// once per pixel where MSAA shades each triangle). The cases exercise what the shade pass rebuilds by itself:
// several draws over each other (silhouettes between draws, the work lists of each), perspective and
// orthographic rays, textures with their mip level from analytic gradients, mirrored transforms and double-sided
// back faces (the facing from the clip-space determinant), MASK holes, shadows and IBL, 1 and 4 samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "image/compare.h"
#include "render_fixture.h"
#include "scene/camera.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

namespace prism {
namespace {

// Tone-mapped PNG pixels: forward and visibility differ only at some edge pixels (measured 65-66 dB on the
// helmet and the default scene), while a wrong facing, uv, normal or coverage falls far below.
constexpr double kMinPsnr = 45.0;

struct Pair {
    test::Rendered forward, visibility;
};

Pair renderBoth(const scene::Scene& s) {
    passes::RenderOptions fo, vo;
    fo.path = passes::ShadingPath::Forward;
    vo.path = passes::ShadingPath::Visibility;
    return {test::renderScene(s, true, fo), test::renderScene(s, true, vo)};
}

void expectSamePicture(const scene::Scene& s, const char* what) {
    const Pair p = renderBoth(s);
    ASSERT_FALSE(p.forward.ldr.empty());
    ASSERT_FALSE(p.visibility.ldr.empty());
    EXPECT_FALSE(p.forward.output.visibility) << what;
    EXPECT_TRUE(p.visibility.output.visibility) << what << ": the visibility path was not taken";
    auto d = image::compareImages(p.forward.ldr, p.visibility.ldr);
    ASSERT_TRUE(d.ok()) << d.error();
    std::printf("%s: forward against visibility %.1f dB\n", what, d->psnr);
    EXPECT_GE(d->psnr, kMinPsnr) << what << ": max difference " << d->maxAbs << ", " << d->differingPixels
                                 << " pixels differ";
    // Coverage (alpha) is where both paths agree exactly away from edges: a hole or a missing draw shows here.
    size_t alphaOff = 0;
    for (uint32_t y = 0; y < s.render.height; ++y)
        for (uint32_t x = 0; x < s.render.width; ++x)
            alphaOff += std::abs(p.forward.hdr.at(x, y, 3) - p.visibility.hdr.at(x, y, 3)) > 0.3f;
    EXPECT_LE(alphaOff, size_t(s.render.width) * s.render.height / 200) << what;
}

scene::Scene litScene(uint32_t w, uint32_t h, uint32_t msaa) {
    scene::Scene s = test::blankScene(w, h);
    s.render.msaa = msaa;
    s.render.tonemap = scene::ToneMapper::KhronosNeutral;
    s.environment.source = scene::EnvironmentSource::Procedural;
    s.model.lights.push_back(test::shadowedSun({-0.5f, -0.7f, -0.5f}));
    return s;
}

TEST(VisibilityPath, SphereGridOverAFloorMatchesTheForwardPass) {
    for (uint32_t msaa : {1u, 4u}) {
        scene::Scene s = litScene(192, 108, msaa);
        s.model = scene::makeSphereGrid(3, 4, 1.2f, 0.5f, glm::vec4(0.8f, 0.3f, 0.2f, 1), 32);
        scene::appendModel(s.model, scene::makePlane(12.0f), glm::translate(glm::mat4(1), glm::vec3(0, -2, 0)));
        s.model.lights.push_back(test::shadowedSun({-0.5f, -0.7f, -0.5f}));  // makeSphereGrid replaced the model
        s.camera = scene::lookAtCamera({0.5f, 1.0f, 6.0f}, {0, -0.3f, 0});
        expectSamePicture(s, msaa == 1 ? "sphere grid, 1 sample" : "sphere grid, 4 samples");
    }
}

TEST(VisibilityPath, TexturedMirroredDoubleSidedAndMaskedMatchTheForwardPass) {
    auto box = scene::loadScene("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    ASSERT_TRUE(box.ok()) << box.error();
    scene::Scene s = litScene(192, 108, 4);
    // The textured box, a mirrored copy (negative scale: the front face flips) and a double-sided MASK plane
    // seen from behind, cut where its alpha is below the cutoff.
    scene::Model textured = box->model;
    scene::appendModel(s.model, std::move(textured), glm::translate(glm::mat4(1), glm::vec3(-1.2f, 0, 0)));
    scene::Model mirrored = box->model;
    scene::appendModel(s.model, std::move(mirrored),
                       glm::scale(glm::translate(glm::mat4(1), glm::vec3(1.2f, 0, 0)), glm::vec3(-1, 1, 1)));
    scene::Material leaf;
    leaf.doubleSided = true;
    leaf.alphaMode = scene::AlphaMode::Mask;
    leaf.alphaCutoff = 0.5f;
    leaf.baseColorFactor = glm::vec4(0.2f, 0.7f, 0.3f, 0.8f);
    scene::appendModel(s.model, scene::makePlane(1.5f, leaf),
                       glm::translate(glm::mat4(1), glm::vec3(0, 0, -1.5f)) *
                           glm::rotate(glm::mat4(1), glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    s.camera = scene::lookAtCamera({0.8f, 1.2f, 3.5f}, {0, 0, -0.5f});
    expectSamePicture(s, "textured, mirrored, double-sided back face, mask");
    s.camera = test::frontOrtho(1.5f);
    expectSamePicture(s, "the same, orthographic");
}

// A seam: two coplanar triangles that share no vertex (split, as a mesh's vertices are at a uv seam or a hard
// edge), red and blue, unlit. Along the diagonal each triangle's samples keep their own colour, as MSAA gives:
// before the shade pass asked whether the other triangle is a neighbour in the mesh, the blue samples there
// joined the red triangle's shade (they lie on its plane). Seen obliquely and face-on.
TEST(VisibilityPath, ASeamBetweenCoplanarTrianglesKeepsBothSides) {
    scene::Material flat;
    flat.unlit = true;
    scene::Model plane = scene::makePlane(2.0f, flat);
    scene::Primitive& p = plane.meshes[0].primitives[0];
    ASSERT_EQ(p.indices.size(), 6u);
    std::vector<scene::Vertex> split;
    for (uint32_t k = 0; k < 6; ++k) {
        scene::Vertex v = p.vertices[p.indices[k]];
        v.color = k < 3 ? glm::vec4(1, 0, 0, 1) : glm::vec4(0, 0, 1, 1);
        split.push_back(v);
    }
    p.vertices = split;
    p.indices = {0, 1, 2, 3, 4, 5};
    for (const glm::vec3 eye : {glm::vec3(0.3f, 1.2f, 1.6f), glm::vec3(0.0f, 2.5f, 0.01f)}) {
        scene::Scene s = litScene(192, 108, 4);
        s.model = plane;
        s.camera = scene::lookAtCamera(eye, {0, 0, 0});
        const Pair both = renderBoth(s);
        ASSERT_FALSE(both.forward.ldr.empty());
        ASSERT_FALSE(both.visibility.ldr.empty());
        ASSERT_TRUE(both.visibility.output.visibility);
        size_t mixed = 0;  // pixels on the diagonal: both colours in the forward pass's resolve
        float worst = 0.0f;
        for (uint32_t y = 0; y < s.render.height; ++y)
            for (uint32_t x = 0; x < s.render.width; ++x) {
                mixed += both.forward.ldr.at(x, y, 0) > 0.1f && both.forward.ldr.at(x, y, 2) > 0.1f;
                for (uint32_t c = 0; c < 4; ++c)
                    worst = std::max(worst, std::abs(both.forward.ldr.at(x, y, c) - both.visibility.ldr.at(x, y, c)));
            }
        EXPECT_GE(mixed, 40u) << "the seam is not in the picture";
        EXPECT_LE(worst, 1.5f / 255.0f) << "eye " << eye.x << " " << eye.y << " " << eye.z;
    }
}

// A floor that reaches behind the camera: its two triangles cross w = 0, where the edge functions must still
// give the visible part's barycentrics, depth and facing.
TEST(VisibilityPath, FloorReachingBehindTheCameraMatchesTheForwardPass) {
    scene::Scene s = litScene(192, 108, 4);
    s.model = scene::makePlane(40.0f);  // two triangles, 20 units to each side of the camera
    scene::appendModel(s.model, scene::makeSphere(0.5f, 64), glm::translate(glm::mat4(1), glm::vec3(0, 0.5f, 0)));
    s.model.lights.push_back(test::shadowedSun({-0.5f, -0.7f, -0.5f}));  // makePlane replaced the model
    s.camera = scene::lookAtCamera({0, 1.0f, 2.5f}, {0, 0.3f, 0});
    expectSamePicture(s, "floor reaching behind the camera");
}

// The visibility pass clears and draws only the union of the draws' rectangles: two small spheres, one cut by
// the image's left edge, leave most of the frame outside it, which must stay background.
TEST(VisibilityPath, SmallDrawsLeaveTheRestOfTheFrameToTheBackground) {
    scene::Scene s = litScene(192, 108, 4);
    s.model = scene::makeSphere(0.4f, 48);
    scene::appendModel(s.model, scene::makeSphere(0.3f, 48), glm::translate(glm::mat4(1), glm::vec3(-3.0f, 0.2f, 0)));
    s.model.lights.push_back(test::shadowedSun({-0.5f, -0.7f, -0.5f}));  // makeSphere replaced the model
    s.camera = scene::lookAtCamera({0, 0, 4.0f}, {0, 0, 0});
    expectSamePicture(s, "two small spheres, one cut by the edge");
}

// Outside the draws' rectangles the composite draws the background alone (render/composite_sky.frag), without
// reading the resolved image: there, and everywhere off the geometry, the picture and the EXR image must be the
// forward pass's exactly, for every kind of background.
TEST(VisibilityPath, OffTheGeometryTheBackgroundIsExactlyTheForwardPasses) {
    scene::Scene s = litScene(192, 108, 4);
    s.model = scene::makeSphere(0.4f, 48);
    scene::appendModel(s.model, scene::makeSphere(0.3f, 48), glm::translate(glm::mat4(1), glm::vec3(-3.0f, 0.2f, 0)));
    s.camera = scene::lookAtCamera({0, 0, 4.0f}, {0, 0, 0});
    s.environment.background = scene::BackgroundKind::Transparent;
    const Pair cut = renderBoth(s);  // where the geometry is: alpha above 0 on either path
    ASSERT_FALSE(cut.forward.hdr.empty());
    ASSERT_FALSE(cut.visibility.hdr.empty());
    ASSERT_TRUE(cut.visibility.output.visibility);
    for (scene::BackgroundKind b : {scene::BackgroundKind::Skybox, scene::BackgroundKind::Blur,
                                    scene::BackgroundKind::Color, scene::BackgroundKind::Transparent}) {
        s.environment.background = b;
        s.environment.backgroundColor = glm::vec3(0.2f, 0.4f, 0.9f);
        const Pair p = renderBoth(s);
        ASSERT_FALSE(p.forward.ldr.empty());
        ASSERT_FALSE(p.visibility.ldr.empty());
        size_t off = 0, differ = 0;
        for (uint32_t y = 0; y < s.render.height; ++y)
            for (uint32_t x = 0; x < s.render.width; ++x) {
                if (cut.forward.hdr.at(x, y, 3) > 0.0f || cut.visibility.hdr.at(x, y, 3) > 0.0f) continue;
                ++off;
                for (uint32_t c = 0; c < 4; ++c)
                    differ += p.forward.ldr.at(x, y, c) != p.visibility.ldr.at(x, y, c) ||
                              p.forward.hdr.at(x, y, c) != p.visibility.hdr.at(x, y, c);
            }
        EXPECT_GT(off, size_t(s.render.width) * s.render.height / 2) << "background " << int(b);
        EXPECT_EQ(differ, 0u) << "background " << int(b) << ": of " << off << " pixels off the geometry";
    }
}

// More than 2048 draws: their list headers are over vkCmdUpdateBuffer's 64 KiB a call (a validation error before
// the upload was split); every one of the 2116 spheres is still drawn.
TEST(VisibilityPath, MoreDrawsThanOneHeaderUploadHolds) {
    scene::Scene s = litScene(184, 184, 4);
    s.model = scene::Model{};
    constexpr int kSide = 46;
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x)
            scene::appendModel(s.model, scene::makeSphere(0.018f, 8),
                               glm::translate(glm::mat4(1), glm::vec3((x - 22.5f) * 0.043f, (y - 22.5f) * 0.043f, 0)));
    s.model.lights.push_back(test::shadowedSun({-0.5f, -0.7f, -0.5f}));
    s.camera = test::frontOrtho(1.0f);  // 1 world unit = 92 px: the spheres are 4 px apart, 3.3 px across
    const test::Rendered r = test::renderScene(s, true, [] {
        passes::RenderOptions o;
        o.path = passes::ShadingPath::Visibility;
        return o;
    }());
    ASSERT_FALSE(r.ldr.empty());
    EXPECT_TRUE(r.output.visibility);
    EXPECT_GT(r.output.drawCalls, 2048u);
    // One covered pixel at every sphere's centre (4 px apart), the background between them.
    size_t covered = 0;
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x) {
            const float px = ((x - 22.5f) * 0.043f * 0.5f + 0.5f) * 184.0f;
            const float py = (0.5f - (y - 22.5f) * 0.043f * 0.5f) * 184.0f;
            covered += r.hdr.at(uint32_t(px), uint32_t(py), 3) > 0.99f;
        }
    EXPECT_EQ(covered, size_t(kSide * kSide));
}

// Past the device's texel-buffer limit the scene has no vertex texels, and the frame takes the forward pass.
TEST(VisibilityPath, ScenesPastTheTexelBufferLimitTakeTheForwardPass) {
    scene::Scene s = litScene(160, 90, 4);
    s.model = scene::makeSphere(0.5f, 64);
    s.camera = scene::lookAtCamera({0, 0, 3}, {0, 0, 0});
    passes::RenderOptions forward, forced;
    forward.path = passes::ShadingPath::Forward;
    forced.path = passes::ShadingPath::Visibility;
    gpu::GpuSceneOptions small;
    small.maxTexelBufferElements = 1000;  // the sphere has ~4k vertices, 37k texels
    const test::Rendered expected = test::renderScene(s, true, forward);
    const test::Rendered fallback = test::renderScene(s, true, forced, small);
    EXPECT_TRUE(test::renderScene(s, false, forced).output.visibility);
    EXPECT_FALSE(fallback.output.visibility);
    ASSERT_FALSE(fallback.ldr.empty());
    EXPECT_EQ(fallback.ldr.pixels, expected.ldr.pixels);
}

TEST(VisibilityPath, AutoTakesItForFineMeshesAndNotForLargeTriangles) {
    passes::RenderOptions autoPath;
    scene::Scene fine = litScene(160, 90, 4);
    fine.model = scene::makeSphere(0.5f, 256);  // 65k triangles on a few thousand pixels
    fine.camera = scene::lookAtCamera({0, 0, 4}, {0, 0, 0});
    EXPECT_TRUE(test::renderScene(fine, false, autoPath).output.visibility);
    scene::Scene coarse = litScene(160, 90, 4);
    coarse.model = scene::makePlane(10.0f);  // 2 triangles over the whole image
    coarse.camera = scene::lookAtCamera({0, 2, 3}, {0, 0, 0});
    EXPECT_FALSE(test::renderScene(coarse, false, autoPath).output.visibility);
    // A BLEND draw or a debug view always takes the forward pass.
    scene::Material glass;
    glass.alphaMode = scene::AlphaMode::Blend;
    glass.baseColorFactor.a = 0.5f;
    scene::appendModel(fine.model, scene::makeCube(0.3f, glass), glm::mat4(1));
    passes::RenderOptions forced;
    forced.path = passes::ShadingPath::Visibility;
    EXPECT_FALSE(test::renderScene(fine, false, forced).output.visibility);
}

}  // namespace
}  // namespace prism
