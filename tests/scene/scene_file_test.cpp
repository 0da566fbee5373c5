// Scene files that load: every section's values and defaults, path resolution, placements, light units, the
// unknown-key warning, .gltf/.glb as a scene, and the bundled default scene.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/camera.h"
#include "scene/scene_file.h"
#include "scene_test_util.h"

namespace prism::scene {
namespace {

using test::FakeGltf;
using test::LogCapture;
using test::ScratchDir;

constexpr float kEps = 1e-5f;

glm::vec3 eyeOf(const Camera& c) { return glm::vec3(c.world[3]); }
glm::vec3 forwardOf(const Camera& c) { return -glm::normalize(glm::vec3(c.world[2])); }

void expectNear(glm::vec3 a, glm::vec3 b, float eps = kEps) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

Scene mustParse(const std::string& text, const LoadOptions& options = {}) {
    auto s = parseScene(text, "scene.json", options);
    EXPECT_TRUE(s.ok()) << s.error();
    return s.ok() ? std::move(*s) : Scene{};
}

TEST(SceneFile, TheExampleOfTheContractLoads) {
    ScratchDir dir;
    dir.write("helmet.glb", "not read: the fake importer stands in");
    dir.write("studio.hdr", "only its existence is checked on load");
    const fs::path file = dir.write("scene.json", R"({
      "models": [{"gltf": "helmet.glb", "translation": [1, 2, 3], "rotation": [0, 0, 0, 1], "scale": [1, 1, 1]}],
      "camera": {"type": "perspective", "fovY": 45, "orbit": {"target": [0, 0, 0], "theta": 0, "phi": 90, "radius": 3}},
      "environment": {"hdr": "studio.hdr", "intensity": 1.5, "rotation": 30, "background": "skybox"},
      "lights": [{"type": "directional", "direction": [-1, -1, -1], "color": [1, 0.5, 0.25], "intensity": 3, "shadows": true}],
      "render": {"width": 640, "height": 480, "msaa": 8, "exposure": -1.5, "tonemap": "aces"}
    })");
    FakeGltf fake;
    LogCapture log;
    auto scene = loadScene(file, fake.options());
    ASSERT_TRUE(scene.ok()) << scene.error();
    EXPECT_TRUE(log.messages.empty());
    EXPECT_EQ(scene->file, file);
    ASSERT_EQ(fake.calls.size(), 1u);
    EXPECT_EQ(fake.calls[0], dir.path() / "helmet.glb");

    ASSERT_EQ(scene->model.instances.size(), 1u);
    expectNear(glm::vec3(scene->model.instances[0].world[3]), {1, 2, 3});
    ASSERT_EQ(scene->model.cameras.size(), 2u);
    expectNear(eyeOf(scene->model.cameras[0]), {1, 2, 8});  // the model's cameras move with it

    expectNear(eyeOf(scene->camera), {0, 0, 3});
    expectNear(forwardOf(scene->camera), {0, 0, -1});
    EXPECT_EQ(scene->camera.projection, Projection::Perspective);
    EXPECT_NEAR(scene->camera.yfov, glm::radians(45.0f), kEps);
    EXPECT_EQ(scene->camera.zfar, 0.0f);  // infinite
    EXPECT_GT(scene->camera.znear, 0.0f);

    EXPECT_EQ(scene->environment.source, EnvironmentSource::Hdr);
    EXPECT_EQ(scene->environment.file, dir.path() / "studio.hdr");
    EXPECT_FLOAT_EQ(scene->environment.intensity, 1.5f);
    EXPECT_FLOAT_EQ(scene->environment.rotationDegrees, 30.0f);
    EXPECT_EQ(scene->environment.background, BackgroundKind::Skybox);

    // The model's own light first, then the scene file's.
    ASSERT_EQ(scene->model.lights.size(), 2u);
    EXPECT_EQ(scene->model.lights[0].name, "gltf light");
    const Light& sun = scene->model.lights[1];
    EXPECT_EQ(sun.type, LightType::Directional);
    expectNear(sun.direction, glm::normalize(glm::vec3(-1)));
    expectNear(sun.color, {1, 0.5f, 0.25f});
    EXPECT_FLOAT_EQ(sun.intensity, 3.0f);
    EXPECT_TRUE(sun.castShadows);

