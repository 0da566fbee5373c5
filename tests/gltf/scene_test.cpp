// Nodes, scenes, cameras, lights.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "gltf_builder.h"
#include "scene/camera.h"
#include "scene/gltf.h"

namespace prism::test {
namespace {

using scene::importGltf;

void expectMat(const glm::mat4& got, const glm::mat4& want) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(got[c][r], want[c][r], 1e-5f) << "column " << c << " row " << r;
}

// A builder with one triangle mesh (mesh 0) and no nodes yet.
GltfBuilder withTriangle() {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    b.j["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}}})}}});
    b.j["nodes"] = json::array();
    return b;
}

TEST(GltfScene, HierarchyComposesTrsAndMatrices) {
    GltfBuilder b = withTriangle();
    const float s = std::sqrt(0.5f);
    // Node 0: T(1,2,3) R(90 deg about +Y) S(2); child node 1: a matrix translating by (0,0,5), with the mesh.
    b.j["nodes"].push_back({{"translation", {1, 2, 3}}, {"rotation", {0, s, 0, s}}, {"scale", {2, 2, 2}},
                            {"children", {1}}, {"name", "parent"}});
    b.j["nodes"].push_back({{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}, {"mesh", 0}, {"name", "kid"}});
    b.j["scenes"] = json::array({{{"nodes", {0}}}});
    auto model = importGltf(b.write(testScratchDir(), "tree"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->instances.size(), 1u);
    const scene::Instance& inst = model->instances[0];
    EXPECT_EQ(inst.node, "kid");
    EXPECT_EQ(inst.mesh, 0u);
    // By hand: the child's origin (0,0,5) scaled by 2 -> (0,0,10), turned 90 deg about +Y -> (10,0,0),
    // translated -> (11,2,3). The child's +X axis: scaled (2,0,0), turned -> (0,0,-2).
    EXPECT_NEAR(inst.world[3].x, 11.0f, 1e-5f);
    EXPECT_NEAR(inst.world[3].y, 2.0f, 1e-5f);
    EXPECT_NEAR(inst.world[3].z, 3.0f, 1e-5f);
    expectMat(inst.world, glm::mat4(glm::vec4(0, 0, -2, 0), glm::vec4(0, 2, 0, 0), glm::vec4(2, 0, 0, 0),
                                     glm::vec4(11, 2, 3, 1)));
    EXPECT_FALSE(inst.mirrored());
    // World bounds follow: the triangle (0..1 in x and y) lands at x = 11, y 2..4, z 1..3.
    const scene::Bounds bounds = model->bounds();
    EXPECT_NEAR(bounds.min.x, 11, 1e-5f);
    EXPECT_NEAR(bounds.max.y, 4, 1e-5f);
    EXPECT_NEAR(bounds.min.z, 1, 1e-5f);
}

// glTF node matrices must be TRS, so affine: a last row other than 0, 0, 0, 1 is an error naming the node (it
// had distorted or erased the model). Float noise there (1e-7) loads.
TEST(GltfScene, NonAffineNodeMatricesAreErrors) {
    for (const auto& [matrix, message] :
         {std::pair{json{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2},
                     "node 0 'bent': matrix is not affine: its last row is 0, 0, 0, 2, expected 0, 0, 0, 1"},
          std::pair{json{1, 0, 0, 0, 0, 1, 0, 0.25, 0, 0, 1, 0, 0, 0, 0, 1},
                     "node 0 'bent': matrix is not affine: its last row is 0, 0.25, 0, 1, expected 0, 0, 0, 1"}}) {
        GltfBuilder b = withTriangle();
        b.j["nodes"].push_back({{"matrix", matrix}, {"mesh", 0}, {"name", "bent"}});
        const fs::path file = b.write(testScratchDir(), "bent");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok()) << matrix.dump();
        EXPECT_EQ(model.error(), file.string() + ": " + message);
    }
    GltfBuilder b = withTriangle();
    b.j["nodes"].push_back({{"matrix", {1, 0, 0, 1e-7, 0, 1, 0, 0, 0, 0, 1, -1e-7, 0, 0, 5, 1.0000001}}, {"mesh", 0}});
    auto model = importGltf(b.write(testScratchDir(), "noise"));
    ASSERT_TRUE(model.ok()) << model.error();
    const glm::mat4& m = model->instances[0].world;
    EXPECT_EQ(glm::vec4(m[0][3], m[1][3], m[2][3], m[3][3]), glm::vec4(0, 0, 0, 1));
}

TEST(GltfScene, NegativeScaleIsKeptAndMirrored) {
    GltfBuilder b = withTriangle();
    b.j["nodes"].push_back({{"scale", {-1, 1, 1}}, {"mesh", 0}});
    b.j["nodes"].push_back({{"scale", {-1, -1, 1}}, {"mesh", 0}});  // two flips: a rotation, not mirrored
    auto model = importGltf(b.write(testScratchDir(), "mirror"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->instances.size(), 2u);
    EXPECT_EQ(model->instances[0].world[0][0], -1.0f);
    EXPECT_TRUE(model->instances[0].mirrored());
    EXPECT_FALSE(model->instances[1].mirrored());
}

TEST(GltfScene, DefaultSceneIsChosenOverSceneZero) {
    GltfBuilder b = withTriangle();
    for (int i = 0; i < 3; ++i) b.j["nodes"].push_back({{"mesh", 0}, {"name", "n" + std::to_string(i)}});
    b.j["scenes"] = json::array({{{"nodes", {0}}}, {{"nodes", {1, 2}}}});
    b.j["scene"] = 1;
    auto model = importGltf(b.write(testScratchDir(), "scenes"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->instances.size(), 2u);
    EXPECT_EQ(model->instances[0].node, "n1");
    EXPECT_EQ(model->instances[1].node, "n2");
    b.j.erase("scene");
    model = importGltf(b.write(testScratchDir(), "scene0"));
    ASSERT_TRUE(model.ok());
    ASSERT_EQ(model->instances.size(), 1u);
    EXPECT_EQ(model->instances[0].node, "n0");
}

TEST(GltfScene, WithoutScenesEveryRootNodeIsUsed) {
    GltfBuilder b = withTriangle();
    b.j["nodes"].push_back({{"mesh", 0}, {"children", {1}}, {"translation", {1, 0, 0}}});
    b.j["nodes"].push_back({{"mesh", 0}, {"translation", {1, 0, 0}}});
    b.j["nodes"].push_back({{"mesh", 0}});
    auto model = importGltf(b.write(testScratchDir(), "roots"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->instances.size(), 3u);  // roots 0 and 2, child 1 once
    EXPECT_EQ(model->instances[1].world[3].x, 2.0f);
}

TEST(GltfScene, CyclesAreErrors) {
    GltfBuilder b = withTriangle();
    b.j["nodes"].push_back({{"children", {1}}});
    b.j["nodes"].push_back({{"children", {0}}, {"mesh", 0}});
    b.j["scenes"] = json::array({{{"nodes", {0}}}});
    const fs::path file = b.write(testScratchDir(), "cycle");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": node 0 is reached twice (a cycle or a shared child)");
}

TEST(GltfScene, CamerasWithTheirNodeTransforms) {
    GltfBuilder b = withTriangle();
    b.j["cameras"] = json::array({{{"type", "perspective"},
                                   {"name", "persp"},
                                   {"perspective", {{"yfov", 0.5}, {"znear", 0.1}, {"aspectRatio", 1.5}}}},
                                  {{"type", "orthographic"},
                                   {"orthographic", {{"xmag", 2}, {"ymag", 3}, {"znear", 0}, {"zfar", 50}}}}});
    b.j["nodes"].push_back({{"camera", 0}, {"translation", {0, 1, 5}}, {"scale", {3, 3, 3}}});
    b.j["nodes"].push_back({{"camera", 1}, {"rotation", {0, 1, 0, 0}}});  // 180 deg about +Y
    auto model = importGltf(b.write(testScratchDir(), "cams"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->cameras.size(), 2u);
    const scene::Camera& p = model->cameras[0];
    EXPECT_EQ(p.name, "persp");
    EXPECT_EQ(p.projection, scene::Projection::Perspective);
    EXPECT_FLOAT_EQ(p.yfov, 0.5f);
    EXPECT_FLOAT_EQ(p.aspectRatio, 1.5f);
    EXPECT_FLOAT_EQ(p.znear, 0.1f);
    EXPECT_EQ(p.zfar, 0.0f);  // absent: infinite
    expectMat(p.world, glm::translate(glm::mat4(1), glm::vec3(0, 1, 5)));  // scale removed
    const scene::Camera& o = model->cameras[1];
    EXPECT_EQ(o.projection, scene::Projection::Orthographic);
    EXPECT_EQ(o.xmag, 2.0f);
    EXPECT_EQ(o.ymag, 3.0f);
    EXPECT_EQ(o.zfar, 50.0f);
    // Looks down its local -Z, i.e. world +Z after the half turn.
    const glm::vec3 forward = glm::mat3(o.world) * glm::vec3(0, 0, -1);
    EXPECT_NEAR(forward.z, 1.0f, 1e-6f);
}

// An orthographic camera's view is xmag wide and ymag high, whatever the image's shape (the spec's projection
// scales x by 1/xmag and y by 1/ymag), as a perspective camera with an aspectRatio keeps its own: a point at
// x = xmag lands on the image's right edge, one at y = ymag on its top. xmag had been ignored (the half width
// was ymag times the image's aspect), so a 2-unit quad filled a square image under xmag 2, ymag 1.
TEST(GltfScene, AnOrthographicCameraSpansXmagByYmag) {
    struct Case {
        double xmag, ymag;
        uint32_t width, height;
    };
    for (const Case& c : {Case{2, 1, 200, 200}, Case{1, 1, 400, 200}, Case{0.5, 2, 300, 100}}) {
        SCOPED_TRACE(testing::Message() << "xmag " << c.xmag << " ymag " << c.ymag << ", " << c.width << "x"
                                        << c.height);
        GltfBuilder b = withTriangle();
        b.j["cameras"] = json::array({{{"type", "orthographic"},
                                       {"orthographic", {{"xmag", c.xmag}, {"ymag", c.ymag}, {"znear", 0.1},
                                                         {"zfar", 100}}}}});
        b.j["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 5}}});
        auto model = importGltf(b.write(testScratchDir(), "ortho"));
        ASSERT_TRUE(model.ok()) << model.error();
        ASSERT_EQ(model->cameras.size(), 1u);
        const scene::Camera& cam = model->cameras[0];
        const float w = float(c.width), h = float(c.height), x = float(c.xmag), y = float(c.ymag);
        auto pixel = [&](float px, float py) {
            return scene::projectToPixel(cam, {px, py, 0}, c.width, c.height).pixel;
        };
        EXPECT_NEAR(pixel(x, 0).x, w, 1e-3f * w);
        EXPECT_NEAR(pixel(-x, 0).x, 0.0f, 1e-3f * w);
        EXPECT_NEAR(pixel(x / 2, 0).x, 0.75f * w, 1e-3f * w);
        EXPECT_NEAR(pixel(0, y).y, 0.0f, 1e-3f * h);
        EXPECT_NEAR(pixel(0, -y).y, h, 1e-3f * h);
    }
}

// A positional light placed beyond the world reach is refused, as a model or camera there is (it had lit
// nothing: its squared distance overflows); a directional light has no position, so its node may be anywhere.
TEST(GltfScene, APositionalLightBeyondTheWorldReachIsAnError) {
    for (const char* type : {"point", "spot", "directional"}) {
        SCOPED_TRACE(type);
        GltfBuilder b = withTriangle();
        b.j["extensionsUsed"] = {"KHR_lights_punctual"};
        json light = {{"type", type}};
        if (std::string(type) == "spot") light["spot"] = json::object();  // required, its angles default
        b.j["extensions"]["KHR_lights_punctual"]["lights"] = json::array({light});
        b.j["nodes"].push_back(
            {{"translation", {0, 2e18, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
        const fs::path file = b.write(testScratchDir(), std::string("farlight-") + type);
        auto model = importGltf(file);
        if (std::string(type) == "directional") {
            EXPECT_TRUE(model.ok()) << model.error();
            continue;
        }
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(), file.string() + ": light 0: its node places it at 2e+18 in world space, beyond the "
                                                 "1e+18 that float positions and distances hold");
    }
}

TEST(GltfScene, PunctualLightsWithNodeTransforms) {
    GltfBuilder b = withTriangle();
    b.j["extensionsUsed"] = {"KHR_lights_punctual"};
    b.j["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
        {{{"type", "spot"},
          {"name", "spot"},
          {"color", {1, 0.5, 0.25}},
          {"intensity", 40},
          {"range", 12},
          {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}},
         {{"type", "directional"}},
         {{"type", "point"}, {"intensity", 3}}});
    const float s = std::sqrt(0.5f);
    // Spot at (1,2,3) turned -90 deg about +X: its -Z points down (-Y).
    b.j["nodes"].push_back({{"translation", {1, 2, 3}}, {"rotation", {-s, 0, 0, s}},
                            {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.j["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    b.j["nodes"].push_back({{"translation", {0, 4, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}});
    LogCapture log;
    auto model = importGltf(b.write(testScratchDir(), "lights"));
    ASSERT_TRUE(model.ok()) << model.error();
    EXPECT_TRUE(log.warnings.empty());
    ASSERT_EQ(model->lights.size(), 3u);
    const scene::Light& spot = model->lights[0];
    EXPECT_EQ(spot.type, scene::LightType::Spot);
    EXPECT_EQ(spot.name, "spot");
    EXPECT_EQ(spot.color, glm::vec3(1, 0.5f, 0.25f));
    EXPECT_EQ(spot.intensity, 40.0f);
    EXPECT_EQ(spot.range, 12.0f);
    EXPECT_FLOAT_EQ(spot.innerConeAngle, 0.2f);
    EXPECT_FLOAT_EQ(spot.outerConeAngle, 0.6f);
    EXPECT_EQ(spot.position, glm::vec3(1, 2, 3));
    EXPECT_NEAR(spot.direction.y, -1.0f, 1e-6f);
    const scene::Light& sun = model->lights[1];
    EXPECT_EQ(sun.type, scene::LightType::Directional);
    EXPECT_EQ(sun.direction, glm::vec3(0, 0, -1));
    EXPECT_EQ(sun.color, glm::vec3(1));
    EXPECT_EQ(sun.range, 0.0f);
    EXPECT_EQ(model->lights[2].type, scene::LightType::Point);
    EXPECT_EQ(model->lights[2].position, glm::vec3(0, 4, 0));
    EXPECT_EQ(model->lights[2].intensity, 3.0f);
}

// A node scaled by 1e20 (the squared length of its -Z axis is Inf in float) and a quaternion of length 1e20 keep
// their direction: the light had lost its direction (it lit nothing) and the quaternion had been refused.
TEST(GltfScene, HugeNodeScalesAndQuaternionsKeepTheirDirection) {
    GltfBuilder b = withTriangle();
    b.j["extensionsUsed"] = {"KHR_lights_punctual"};
    b.j["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "directional"}}});
    b.j["nodes"].push_back({{"scale", {1e20, 1e20, 1e20}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.j["nodes"].push_back({{"rotation", {0, 1e20, 0, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.j["nodes"].push_back({{"rotation", {0, 1e-30, 0, 0}}, {"mesh", 0}});
    auto model = importGltf(b.write(testScratchDir(), "huge"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->lights.size(), 2u);
    const glm::vec3 down = model->lights[0].direction, turned = model->lights[1].direction;
    EXPECT_NEAR(down.x, 0.0f, 1e-6f);
    EXPECT_NEAR(down.z, -1.0f, 1e-6f);
    EXPECT_NEAR(turned.x, 0.0f, 1e-6f);
    EXPECT_NEAR(turned.z, 1.0f, 1e-6f);  // a half turn about +Y
    ASSERT_EQ(model->instances.size(), 1u);
    expectMat(model->instances[0].world, glm::mat4(glm::vec4(-1, 0, 0, 0), glm::vec4(0, 1, 0, 0),
                                                   glm::vec4(0, 0, -1, 0), glm::vec4(0, 0, 0, 1)));
}

// Camera parameters the renderer cannot draw are errors naming the camera: a yfov of pi or more had rendered
// upside down, a negative xmag or ymag mirrored, and the limits of the scene file's cameras apply (near >= 1e-6
// for perspective, 1e-6 <= magnification, every distance within the 1e18 of float's reach).
TEST(GltfScene, CamerasOutsideTheirRangesAreErrors) {
    struct Case {
        json camera;
        const char* message;
    };
    const json persp = {{"type", "perspective"}, {"name", "lens"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}};
    const json ortho = {{"type", "orthographic"},
                        {"orthographic", {{"xmag", 2}, {"ymag", 2}, {"znear", 0}, {"zfar", 10}}}};
    auto with = [](json c, const char* kind, const char* key, double v) {
        c[kind][key] = v;
        return c;
    };
    const Case cases[] = {
        {with(persp, "perspective", "yfov", 4), "camera 0 'lens': perspective.yfov 4: expected a number in [1.75e-06, pi)"},
        {with(persp, "perspective", "yfov", 3.1415927), "camera 0 'lens': perspective.yfov 3.1415927: expected a number in [1.75e-06, pi)"},
        {with(persp, "perspective", "yfov", 0), "camera 0 'lens': perspective.yfov 0: expected a number in [1.75e-06, pi)"},
        // 1e-9 had drawn half the image as background, an aspectRatio of 1e-30 half of it too.
        {with(persp, "perspective", "yfov", 1e-9), "camera 0 'lens': perspective.yfov 1e-09: expected a number in [1.75e-06, pi)"},
        {with(persp, "perspective", "aspectRatio", 1e-30),
         "camera 0 'lens': perspective.aspectRatio 1e-30: expected a number in [1e-06, 1e+06]"},
        // tinygltf reads 0 as absent (the image's aspect): the schema's exclusive minimum is checked before it.
        {with(persp, "perspective", "aspectRatio", 0), "cameras[0].perspective.aspectRatio: 0 is not greater than 0"},
        {with(persp, "perspective", "aspectRatio", -1), "cameras[0].perspective.aspectRatio: -1 is not greater than 0"},
        {with(persp, "perspective", "znear", 1e-10),
         "camera 0 'lens': perspective.znear 1e-10: expected a number in [1e-06, 1e+18]"},
        {with(persp, "perspective", "znear", 1e20),
         "camera 0 'lens': perspective.znear 1e+20: expected a number in [1e-06, 1e+18]"},
        {with(persp, "perspective", "zfar", 1e20), "camera 0 'lens': perspective.zfar 1e+20: expected a number in (znear, 1e+18]"},
        {with(persp, "perspective", "zfar", 0.05), "camera 0 'lens': perspective.zfar 0.05: expected a number in (znear, 1e+18]"},
        {with(ortho, "orthographic", "xmag", -2), "camera 0: orthographic.xmag -2: expected a number in [1e-06, 1e+18]"},
        {with(ortho, "orthographic", "ymag", -3), "camera 0: orthographic.ymag -3: expected a number in [1e-06, 1e+18]"},
        {with(ortho, "orthographic", "ymag", 0), "camera 0: orthographic.ymag 0: expected a number in [1e-06, 1e+18]"},
        {with(ortho, "orthographic", "ymag", 1e-9), "camera 0: orthographic.ymag 1e-09: expected a number in [1e-06, 1e+18]"},
        {with(ortho, "orthographic", "xmag", 1e20), "camera 0: orthographic.xmag 1e+20: expected a number in [1e-06, 1e+18]"},
        {with(ortho, "orthographic", "znear", -1), "camera 0: orthographic.znear -1: expected a number in [0, 1e+18]"},
        {with(ortho, "orthographic", "zfar", 1e20), "camera 0: orthographic.zfar 1e+20: expected a number in (znear, 1e+18]"},
    };
    for (const Case& c : cases) {
        GltfBuilder b = withTriangle();
        b.j["cameras"] = json::array({c.camera});
        b.j["nodes"].push_back({{"camera", 0}});
        const fs::path file = b.write(testScratchDir(), "badcam");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok()) << c.camera.dump();
        EXPECT_EQ(model.error(), file.string() + ": " + c.message);
    }
    // A camera node beyond float's reach is refused as the scene file refuses an eye there.
    GltfBuilder b = withTriangle();
    b.j["cameras"] = json::array({persp});
    b.j["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 1e20}}});
    const fs::path file = b.write(testScratchDir(), "farcam");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": camera 0 'lens': its node places it at 1e+20 in world space, beyond the "
                                             "1e+18 that float positions and distances hold");
    // The limits themselves load.
    GltfBuilder ok = withTriangle();
    ok.j["cameras"] = json::array({with(with(persp, "perspective", "znear", 1e-6), "perspective", "zfar", 1e18),
                                   with(with(ortho, "orthographic", "xmag", 1e-6), "orthographic", "ymag", 1e18)});
    ok.j["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 1e18}}});
    ok.j["nodes"].push_back({{"camera", 1}});
    auto limits = importGltf(ok.write(testScratchDir(), "limits"));
    ASSERT_TRUE(limits.ok()) << limits.error();
    ASSERT_EQ(limits->cameras.size(), 2u);
    EXPECT_FLOAT_EQ(limits->cameras[0].znear, 1e-6f);
    EXPECT_FLOAT_EQ(limits->cameras[1].ymag, 1e18f);
}

// glTF cameras have no scale: a mirroring one on the camera's node (or a parent's) had turned the view round, to
// look along +Z (only sky showed). The camera keeps -Z forward and +Y up as the node transforms them; the scale,
// uniform or mirroring, is dropped.
TEST(GltfScene, CameraNodeScaleIsDroppedMirroringToo) {
    const float s = std::sqrt(0.5f);
    const json turn = {0, s, 0, s};  // a quarter turn about +Y: the camera looks along -X
    const json scales[] = {{1, 1, 1}, {-1, 1, 1}, {5, 5, 5}, {-1, -1, 1}, {1, 1, -1}, {2, -3, 0.5}};
    GltfBuilder b = withTriangle();
    b.j["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}});
    for (const json& scale : scales)
        b.j["nodes"].push_back({{"camera", 0}, {"translation", {1, 2, 3}}, {"rotation", turn}, {"scale", scale}});
    // A mirroring parent, too.
    b.j["nodes"].push_back({{"scale", {-1, 1, 1}}, {"children", {int(std::size(scales)) + 1}}});
    b.j["nodes"].push_back({{"camera", 0}, {"translation", {-1, 2, 3}}, {"rotation", {0, -s, 0, s}}});
    b.j["scenes"] = json::array({{{"nodes", {0, 1, 2, 3, 4, 5, 6}}}});
    auto model = importGltf(b.write(testScratchDir(), "scaledcams"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->cameras.size(), std::size(scales) + 1);
    const glm::mat4 want = glm::translate(glm::mat4(1), glm::vec3(1, 2, 3)) *
                           glm::mat4(glm::vec4(0, 0, -1, 0), glm::vec4(0, 1, 0, 0), glm::vec4(1, 0, 0, 0),
                                     glm::vec4(0, 0, 0, 1));
    for (size_t i = 0; i < model->cameras.size(); ++i) {
        SCOPED_TRACE("camera node " + std::to_string(i));
        const scene::Camera& c = model->cameras[i];
        // Forward (-Z) and up (+Y) as the node turns them; the right axis completes a right-handed frame.
        if (i < 3) expectMat(c.world, want);  // unscaled, mirrored on X, uniformly scaled: all the same camera
        const glm::vec3 forward = -glm::vec3(c.world[2]), up(c.world[1]), right(c.world[0]);
        EXPECT_NEAR(glm::dot(forward, glm::vec3(-1, 0, 0)), i == 4 ? -1.0f : 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(up, glm::vec3(0, 1, 0)), i == 3 || i == 5 ? -1.0f : 1.0f, 1e-6f);
        EXPECT_NEAR(glm::determinant(glm::mat3(c.world)), 1.0f, 1e-5f);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::length(glm::vec3(c.world[k])), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(right, glm::cross(up, -forward)), 1.0f, 1e-5f);
    }
    // The camera under the mirroring parent: at (1, 2, 3), looking along -X, +Y up, as the first.
    expectMat(model->cameras.back().world, want);
}

// Lights the KHR_lights_punctual schema does not allow: negative or beyond a float (1e39 is valid JSON, Inf as a
// float), a colour outside 0..1. Each is an error naming the light and the value (they had rendered Inf and
// negative pixels).
TEST(GltfScene, PunctualLightsOutOfRangeAreErrors) {
    struct Case {
        json light;
        const char* message;
    };
    const Case cases[] = {
        {{{"type", "point"}, {"intensity", -1}}, "light 0: intensity -1: expected a number >= 0"},
        {{{"type", "point"}, {"intensity", 1e39}},
         "extensions.KHR_lights_punctual.lights[0].intensity: 1e+39 is beyond single precision's range"},
        {{{"type", "directional"}, {"color", {1, -0.5, 1}}}, "light 0: color[1] -0.5: expected 0..1"},
        {{{"type", "point"}, {"range", 1e39}},
         "extensions.KHR_lights_punctual.lights[0].range: 1e+39 is beyond single precision's range"},
        // The extension requires range > 0 when present (absent is infinite); 0 had been taken as absent.
        {{{"type", "point"}, {"range", 0}}, "light 0: range 0: expected a number > 0"},
        {{{"type", "spot"}, {"range", 0.0}}, "light 0: range 0: expected a number > 0"},
        {{{"type", "point"}, {"range", -2}}, "light 0: range -2: expected a number > 0"},
    };
    for (const Case& c : cases) {
        GltfBuilder b = withTriangle();
        b.j["extensionsUsed"] = {"KHR_lights_punctual"};
        b.j["extensions"]["KHR_lights_punctual"]["lights"] = json::array({c.light});
        b.j["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
        auto model = importGltf(b.write(testScratchDir(), "badlight"));
        ASSERT_FALSE(model.ok()) << c.light.dump();
        EXPECT_NE(model.error().find(c.message), std::string::npos) << model.error();
    }
}

}  // namespace
}  // namespace prism::test