    EXPECT_EQ(scene->render.width, 640u);
    EXPECT_EQ(scene->render.height, 480u);
    EXPECT_EQ(scene->render.msaa, 8u);
    EXPECT_FLOAT_EQ(scene->render.exposure, -1.5f);
    EXPECT_EQ(scene->render.tonemap, ToneMapper::Aces);
    EXPECT_TRUE(scene->render.output.empty());
}

// JSON Schema 2020-12 counts 160.0 and 16e1 as integers (scene.schema.json says "integer"): so does the loader.
// The environment's rotation is reduced modulo 360 in double as it is read: as a float first, 360000090 was
// 360000096 (6 degrees off, 25 dB from 90 in the image).
TEST(SceneFile, EnvironmentRotationIsReducedModulo360) {
    const std::pair<const char*, float> cases[] = {
        {"360000090", 90.0f}, {"10000000000", 280.0f}, {"-450", -90.0f}, {"720.5", 0.5f}, {"30", 30.0f}};
    for (const auto& [text, want] : cases) {
        const Scene s = mustParse(std::string(R"({"environment": {"uniform": 1, "rotation": )") + text + "}}");
        EXPECT_EQ(s.environment.rotationDegrees, want) << text;
    }
    EXPECT_FALSE(parseScene(R"({"environment": {"rotation": 1e39}})", "scene.json").ok());
    EXPECT_FALSE(parseScene(R"({"environment": {"rotation": "90"}})", "scene.json").ok());
}

TEST(SceneFile, IntegersWrittenWithAFractionOrExponentLoad) {
    const Scene s = mustParse(R"({"render": {"width": 160.0, "height": 12e1, "msaa": 4.0},
                                  "models": [{"shape": "sphere", "segments": 1.6e1}]})");
    EXPECT_EQ(s.render.width, 160u);
    EXPECT_EQ(s.render.height, 120u);
    EXPECT_EQ(s.render.msaa, 4u);
}

TEST(SceneFile, AnEmptyDocumentGetsEveryDefault) {
    LogCapture log;
    const Scene s = mustParse("{}");
    EXPECT_TRUE(log.messages.empty());
    EXPECT_TRUE(s.model.meshes.empty());
    EXPECT_EQ(s.environment.source, EnvironmentSource::Procedural);
    EXPECT_EQ(s.environment.background, BackgroundKind::Skybox);
    EXPECT_FLOAT_EQ(s.environment.intensity, 1.0f);
    const RenderSettings defaults;
    EXPECT_EQ(s.render.width, defaults.width);
    EXPECT_EQ(s.render.height, defaults.height);
    EXPECT_EQ(s.render.msaa, defaults.msaa);
    EXPECT_EQ(s.render.tonemap, ToneMapper::KhronosNeutral);
    EXPECT_EQ(s.camera.projection, Projection::Perspective);
    // No models: the framing of a unit sphere at the origin, from the front and a little above.
    const glm::vec3 eye = eyeOf(s.camera);
    EXPECT_GT(eye.z, 0.0f);
    EXPECT_GT(eye.y, 0.0f);
    EXPECT_NEAR(eye.x, 0.0f, kEps);
}

// What prism-render warns of (it had rendered an empty picture in silence): the reason, or "" when something may
// be drawn; a model flattened to a plane (rank 2) still draws, one scaled to a point or a line does not.
TEST(SceneFile, NothingToDrawNamesWhy) {
    EXPECT_EQ(nothingToDraw(mustParse("{}").model), "no meshes");
    EXPECT_EQ(nothingToDraw(mustParse(R"({"models": [{"shape": "sphere", "scale": [0, 0, 0]}]})").model),
              "its one model is scaled to zero");
    EXPECT_EQ(nothingToDraw(mustParse(R"({"models": [{"shape": "cube", "scale": [0, 0, 0]},
                                                      {"shape": "sphere", "scale": [0, 3, 0]}]})").model),
              "every model is scaled to zero");
    EXPECT_EQ(nothingToDraw(mustParse(R"({"models": [{"shape": "sphere"}]})").model), "");
    EXPECT_EQ(nothingToDraw(mustParse(R"({"models": [{"shape": "cube", "scale": [1, 1, 0]}]})").model), "");
    EXPECT_EQ(nothingToDraw(mustParse(R"({"models": [{"shape": "cube", "scale": [0, 0, 0]},
                                                      {"shape": "plane"}]})").model), "");
    Model placedNowhere;
    placedNowhere.meshes.resize(2);
    EXPECT_EQ(nothingToDraw(placedNowhere), "2 meshes, but no node places one");
}

TEST(SceneFile, RelativePathsResolveAgainstTheSceneFilesDirectory) {
    ScratchDir dir;
    dir.write("assets/model.gltf", "{}");
    dir.write("env/sky.exr", "x");
    dir.write("bake/ibl.json", "{}");
    const fs::path file = dir.write("scenes/deep/scene.json", R"({
      "models": [{"gltf": "../../assets/model.gltf"}],
      "environment": {"hdr": "../../env/sky.exr"},
      "render": {"output": "out/image.png"}
    })");
    FakeGltf fake;
    auto scene = loadScene(file, fake.options());
    ASSERT_TRUE(scene.ok()) << scene.error();
    ASSERT_EQ(fake.calls.size(), 1u);
    EXPECT_EQ(fake.calls[0], dir.path() / "assets/model.gltf");
    EXPECT_EQ(scene->environment.file, dir.path() / "env/sky.exr");
    EXPECT_EQ(scene->render.output, dir.path() / "scenes/deep/out/image.png");

    // An absolute path stays as it is; an ibl directory means its ibl.json.
    const fs::path absolute = dir.write("scene2.json", R"({"environment": {"ibl": ")" + (dir.path() / "bake").string() + R"("}})");
    auto s2 = loadScene(absolute);
    ASSERT_TRUE(s2.ok()) << s2.error();
    EXPECT_EQ(s2->environment.source, EnvironmentSource::Ibl);
    EXPECT_EQ(s2->environment.file, dir.path() / "bake/ibl.json");
    const fs::path direct = dir.write("scene3.json", R"({"environment": {"ibl": "bake/ibl.json"}})");
    auto s3 = loadScene(direct);
    ASSERT_TRUE(s3.ok()) << s3.error();
    EXPECT_EQ(s3->environment.file, dir.path() / "bake/ibl.json");
}

TEST(SceneFile, ShapesWithMaterialsAndTransforms) {
    const Scene s = mustParse(R"({"models": [
      {"shape": "sphere", "radius": 2, "segments": 12, "translation": [0, 5, 0],
       "material": {"name": "red", "baseColor": [1, 0, 0], "metallic": 1, "roughness": 0.25, "emissive": [0, 1, 0],
                    "emissiveStrength": 4, "ior": 1.33, "alphaMode": "MASK", "alphaCutoff": 0.3,
                    "doubleSided": true, "unlit": true}},
      {"shape": "cube", "size": 2, "scale": 3, "rotation": [0, 0.70710678, 0, 0.70710678]},
      {"shape": "plane", "size": 4, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 7,8,9,1],
       "material": {"baseColor": [0.5, 0.5, 0.5, 0.5]}}
    ]})");
    ASSERT_EQ(s.model.instances.size(), 3u);
    ASSERT_EQ(s.model.materials.size(), 3u);

    const Material& red = s.model.materials[size_t(s.model.meshes[0].primitives[0].material)];
    EXPECT_EQ(red.name, "red");
    EXPECT_EQ(red.baseColorFactor, glm::vec4(1, 0, 0, 1));  // RGB gets alpha 1
    EXPECT_FLOAT_EQ(red.metallicFactor, 1.0f);
    EXPECT_FLOAT_EQ(red.roughnessFactor, 0.25f);
    EXPECT_EQ(red.emissiveFactor, glm::vec3(0, 1, 0));
    EXPECT_FLOAT_EQ(red.emissiveStrength, 4.0f);
    EXPECT_FLOAT_EQ(red.ior, 1.33f);
    EXPECT_EQ(red.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(red.alphaCutoff, 0.3f);
    EXPECT_TRUE(red.doubleSided);
    EXPECT_TRUE(red.unlit);
    Bounds sphere;
    sphere.extend(s.model.meshes[0].primitives[0].bounds, s.model.instances[0].world);
    expectNear(sphere.min, {-2, 3, -2}, 1e-4f);
    expectNear(sphere.max, {2, 7, 2}, 1e-4f);

    // The cube has the default shape material, scale 3, and a quarter turn about +Y: +X goes to -Z.
    const Material& grey = s.model.materials[size_t(s.model.meshes[1].primitives[0].material)];
    EXPECT_FLOAT_EQ(grey.metallicFactor, defaultShapeMaterial().metallicFactor);
    EXPECT_FLOAT_EQ(grey.roughnessFactor, defaultShapeMaterial().roughnessFactor);
    const glm::vec3 x = glm::vec3(s.model.instances[1].world * glm::vec4(1, 0, 0, 0));
    expectNear(x, {0, 0, -3}, 1e-5f);

    // The matrix is column-major: its last four numbers are the translation.
    expectNear(glm::vec3(s.model.instances[2].world[3]), {7, 8, 9});
    EXPECT_EQ(s.model.materials[2].baseColorFactor, glm::vec4(0.5f));
}

// A matrix's last row may carry float noise (exporters write 0.9999999); it is taken as exactly 0, 0, 0, 1.
TEST(SceneFile, AMatrixWithANearlyAffineLastRowLoads) {
    const Scene s = mustParse(R"({"models": [{"shape": "cube", "matrix": [2,0,0,1e-7, 0,2,0,-1e-7, 0,0,2,0,
                                                                            7,8,9,0.9999999]}]})");
    ASSERT_EQ(s.model.instances.size(), 1u);
    const glm::mat4& m = s.model.instances[0].world;
    EXPECT_EQ(glm::vec4(m[0][3], m[1][3], m[2][3], m[3][3]), glm::vec4(0, 0, 0, 1));
    expectNear(glm::vec3(m * glm::vec4(1, 1, 1, 1)), {9, 10, 11});
}

TEST(SceneFile, SphereGridOptions) {
    const Scene s = mustParse(R"({"models": [{"shape": "sphereGrid", "rows": 2, "columns": 3, "spacing": 2,
                                            "radius": 0.25, "baseColor": [0.9, 0.6, 0.3], "segments": 8}]})");
    ASSERT_EQ(s.model.instances.size(), 6u);
    EXPECT_EQ(s.model.materials[1].name, "m0.00 r0.50");
    EXPECT_EQ(s.model.materials[5].name, "m1.00 r1.00");
    EXPECT_EQ(s.model.materials[0].baseColorFactor, glm::vec4(0.9f, 0.6f, 0.3f, 1.0f));
    const Bounds b = s.model.bounds();
    expectNear(b.min, {-2.25f, -1.25f, -0.25f}, 1e-4f);
    expectNear(b.max, {2.25f, 1.25f, 0.25f}, 1e-4f);
}

TEST(SceneFile, OrbitPlacementAndItsDefaults) {
    const Scene east = mustParse(R"({"camera": {"orbit": {"target": [1, 1, 1], "theta": 90, "phi": 90, "radius": 2}}})");
    expectNear(eyeOf(east.camera), {3, 1, 1});
    expectNear(forwardOf(east.camera), {-1, 0, 0});
    const Scene above = mustParse(R"({"camera": {"orbit": {"theta": 0, "phi": 0, "radius": 2}}})");
    expectNear(eyeOf(above.camera), {0, 2, 0});
    expectNear(forwardOf(above.camera), {0, -1, 0});

    // Without target and radius: the centre of the bounds and the framing distance.
    const char* models = R"("models": [{"shape": "cube", "size": 2, "translation": [10, 0, 0]}])";
    const Scene framed = mustParse(std::string("{") + models + R"(, "camera": {"orbit": {"theta": 0}}})");
    const float distance = frameDistance(std::sqrt(3.0f), glm::radians(45.0f), 1280.0f / 720.0f);
    expectNear(eyeOf(framed.camera), {10, 0, distance}, 1e-4f);
    expectNear(forwardOf(framed.camera), {0, 0, -1});
}

TEST(SceneFile, LookAtPlacement) {
    const Scene s = mustParse(R"({"camera": {"lookAt": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 2, 0]}, "fovY": 60,
                                             "near": 0.5, "far": 100}})");
    expectNear(eyeOf(s.camera), {0, 0, 5});
    expectNear(forwardOf(s.camera), {0, 0, -1});
    expectNear(glm::vec3(s.camera.world[1]), {0, 1, 0});
    EXPECT_NEAR(s.camera.yfov, glm::radians(60.0f), kEps);
    EXPECT_FLOAT_EQ(s.camera.znear, 0.5f);
    EXPECT_FLOAT_EQ(s.camera.zfar, 100.0f);
    // Target defaults to the bounds' centre.
    const Scene t = mustParse(R"({"models": [{"shape": "sphere", "translation": [0, 3, 0]}],
                                  "camera": {"lookAt": {"eye": [0, 3, 10]}}})");
    expectNear(forwardOf(t.camera), {0, 0, -1});
}

TEST(SceneFile, NoCameraFramesTheBoundsForTheRenderAspect) {
    const std::string models = R"("models": [{"shape": "sphere", "radius": 1, "translation": [0, 0, -4]}])";
    for (const char* size : {R"({"width": 1920, "height": 1080})", R"({"width": 400, "height": 1000})"}) {
        const Scene s = mustParse("{" + models + R"(, "render": )" + size + "}");
        const float aspect = float(s.render.width) / float(s.render.height);
        const Camera expected = frameBounds(s.model.bounds(), aspect);
        expectNear(eyeOf(s.camera), eyeOf(expected), 1e-4f);
        // Every point of the model lands inside the image.
        for (const Vertex& v : s.model.meshes[0].primitives[0].vertices) {
            const glm::vec3 world = glm::vec3(s.model.instances[0].world * glm::vec4(v.position, 1));
            const PixelPoint p = projectToPixel(s.camera, world, s.render.width, s.render.height);
            ASSERT_TRUE(p.inFront);
            EXPECT_GE(p.pixel.x, 0.0f);
            EXPECT_LE(p.pixel.x, float(s.render.width));
            EXPECT_GE(p.pixel.y, 0.0f);
            EXPECT_LE(p.pixel.y, float(s.render.height));
        }
    }
}

// The default near plane leaves a model in front of an eye inside the bounds drawn: a cube 0.95 in front of the
// eye above a 2000-unit floor had been clipped by a near of 1.41 (1/1000 of the bounds' radius).
TEST(SceneFile, TheDefaultNearKeepsAModelCloseToAnEyeInsideTheBounds) {
    const Scene s = mustParse(R"({"models": [{"shape": "plane", "size": 2000, "translation": [0, -1, 0]},
                                             {"shape": "cube", "size": 0.5}],
                                  "camera": {"lookAt": {"eye": [0, 0, 1.2], "target": [0, 0, 0]}}})");
    EXPECT_LT(s.camera.znear, 0.95f * 0.01f);
    EXPECT_GE(s.camera.znear, kMinCameraNear);
}

TEST(SceneFile, OrthographicCamera) {
    const Scene fit = mustParse(R"({"models": [{"shape": "cube", "size": 2}], "camera": {"type": "orthographic"}})");
    EXPECT_EQ(fit.camera.projection, Projection::Orthographic);
    EXPECT_NEAR(fit.camera.ymag, kFrameMargin * std::sqrt(3.0f), 1e-4f);  // the bounding sphere fits
    EXPECT_GT(fit.camera.zfar, fit.camera.znear);
    const float distance = glm::length(eyeOf(fit.camera));
    EXPECT_GE(fit.camera.zfar, distance + std::sqrt(3.0f));  // the whole model is before the far plane

    const Scene given = mustParse(R"({"camera": {"type": "orthographic", "ymag": 3, "near": 1, "far": 50,
                                                "lookAt": {"eye": [0, 0, 10], "target": [0, 0, 0]}}})");
    EXPECT_FLOAT_EQ(given.camera.ymag, 3.0f);
    EXPECT_FLOAT_EQ(given.camera.znear, 1.0f);
    EXPECT_FLOAT_EQ(given.camera.zfar, 50.0f);
}

TEST(SceneFile, GltfCamerasByNameOrIndexWithOverrides) {
    ScratchDir dir;
    dir.write("m.glb", "x");
    FakeGltf fake;
    auto load = [&](const std::string& camera) {
        const fs::path f = dir.write("scene.json", R"({"models": [{"gltf": "m.glb"}], "camera": )" + camera + "}");
        auto s = loadScene(f, fake.options());
        EXPECT_TRUE(s.ok()) << s.error();
        return s.ok() ? std::move(*s) : Scene{};
    };
    const Scene byName = load(R"({"gltf": "side"})");
    EXPECT_EQ(byName.camera.name, "side");
    expectNear(eyeOf(byName.camera), {5, 0, 0});
    EXPECT_NEAR(byName.camera.yfov, glm::radians(30.0f), kEps);
    const Scene byIndex = load(R"({"gltf": 0, "fovY": 50, "near": 0.25})");
    EXPECT_EQ(byIndex.camera.name, "front");
    EXPECT_NEAR(byIndex.camera.yfov, glm::radians(50.0f), kEps);
    EXPECT_FLOAT_EQ(byIndex.camera.znear, 0.25f);
}

// Without "type", the parameter beside "gltf" is the glTF camera's own projection's: an orthographic camera's ymag
// takes effect (it had been ignored with a warning that called the camera perspective) and fovY is the key of the
// other projection; with "type", the projection switches and takes its parameter.
TEST(SceneFile, GltfCameraOverridesFollowItsOwnProjection) {
    ScratchDir dir;
    dir.write("m.glb", "x");
    FakeGltf fake;
    fake.sideOrthographic = true;
    auto load = [&](const std::string& camera) {
        const fs::path f = dir.write("scene.json", R"({"models": [{"gltf": "m.glb"}], "camera": )" + camera + "}");
        auto s = loadScene(f, fake.options());
        EXPECT_TRUE(s.ok()) << s.error();
        return s.ok() ? std::move(*s) : Scene{};
    };
    {
        LogCapture log;
        const Scene s = load(R"({"gltf": "side", "ymag": 3})");
        EXPECT_EQ(s.camera.projection, Projection::Orthographic);
        EXPECT_FLOAT_EQ(s.camera.ymag, 3.0f);
        EXPECT_TRUE(log.messages.empty()) << log.messages[0];
    }
    {
        LogCapture log;
        const Scene s = load(R"({"gltf": "side", "fovY": 20})");
        EXPECT_EQ(s.camera.projection, Projection::Orthographic);
        EXPECT_FLOAT_EQ(s.camera.ymag, 2.0f);
        ASSERT_EQ(log.messages.size(), 1u);
        EXPECT_EQ(log.messages[0], (dir.path() / "scene.json").string() +
                                       ": /camera/fovY: does not apply to an orthographic camera; ignored");
    }
    {
        LogCapture log;
        const Scene s = load(R"({"gltf": "front", "ymag": 3})");
        EXPECT_EQ(s.camera.projection, Projection::Perspective);
        ASSERT_EQ(log.messages.size(), 1u);
        EXPECT_EQ(log.messages[0], (dir.path() / "scene.json").string() +
                                       ": /camera/ymag: does not apply to a perspective camera; ignored");
    }
    const Scene switched = load(R"({"gltf": "side", "type": "perspective", "fovY": 20})");
    EXPECT_EQ(switched.camera.projection, Projection::Perspective);
    EXPECT_NEAR(switched.camera.yfov, glm::radians(20.0f), kEps);
}

TEST(SceneFile, LightsConvertDegreesAndKeepUnits) {
    const Scene s = mustParse(R"({"lights": [
      {"type": "spot", "position": [1, 2, 3], "direction": [0, -2, 0], "intensity": 800, "range": 12,
       "innerConeAngle": 10, "outerConeAngle": 30, "color": [1, 0.9, 0.8]},
      {"type": "point", "position": [0, 4, 0], "intensity": 100},
      {"type": "directional"}
    ]})");
    ASSERT_EQ(s.model.lights.size(), 3u);
    const Light& spot = s.model.lights[0];
    EXPECT_EQ(spot.type, LightType::Spot);
    expectNear(spot.position, {1, 2, 3});
    expectNear(spot.direction, {0, -1, 0});  // normalised
    EXPECT_FLOAT_EQ(spot.intensity, 800.0f);  // candela, as given
    EXPECT_FLOAT_EQ(spot.range, 12.0f);
    EXPECT_NEAR(spot.innerConeAngle, glm::radians(10.0f), 1e-6f);
    EXPECT_NEAR(spot.outerConeAngle, glm::radians(30.0f), 1e-6f);
    EXPECT_FALSE(spot.castShadows);
    const Light& point = s.model.lights[1];
    EXPECT_EQ(point.type, LightType::Point);
    EXPECT_FLOAT_EQ(point.range, 0.0f);  // infinite
    const Light& dir = s.model.lights[2];
    EXPECT_EQ(dir.type, LightType::Directional);
    expectNear(dir.direction, {0, 0, -1});
    expectNear(dir.color, {1, 1, 1});
    EXPECT_FLOAT_EQ(dir.intensity, 1.0f);
    // Spot defaults: glTF's cone angles.
    const Scene d = mustParse(R"({"lights": [{"type": "spot"}]})");
    EXPECT_NEAR(d.model.lights[0].innerConeAngle, 0.0f, 1e-7f);
    EXPECT_NEAR(d.model.lights[0].outerConeAngle, glm::radians(45.0f), 1e-6f);
}

TEST(SceneFile, EnvironmentSourcesAndBackgrounds) {
    const Scene u1 = mustParse(R"({"environment": {"uniform": 0.5, "background": [0.1, 0.2, 0.3]}})");
    EXPECT_EQ(u1.environment.source, EnvironmentSource::Uniform);
    EXPECT_EQ(u1.environment.uniform, glm::vec3(0.5f));
    EXPECT_EQ(u1.environment.background, BackgroundKind::Color);
    expectNear(u1.environment.backgroundColor, {0.1f, 0.2f, 0.3f});
    const Scene u3 = mustParse(R"({"environment": {"uniform": [1, 2, 3], "background": "transparent"}})");
    EXPECT_EQ(u3.environment.uniform, glm::vec3(1, 2, 3));
    EXPECT_EQ(u3.environment.background, BackgroundKind::Transparent);
    const Scene blur = mustParse(R"({"environment": {"procedural": "studio", "background": {"blur": 0.25}}})");
    EXPECT_EQ(blur.environment.source, EnvironmentSource::Procedural);
    EXPECT_EQ(blur.environment.background, BackgroundKind::Blur);
    EXPECT_FLOAT_EQ(blur.environment.blurRoughness, 0.25f);
    const Scene onlyIntensity = mustParse(R"({"environment": {"intensity": 2}})");
    EXPECT_EQ(onlyIntensity.environment.source, EnvironmentSource::Procedural);
    EXPECT_FLOAT_EQ(onlyIntensity.environment.intensity, 2.0f);
    EXPECT_EQ(onlyIntensity.environment.irradiance, IrradianceSource::Cube);
    EXPECT_EQ(mustParse(R"({"environment": {"irradiance": "sh9"}})").environment.irradiance, IrradianceSource::Sh9);
    EXPECT_EQ(mustParse(R"({"environment": {"irradiance": "cube"}})").environment.irradiance, IrradianceSource::Cube);
}

TEST(SceneFile, RenderToneMappers) {
    for (ToneMapper t : {ToneMapper::Aces, ToneMapper::KhronosNeutral, ToneMapper::Agx, ToneMapper::Reinhard,
                         ToneMapper::None}) {
        const Scene s = mustParse(std::string(R"({"render": {"tonemap": ")") + toneMapperName(t) + R"("}})");
        EXPECT_EQ(s.render.tonemap, t);
        ToneMapper parsed{};
        EXPECT_TRUE(parseToneMapper(toneMapperName(t), parsed));
        EXPECT_EQ(parsed, t);
    }
    ToneMapper unchanged = ToneMapper::Agx;
    EXPECT_FALSE(parseToneMapper("filmic", unchanged));
    EXPECT_EQ(unchanged, ToneMapper::Agx);
}

TEST(SceneFile, UnknownKeysGiveOneWarningListingTheirPointers) {
    LogCapture log;
    const Scene s = mustParse(R"({
      "foo": 1,
      "render": {"width": 100, "resolution": 2},
      "models": [{"shape": "cube", "radius": 3, "material": {"colour": [1, 0, 0]}}],
      "camera": {"fov": 40, "ymag": 2, "orbit": {"distance": 3}},
      "environment": {"background": {"blur": 0.5, "a/b~c": 1}},
      "lights": [{"type": "point", "direction": [0, -1, 0]}]
    })");
    EXPECT_EQ(s.render.width, 100u);
    // A key of another kind (a sphere's radius on a cube, ymag on a perspective camera, a point light's
    // direction) is ignored with a warning that says so, each its own line (they had been listed as unknown, a
    // typo to look for); then the unknown keys in one line, in the order the reader meets them: the root,
    // render, models, camera, environment, lights. "/" and "~" are escaped as JSON pointers have them.
    ASSERT_EQ(log.messages.size(), 4u);
    EXPECT_EQ(log.messages[0], "scene.json: /models/0/radius: does not apply to a cube; ignored");
    EXPECT_EQ(log.messages[1], "scene.json: /camera/ymag: does not apply to a perspective camera; ignored");
    EXPECT_EQ(log.messages[2], "scene.json: /lights/0/direction: does not apply to a point light; ignored");
    EXPECT_EQ(log.messages[3],
              "scene.json: unknown keys ignored: /foo, /render/resolution, /models/0/material/colour, "
              "/camera/fov, /camera/orbit/distance, /environment/background/a~1b~0c");
}

// A quiet parse (the window reading back the camera it saved) says nothing: the file's warnings were said when
// it was loaded (the readback had repeated "unknown keys ignored" after every save).
TEST(SceneFile, AQuietParseGivesNoWarnings) {
    LogCapture log;
    LoadOptions quiet;
    quiet.quiet = true;
    auto s = parseScene(R"({"camera": {"fov": 40, "ymag": 2, "lookAt": {"eye": [0, 0, 3], "target": [0, 0, 0]}}})",
                        "scene.json", quiet);
    ASSERT_TRUE(s) << s.error();
    EXPECT_TRUE(log.messages.empty()) << log.messages.front();
    ASSERT_TRUE(parseScene(R"({"camera": {"fov": 40}})", "scene.json"));
    EXPECT_EQ(log.messages.size(), 1u) << "a plain parse still warns";
}

TEST(SceneFile, KeysOfOtherKindsSayTheyDoNotApply) {
    // The black-box findings: each had been "unknown keys ignored".
    const struct {
        const char* scene;
        const char* expected;
    } cases[] = {
        {R"({"models": [{"shape": "cube"}], "camera": {"type": "orthographic", "fovY": 30}})",
         "scene.json: /camera/fovY: does not apply to an orthographic camera; ignored"},
        {R"({"models": [{"shape": "sphereGrid", "material": {"metallic": 1}}]})",
         "scene.json: /models/0/material: does not apply to a sphereGrid; ignored"},
        {R"({"models": [{"shape": "sphere", "baseColor": [1, 0, 0]}]})",
         "scene.json: /models/0/baseColor: does not apply to a sphere; ignored"},
        {R"({"lights": [{"type": "directional", "position": [0, 1, 0], "range": 3}]})",
         "scene.json: /lights/0/position: does not apply to a directional light; ignored"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.scene);
        LogCapture log;
        mustParse(c.scene);
        ASSERT_FALSE(log.messages.empty());
        EXPECT_EQ(log.messages[0], c.expected);
    }
}

// A key an object repeats is one warning naming each by its pointer; the last value is used (as JSON parsers
// commonly do; the warning is what is new).
TEST(SceneFile, KeysGivenTwiceAreOneWarning) {
    LogCapture log;
    const Scene s = mustParse(R"({
      "lights": [{"type": "point", "intensity": 1, "intensity": 5},
                 {"type": "spot", "direction": [0, -1, 0], "outerConeAngle": 40, "a/b": 1, "a/b": 2}],
      "render": {"width": 100},
      "models": [{"shape": "cube"}, {"shape": "sphere", "shape": "cube", "material": {"metallic": 0, "metallic": 1}}],
      "render": {"width": 64, "height": 32}
    })");
    EXPECT_EQ(s.render.width, 64u);
    ASSERT_GE(s.model.lights.size(), 1u);
    EXPECT_EQ(s.model.lights[s.fileLightsBegin].intensity, 5.0f);
    ASSERT_GE(log.messages.size(), 1u);
    EXPECT_EQ(log.messages[0], "scene.json: keys given twice, the last value used: /lights/0/intensity, /lights/1/a~1b, "
                               "/models/1/shape, /models/1/material/metallic, /render");
}

TEST(SceneFile, SchemaKeyIsAccepted) {
    LogCapture log;
    (void)mustParse(R"({"$schema": "../scene.schema.json"})");
    EXPECT_TRUE(log.messages.empty());
}

TEST(SceneFile, GltfFileAsTheScene) {
    ScratchDir dir;
    for (const char* name : {"model.gltf", "MODEL.GLB"}) {
        const fs::path file = dir.write(name, "x");
        FakeGltf fake;
        auto s = loadScene(file, fake.options());
        ASSERT_TRUE(s.ok()) << s.error();
        ASSERT_EQ(fake.calls.size(), 1u);
        EXPECT_EQ(fake.calls[0], file);
        EXPECT_EQ(s->file, file);
        EXPECT_EQ(s->model.cameras.size(), 2u);  // kept, for --camera
        EXPECT_EQ(s->environment.source, EnvironmentSource::Procedural);
        // The framing of the bounds, even though the file has cameras.
        const Camera expected = frameBounds(s->model.bounds(), 1280.0f / 720.0f);
        expectNear(eyeOf(s->camera), eyeOf(expected), 1e-5f);
    }
}

// Directions, up vectors and quaternions of any non-zero size keep their direction. [1e20, -1e20, 0] had
// overflowed (its squared length is Inf in float): the light lit nothing and the quaternion erased the model;
// [1e-30, -1e-30, 0] had been refused as "the zero vector".
TEST(SceneFile, HugeAndTinyVectorsKeepTheirDirection) {
    const glm::vec3 diagonal = glm::normalize(glm::vec3(1, -1, 0));
    for (const std::string d : {"[1, -1, 0]", "[1e20, -1e20, 0]", "[1e-30, -1e-30, 0]", "[1e-300, -1e-300, 0]",
                                "[1e300, -1e300, 0]"}) {
        SCOPED_TRACE(d);
        const Scene s = mustParse(R"({"lights": [{"type": "directional", "direction": )" + d +
                                  R"(}, {"type": "spot", "direction": )" + d + "}]}");
        ASSERT_EQ(s.model.lights.size(), 2u);
        for (const Light& l : s.model.lights) expectNear(l.direction, diagonal);
    }
    // The up vector: only its direction counts.
    const Scene plain = mustParse(R"({"camera": {"lookAt": {"eye": [3, 1, 5], "target": [0, 0, 0]}}})");
    for (const std::string up : {"[0, 1e-30, 0]", "[0, 1e20, 0]", "[0, 1e300, 0]"}) {
        SCOPED_TRACE(up);
        const Scene s = mustParse(R"({"camera": {"lookAt": {"eye": [3, 1, 5], "target": [0, 0, 0], "up": )" + up + "}}}");
        for (int c = 0; c < 4; ++c) expectNear(glm::vec3(s.camera.world[c]), glm::vec3(plain.camera.world[c]));
    }
    // A target far away: the view direction is towards it (|target - eye|^2 had been Inf).
    const Scene far = mustParse(R"({"camera": {"lookAt": {"eye": [0, 0, 0], "target": [0, 0, -1e30]}}})");
    expectNear(forwardOf(far.camera), {0, 0, -1});
    expectNear(glm::vec3(far.camera.world[1]), {0, 1, 0});
    // Quaternions: [0, k, 0, k] is a quarter turn about +Y for every k > 0.
    const Scene q = mustParse(R"({"models": [{"shape": "cube", "rotation": [0, 1, 0, 1]},
                                             {"shape": "cube", "rotation": [0, 1e-30, 0, 1e-30]},
                                             {"shape": "cube", "rotation": [0, 1e20, 0, 1e20]},
                                             {"shape": "cube", "rotation": [0, 1e300, 0, 1e300]}]})");
    ASSERT_EQ(q.model.instances.size(), 4u);
    expectNear(glm::vec3(q.model.instances[0].world * glm::vec4(1, 0, 0, 0)), {0, 0, -1});
    for (size_t i = 1; i < 4; ++i)
        for (int c = 0; c < 4; ++c)
            expectNear(glm::vec3(q.model.instances[i].world[c]), glm::vec3(q.model.instances[0].world[c]));
}

// The camera's limits themselves load.
TEST(SceneFile, CameraLimitsLoad) {
    const Scene tiny = mustParse(R"({"camera": {"near": 1e-6, "far": 1e18, "lookAt": {"eye": [0, 0, -1e18]}}})");
    EXPECT_FLOAT_EQ(tiny.camera.znear, 1e-6f);
    EXPECT_FLOAT_EQ(tiny.camera.zfar, 1e18f);
    EXPECT_FLOAT_EQ(tiny.camera.world[3].z, -1e18f);
    const Scene ortho = mustParse(R"({"camera": {"type": "orthographic", "ymag": 1e-6, "orbit": {"radius": 1e18}}})");
    EXPECT_FLOAT_EQ(ortho.camera.ymag, 1e-6f);
    EXPECT_NEAR(ortho.camera.world[3].z, 1e18f, 1e12f);
}

TEST(SceneFile, TheBundledDefaultSceneLoadsWithoutWarnings) {
    LogCapture log;
    auto s = loadScene(fs::path(PRISM_SOURCE_DIR) / kDefaultSceneRelativePath);
    ASSERT_TRUE(s.ok()) << s.error();
    EXPECT_TRUE(log.messages.empty()) << log.messages[0];
    EXPECT_EQ(s->model.instances.size(), 26u);  // 5 x 5 spheres and the floor
    EXPECT_EQ(s->environment.source, EnvironmentSource::Procedural);
    ASSERT_EQ(s->model.lights.size(), 1u);
    EXPECT_TRUE(s->model.lights[0].castShadows);
    EXPECT_EQ(s->render.width, 1280u);
    EXPECT_EQ(s->render.height, 720u);
    EXPECT_EQ(s->render.msaa, 4u);
    EXPECT_EQ(s->render.tonemap, ToneMapper::KhronosNeutral);
    // Every sphere is in view, and the light agrees with the studio's key.
    for (const Instance& inst : s->model.instances) {
        if (inst.node == "plane") continue;
        const PixelPoint p = projectToPixel(s->camera, glm::vec3(inst.world[3]), s->render.width, s->render.height);
        EXPECT_TRUE(p.inFront);
        EXPECT_GT(p.pixel.x, 0.0f);
        EXPECT_LT(p.pixel.x, 1280.0f);
        EXPECT_GT(p.pixel.y, 0.0f);
        EXPECT_LT(p.pixel.y, 720.0f);
    }
    EXPECT_GT(glm::dot(-s->model.lights[0].direction, studioKeyDirection()), 0.99f);
}

}  // namespace
}  // namespace prism::scene
