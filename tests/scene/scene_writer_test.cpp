// The scene writer: a scene saved and loaded again has the same camera, environment, scene-file lights and
// render settings; the source document's other keys survive unchanged; paths are relative to the saved file;
// a .gltf opened directly saves as a scene file; failures name the file and leave nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "scene/camera.h"
#include "scene/scene_file.h"
#include "scene/scene_writer.h"
#include "scene_test_util.h"

namespace prism::scene {
namespace {

using Json = nlohmann::ordered_json;
using test::FakeGltf;
using test::LogCapture;
using test::ScratchDir;

constexpr float kEps = 1e-5f;

void expectNear(glm::vec3 a, glm::vec3 b, float eps = kEps) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

Json readJson(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return Json::parse(text.str());
}

// A scratch directory with the fake importer: scenes parsed as if they were DIR/scene.json, saved and loaded.
struct Bench {
    ScratchDir dir;
    FakeGltf fake;

    Scene parse(const std::string& text) {
        auto s = parseScene(text, dir.path() / "scene.json", fake.options());
        EXPECT_TRUE(s.ok()) << s.error();
        return s.ok() ? std::move(*s) : Scene{};
    }
    // Saves, then loads the file, which must give no warning (every key written is one the loader knows).
    Scene roundTrip(const Scene& scene, const fs::path& file) {
        Status saved = saveScene(scene, file);
        EXPECT_TRUE(saved.ok()) << saved.error();
        LogCapture log;
        auto s = loadScene(file, fake.options());
        EXPECT_TRUE(s.ok()) << s.error();
        EXPECT_TRUE(log.messages.empty()) << log.messages[0];
        return s.ok() ? std::move(*s) : Scene{};
    }
};

void expectSameCamera(const Camera& a, const Camera& b, float aspect) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a.world[c][r], b.world[c][r], kEps) << "world " << c << " " << r;
    EXPECT_EQ(a.projection, b.projection);
    if (a.projection == Projection::Perspective) {
        EXPECT_NEAR(a.yfov, b.yfov, 1e-6f);
        EXPECT_EQ(a.zfar > a.znear ? a.zfar : 0.0f, b.zfar);
    } else {
        EXPECT_FLOAT_EQ(a.ymag, b.ymag);
        if (a.zfar > a.znear) { EXPECT_FLOAT_EQ(a.zfar, b.zfar); }
    }
    EXPECT_FLOAT_EQ(a.znear, b.znear);
    // What the renderer uses, whatever the fields: the same matrices.
    const glm::mat4 pa = projectionMatrix(a, aspect), pb = projectionMatrix(b, aspect);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(pa[c][r], pb[c][r], kEps * std::max(1.0f, std::abs(pa[c][r])));
    const glm::mat4 va = viewMatrix(a), vb = viewMatrix(b);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(va[c][r], vb[c][r], kEps * std::max(1.0f, std::abs(va[c][r])));
}

Camera withProjection(Camera c, Projection p, float fovDeg, float ymag, float znear, float zfar) {
    c.projection = p;
    c.yfov = glm::radians(fovDeg);
    c.ymag = ymag;
    c.znear = znear;
    c.zfar = zfar;
    return c;
}

TEST(SceneWriter, CamerasComeBackTheSame) {
    Bench b;
    Scene scene = b.parse(R"({"models": [{"shape": "sphere", "translation": [0, 1, 0]}],
                              "camera": {"orbit": {"theta": 10}}, "render": {"width": 800, "height": 600}})");
    const glm::vec3 centre(0, 1, 0);
    const struct {
        const char* what;
        Camera camera;
    } cases[] = {
        {"orbit, infinite far",
         withProjection(orbitCamera(centre, 37, 61, 4.5f), Projection::Perspective, 30, 1, 0.2f, 0)},
        {"orbit, far 80", withProjection(orbitCamera(centre, -120, 100, 3), Projection::Perspective, 60, 1, 0.01f, 80)},
        {"rolled",
         withProjection(lookAtCamera({3, -2, 7}, centre, {1, 1, 0}), Projection::Perspective, 70, 1, 0.5f, 0)},
        {"straight down", withProjection(orbitCamera(centre, 0, 0, 5), Projection::Perspective, 45, 1, 0.1f, 0)},
        {"straight up", withProjection(orbitCamera(centre, 30, 180, 5), Projection::Perspective, 45, 1, 0.1f, 0)},
        {"far from the origin", withProjection(lookAtCamera({1000, 50, -300}, {990, 40, -290}), Projection::Perspective,
                                               20, 1, 1, 5000)},
        {"looking away from the model", withProjection(lookAtCamera({0, 1, 5}, {0, 1, 10}), Projection::Perspective, 45,
                                                       1, 0.1f, 0)},
        {"orthographic", withProjection(orbitCamera(centre, 45, 45, 10), Projection::Orthographic, 45, 2.5f, 0.5f, 40)},
        {"orthographic, default depth", withProjection(orbitCamera(centre, 200, 30, 10), Projection::Orthographic, 45,
                                                       0.75f, 2, 0)},
    };
    const fs::path file = b.dir.path() / "saved.json";
    for (const auto& c : cases) {
        SCOPED_TRACE(c.what);
        scene.camera = c.camera;
        const Scene loaded = b.roundTrip(scene, file);
        expectSameCamera(c.camera, loaded.camera, 800.0f / 600.0f);
        // Made by lookAtCamera (orbit included), the camera keeps its numbers and comes back bit for bit: the
        // window's screenshot of a saved view is the headless render of the saved file.
        EXPECT_EQ(loaded.camera.world, c.camera.world);
        // The placement is the writer's: the source's orbit is gone.
        const Json saved = readJson(file).at("camera");
        EXPECT_TRUE(saved.contains("lookAt"));
        EXPECT_FALSE(saved.contains("orbit"));
        EXPECT_EQ(saved.contains("fovY"), c.camera.projection == Projection::Perspective);
        EXPECT_EQ(saved.contains("ymag"), c.camera.projection == Projection::Orthographic);
    }
    // The target is where the view ray passes the model's centre, when it is in front.
    scene.camera = orbitCamera(centre, 37, 61, 4.5f);
    ASSERT_TRUE(saveScene(scene, file).ok());
    EXPECT_EQ(readJson(file).at("camera").at("lookAt").at("target"), Json::array({0.0, 1.0, 0.0}));
}

TEST(SceneWriter, AGltfCameraSavesAsItsView) {
    Bench b;
    b.dir.write("m.glb", "x");
    const Scene scene =
        b.parse(R"({"models": [{"gltf": "m.glb", "translation": [1, 2, 3]}], "camera": {"gltf": "side"}})");
    const Scene loaded = b.roundTrip(scene, b.dir.path() / "saved.json");
    expectSameCamera(scene.camera, loaded.camera, 1280.0f / 720.0f);
    expectNear(glm::vec3(loaded.camera.world[3]), {6, 2, 3});
}

TEST(SceneWriter, AGltfCameraWithItsOwnAspectRatioSavesAsItself) {
    // A lookAt cannot carry the camera's aspect ratio (scene files have none): the camera is named by its index,
    // and loads as it was, bit for bit. At the image's own aspect the view is written, as for any camera.
    Bench b;
    b.fake.sideAspect = 1;
    b.dir.write("m.glb", "x");
    const Scene scene = b.parse(R"({"models": [{"gltf": "m.glb", "translation": [1, 2, 3]}], "camera": {"gltf": "side"},
                                    "render": {"width": 800, "height": 600}})");
    ASSERT_EQ(scene.camera.aspectRatio, 1.0f);
    const fs::path file = b.dir.path() / "saved.json";
    const Scene loaded = b.roundTrip(scene, file);
    EXPECT_EQ(readJson(file).at("camera"), Json::object({{"gltf", 1}}));
    EXPECT_EQ(loaded.camera.world, scene.camera.world);
    EXPECT_EQ(loaded.camera.aspectRatio, 1.0f);

    b.fake.sideAspect = 800.0f / 600.0f;
    const Scene same = b.parse(R"({"models": [{"gltf": "m.glb"}], "camera": {"gltf": "side"},
                                   "render": {"width": 800, "height": 600}})");
    ASSERT_TRUE(saveScene(same, file).ok());
    EXPECT_TRUE(readJson(file).at("camera").contains("lookAt"));
}

TEST(SceneWriter, EnvironmentsComeBackTheSame) {
    Bench b;
    const fs::path hdr = b.dir.write("env/sky.hdr", "x");
    const fs::path ibl = b.dir.write("bake/ibl.json", "{}");
    fs::create_directories(b.dir.path() / "sub");
    Scene scene = b.parse(R"({"environment": {"hdr": "env/sky.hdr"}})");
    auto env = [](EnvironmentSource source, fs::path file, glm::vec3 uniform, BackgroundKind bg,
                  IrradianceSource irradiance = IrradianceSource::Cube) {
        Environment e;
        e.irradiance = irradiance;
        e.source = source;
        e.file = std::move(file);
        e.uniform = uniform;
        e.intensity = 2.5f;
        e.rotationDegrees = -30.25f;
        e.background = bg;
        e.backgroundColor = {0.1f, 0.2f, 0.3f};
        e.blurRoughness = 0.25f;
        return e;
    };
    const Environment cases[] = {
        env(EnvironmentSource::Hdr, hdr, glm::vec3(1), BackgroundKind::Skybox),
        env(EnvironmentSource::Ibl, ibl, glm::vec3(1), BackgroundKind::Transparent),
        env(EnvironmentSource::Uniform, {}, glm::vec3(0.5f), BackgroundKind::Color),
        env(EnvironmentSource::Uniform, {}, {1, 2, 3}, BackgroundKind::Blur),
        env(EnvironmentSource::Procedural, {}, glm::vec3(1), BackgroundKind::Skybox),
        env(EnvironmentSource::Procedural, {}, glm::vec3(1), BackgroundKind::Skybox, IrradianceSource::Sh9),
    };
    for (const char* name : {"saved.json", "sub/saved.json"}) {
        for (const Environment& e : cases) {
            SCOPED_TRACE(std::string(name) + ", source " + std::to_string(int(e.source)) + ", background " +
                         std::to_string(int(e.background)));
            scene.environment = e;
            const Scene loaded = b.roundTrip(scene, b.dir.path() / name);
            const Environment& l = loaded.environment;
            EXPECT_EQ(l.source, e.source);
            EXPECT_EQ(l.file, e.file);
            if (e.source == EnvironmentSource::Uniform) { EXPECT_EQ(l.uniform, e.uniform); }
            EXPECT_FLOAT_EQ(l.intensity, e.intensity);
            EXPECT_FLOAT_EQ(l.rotationDegrees, e.rotationDegrees);
            EXPECT_EQ(l.background, e.background);
            if (e.background == BackgroundKind::Color) { EXPECT_EQ(l.backgroundColor, e.backgroundColor); }
            if (e.background == BackgroundKind::Blur) { EXPECT_FLOAT_EQ(l.blurRoughness, e.blurRoughness); }
            EXPECT_EQ(l.irradiance, e.irradiance);
        }
    }
    // Relative to the saved file.
    scene.environment = cases[0];
    ASSERT_TRUE(saveScene(scene, b.dir.path() / "sub/saved.json").ok());
    EXPECT_EQ(readJson(b.dir.path() / "sub/saved.json").at("environment").at("hdr"), "../env/sky.hdr");
    ASSERT_TRUE(saveScene(scene, b.dir.path() / "saved.json").ok());
    EXPECT_EQ(readJson(b.dir.path() / "saved.json").at("environment"),
              Json::parse(R"({"hdr": "env/sky.hdr", "intensity": 2.5, "rotation": -30.25, "background": "skybox"})"));
}

TEST(SceneWriter, PathsSharingOnlyTheRootAreWrittenAbsolute) {
    Bench b;
    const fs::path elsewhere = fs::temp_directory_path() / ("prism-scene-writer-" + std::to_string(::getpid()));
    const fs::path tmp = elsewhere.relative_path(), scratch = fs::absolute(b.dir.path()).relative_path();
    if (*tmp.begin() == *scratch.begin())
        GTEST_SKIP() << "the scratch directory is under " << elsewhere.parent_path();
    fs::create_directories(elsewhere);
    const fs::path hdr = elsewhere / "sky.hdr";
    std::ofstream(hdr) << "x";
    Scene scene = b.parse("{}");
    scene.environment.source = EnvironmentSource::Hdr;
    scene.environment.file = hdr;
    const Scene loaded = b.roundTrip(scene, b.dir.path() / "saved.json");
    EXPECT_EQ(readJson(b.dir.path() / "saved.json").at("environment").at("hdr"), hdr.string());
    EXPECT_EQ(loaded.environment.file, hdr);
    fs::remove_all(elsewhere);
}

TEST(SceneWriter, FileLightsComeBackAfterTheModelsOwn) {
    Bench b;
    b.dir.write("m.glb", "x");
    Scene scene = b.parse(R"({"models": [{"gltf": "m.glb"}], "lights": [
      {"type": "directional", "direction": [-1, -1, -1], "color": [1, 0.5, 0.25], "intensity": 3, "shadows": true},
      {"type": "point", "position": [0, 4, 0], "intensity": 100, "range": 12},
      {"type": "spot", "position": [1, 2, 3], "direction": [0, -1, 0], "intensity": 800, "innerConeAngle": 10,
       "outerConeAngle": 30},
      {"type": "point"}
    ]})");
    ASSERT_EQ(scene.model.lights.size(), 5u);
    EXPECT_EQ(scene.fileLightsBegin, 1u);  // after the glTF model's light
    scene.model.lights[3].intensity = 42;
    scene.model.lights[3].range = 7.5f;
    Light added;  // an interactively added light is the scene's too
    added.type = LightType::Spot;
    added.position = {-1, 5, 2};
    added.direction = glm::vec3(robustNormalize(glm::dvec3(1, -2, 0.5)));  // as the loader and the panel make them
    added.innerConeAngle = glm::radians(5.5f);
    added.outerConeAngle = glm::radians(90.0f);
    added.castShadows = true;
    scene.model.lights.push_back(added);

    const fs::path file = b.dir.path() / "saved.json";
    const Scene loaded = b.roundTrip(scene, file);
    EXPECT_EQ(readJson(file).at("lights").size(), 5u);  // the glTF light is not written: it comes with its model
    ASSERT_EQ(loaded.model.lights.size(), scene.model.lights.size());
    EXPECT_EQ(loaded.fileLightsBegin, 1u);
    EXPECT_EQ(loaded.model.lights[0].name, "gltf light");
    for (size_t i = 1; i < scene.model.lights.size(); ++i) {
        SCOPED_TRACE("light " + std::to_string(i));
        const Light &a = scene.model.lights[i], &l = loaded.model.lights[i];
        EXPECT_EQ(l.type, a.type);
        EXPECT_EQ(l.color, a.color);
        EXPECT_FLOAT_EQ(l.intensity, a.intensity);
        if (a.type != LightType::Directional) { EXPECT_EQ(l.position, a.position); }
        if (a.type != LightType::Point) { EXPECT_EQ(l.direction, a.direction); }
        EXPECT_FLOAT_EQ(l.range, a.range);
        if (a.type == LightType::Spot) {
            EXPECT_NEAR(l.innerConeAngle, a.innerConeAngle, 1e-6f);
            EXPECT_NEAR(l.outerConeAngle, a.outerConeAngle, 1e-6f);
        }
        EXPECT_EQ(l.castShadows, a.castShadows);
    }
    // Without file lights the key goes.
    scene.model.lights.resize(1);
    ASSERT_TRUE(saveScene(scene, file).ok());
    EXPECT_FALSE(readJson(file).contains("lights"));
}

TEST(SceneWriter, LightDirectionsComeBackBitForBit) {
    // The default scene's sun as loaded ([0.55, -0.6, -0.6] normalised) and 2999 other unit vectors: each must load
    // as the same float vector, or the
    // window's screenshot is not the headless render of its save (the sun's had come back an ulp off: 18 pixels
    // of shadow differed).
    Bench b;
    Scene scene = b.parse(R"({"models": [{"shape": "sphere"}],
                              "lights": [{"type": "directional", "direction": [0.55, -0.6, -0.6]}]})");
    uint32_t state = 12345;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24) * 2.0f - 1.0f;
    };
    while (scene.model.lights.size() < 3000) {
        Light l;
        l.type = scene.model.lights.size() % 2 ? LightType::Directional : LightType::Spot;
        // Rounded from the unit sphere in double, as the loader and the panel's azimuth / elevation editor make
        // them (a float glm::normalize may leave a vector further off the sphere than any load gives).
        const glm::dvec3 v(next(), next(), next());
        if (glm::length(v) < 1e-3) continue;
        l.direction = glm::vec3(robustNormalize(v));
        if (scene.model.lights.size() % 3 == 0) l.direction = glm::vec3(robustNormalize(v * 1e-30));
        scene.model.lights.push_back(l);
    }
    const Scene loaded = b.roundTrip(scene, b.dir.path() / "saved.json");
    ASSERT_EQ(loaded.model.lights.size(), scene.model.lights.size());
    size_t differ = 0;
    for (size_t i = 0; i < scene.model.lights.size(); ++i)
        if (loaded.model.lights[i].direction != scene.model.lights[i].direction) ++differ;
    EXPECT_EQ(differ, 0u) << "of " << scene.model.lights.size();
    EXPECT_EQ(loaded.model.lights[0].direction, scene.model.lights[0].direction) << "the default scene's sun";
}

TEST(SceneWriter, RenderSettingsComeBackTheSame) {
    Bench b;
    Scene scene = b.parse(R"({"render": {"width": 64, "height": 64, "output": "old.png"}})");
    const fs::path file = b.dir.path() / "saved.json";
    for (ToneMapper t : {ToneMapper::Aces, ToneMapper::KhronosNeutral, ToneMapper::Agx, ToneMapper::Reinhard,
                         ToneMapper::None}) {
        SCOPED_TRACE(toneMapperName(t));
        scene.render = {333, 777, 2, -1.25f, t, b.dir.path() / "out/image.exr"};
        const Scene loaded = b.roundTrip(scene, file);
        EXPECT_EQ(loaded.render.width, 333u);
        EXPECT_EQ(loaded.render.height, 777u);
        EXPECT_EQ(loaded.render.msaa, 2u);
        EXPECT_FLOAT_EQ(loaded.render.exposure, -1.25f);
        EXPECT_EQ(loaded.render.tonemap, t);
        EXPECT_EQ(loaded.render.output, b.dir.path() / "out/image.exr");
    }
    EXPECT_EQ(readJson(file).at("render").at("output"), "out/image.exr");
    scene.render.output.clear();  // unset: the key goes, the caller picks the output
    const Scene loaded = b.roundTrip(scene, file);
    EXPECT_TRUE(loaded.render.output.empty());
    EXPECT_FALSE(readJson(file).at("render").contains("output"));
}

TEST(SceneWriter, KeysTheWriterDoesNotOwnSurviveUnchanged) {
    Bench b;
    b.dir.write("assets/m.glb", "x");
    const std::string source = R"({
      "$schema": "../scene.schema.json",
      "notes": {"by": "hand", "list": [1, {"a": null}]},
      "models": [
        {"gltf": "assets/m.glb", "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 7,8,9,1]},
        {"shape": "sphere", "radius": 2, "segments": 12, "translation": [0, 5, 0],
         "material": {"name": "red", "baseColor": [1, 0, 0], "metallic": 1, "roughness": 0.25, "alphaMode": "MASK"}},
        {"shape": "sphereGrid", "rows": 2, "columns": 3, "baseColor": [0.9, 0.6, 0.3, 1]}
      ],
      "camera": {"type": "perspective", "fovY": 45, "orbit": {"theta": 0, "phi": 90, "radius": 3}},
      "render": {"width": 640, "height": 480}
    })";
    LogCapture log;  // "notes" is unknown: one warning per load
    Scene scene = b.parse(source);
    scene.camera = orbitCamera({0, 0, 0}, 90, 45, 6);

    const fs::path file = b.dir.path() / "saved.json";
    ASSERT_TRUE(saveScene(scene, file).ok());
    const Json original = Json::parse(source), saved = readJson(file);
    for (const char* key : {"$schema", "notes", "models"}) {
        SCOPED_TRACE(key);
        ASSERT_TRUE(saved.contains(key));
        EXPECT_EQ(saved.at(key), original.at(key));
        EXPECT_EQ(saved.at(key).dump(), original.at(key).dump());  // key order and number forms too
    }
    // The source's order, the sections it lacked appended.
    std::vector<std::string> keys;
    for (auto it = saved.begin(); it != saved.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"$schema", "notes", "models", "camera", "render", "environment"}));

    auto loaded = loadScene(file, b.fake.options());
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    EXPECT_EQ(loaded->model.instances.size(), scene.model.instances.size());
    EXPECT_EQ(loaded->model.materials.size(), scene.model.materials.size());
    EXPECT_EQ(b.fake.calls.back(), b.dir.path() / "assets/m.glb");
    expectSameCamera(scene.camera, loaded->camera, 640.0f / 480.0f);
}

// Inside the sections the writer rewrites (camera, environment, each light, render), the keys the loader does
// not know stay too, after the written ones; a known key the writer leaves out is not brought back from the file.
TEST(SceneWriter, UnknownKeysInsideTheWrittenSectionsSurvive) {
    Bench b;
    const std::string source = R"({
      "camera": {"type": "perspective", "fovY": 45, "x-rig": "crane", "lookAt": {"eye": [0, 0, 5], "target": [0, 0, 0]}},
      "environment": {"uniform": 0.5, "x-note": {"from": "studio"}},
      "lights": [{"type": "point", "position": [0, 2, 0], "range": 4, "x-id": 7},
                 {"type": "directional", "direction": [0, -1, 0], "x-id": 8}],
      "render": {"width": 320, "height": 180, "x-farm": [1, 2]}
    })";
    LogCapture log;  // the x- keys are unknown: one warning per load
    Scene scene = b.parse(source);
    scene.model.lights[scene.fileLightsBegin].range = 0;  // edited to infinite: "range" is left out
    const fs::path file = b.dir.path() / "saved.json";
    ASSERT_TRUE(saveScene(scene, file).ok());
    const Json saved = readJson(file);
    EXPECT_EQ(saved.at("camera").at("x-rig"), "crane");
    EXPECT_EQ(saved.at("environment").at("x-note"), Json::parse(R"({"from": "studio"})"));
    EXPECT_EQ(saved.at("lights").at(0).at("x-id"), 7);
    EXPECT_EQ(saved.at("lights").at(1).at("x-id"), 8);
    EXPECT_FALSE(saved.at("lights").at(0).contains("range"));
    EXPECT_EQ(saved.at("render").at("x-farm"), Json::parse("[1, 2]"));
    // After the written keys.
    EXPECT_EQ(std::prev(saved.at("render").end()).key(), "x-farm");
    auto loaded = loadScene(file, b.fake.options());
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    EXPECT_EQ(loaded->model.lights.size(), scene.model.lights.size());
}

TEST(SceneWriter, SavingElsewhereRebasesTheModelsPaths) {
    Bench b;
    b.dir.write("assets/m.glb", "x");
    const Scene scene = b.parse(R"({"$schema": "../scene.schema.json",
      "models": [{"gltf": "assets/m.glb"}, {"shape": "cube", "size": 2}]})");
    fs::create_directories(b.dir.path() / "out/deep");
    const fs::path file = b.dir.path() / "out/deep/saved.json";
    const Scene loaded = b.roundTrip(scene, file);
    const Json saved = readJson(file);
    EXPECT_EQ(saved.at("$schema"), "../../../scene.schema.json");
    EXPECT_EQ(saved.at("models"), Json::parse(R"([{"gltf": "../../assets/m.glb"}, {"shape": "cube", "size": 2}])"));
    EXPECT_EQ(b.fake.calls.back(), b.dir.path() / "assets/m.glb");
    EXPECT_EQ(loaded.model.instances.size(), scene.model.instances.size());
}

TEST(SceneWriter, AGltfOpenedDirectlySavesAsASceneFile) {
    Bench b;
    const fs::path model = b.dir.write("model.glb", "x");
    auto opened = loadScene(model, b.fake.options());
    ASSERT_TRUE(opened.ok()) << opened.error();
    Scene scene = std::move(*opened);
    EXPECT_TRUE(scene.sourceText.empty());
    EXPECT_EQ(scene.fileLightsBegin, 1u);  // the model's light is not the scene file's
    scene.camera = orbitCamera({0, 0, 0}, 20, 70, 2.5f);
    scene.environment.source = EnvironmentSource::Uniform;
    scene.environment.uniform = glm::vec3(0.75f);

    const fs::path file = b.dir.path() / "model.json";
    const Scene loaded = b.roundTrip(scene, file);
    const Json saved = readJson(file);
    std::vector<std::string> keys;
    for (auto it = saved.begin(); it != saved.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"models", "camera", "environment", "render"}));
    EXPECT_EQ(saved.at("models"), Json::parse(R"([{"gltf": "model.glb"}])"));
    EXPECT_EQ(b.fake.calls.back(), model);
    expectSameCamera(scene.camera, loaded.camera, 1280.0f / 720.0f);
    EXPECT_EQ(loaded.environment.uniform, glm::vec3(0.75f));
    EXPECT_EQ(loaded.model.lights.size(), 1u);

    // Models replaced by drag and drop: no source document, the caller names the files.
    scene.sourceText.clear();
    const fs::path a = b.dir.write("drop/a.gltf", "x"), c = b.dir.write("drop/c.glb", "x");
    auto doc = sceneToJson(scene, file, {a, c});
    ASSERT_TRUE(doc.ok()) << doc.error();
    EXPECT_EQ(doc->at("models"), Json::parse(R"([{"gltf": "drop/a.gltf"}, {"gltf": "drop/c.glb"}])"));
}

TEST(SceneWriter, AnUnwritablePathFailsNamingItAndLeavesNothing) {
    Bench b;
    const Scene scene = b.parse("{}");
    const fs::path missing = b.dir.path() / "missing/scene.json";
    Status s = saveScene(scene, missing);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().find(missing.string()), std::string::npos) << s.error();
    EXPECT_FALSE(fs::exists(missing.parent_path()));

    // A directory in the way: the rename fails after the temporary was written, which must go as well.
    const fs::path taken = b.dir.path() / "taken.json";
    fs::create_directories(taken);
    s = saveScene(scene, taken);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().find(taken.string()), std::string::npos) << s.error();
    EXPECT_TRUE(fs::is_directory(taken));
    EXPECT_TRUE(fs::is_empty(taken));
    std::vector<fs::path> left;
    for (const auto& e : fs::directory_iterator(b.dir.path())) left.push_back(e.path().filename());
    EXPECT_EQ(left, std::vector<fs::path>{"taken.json"});
}

TEST(SceneWriter, ASourceThatIsNotAnObjectIsAnError) {
    Scene scene;
    scene.file = "broken.json";
    scene.sourceText = "[1, 2]";
    auto doc = sceneToJson(scene, "out.json");
    ASSERT_FALSE(doc.ok());
    EXPECT_NE(doc.error().find("broken.json"), std::string::npos) << doc.error();
}

TEST(SceneWriter, TheTextIsCompactWithShortestNumbers) {
    Scene scene;
    scene.render.exposure = 0.1f;
    scene.camera = withProjection(lookAtCamera({0, 0, 5}, {0, 0, 0}), Projection::Perspective, 45, 1, 0.1f, 0);
    auto doc = sceneToJson(scene, "out.json");
    ASSERT_TRUE(doc.ok()) << doc.error();
    const std::string text = formatSceneJson(*doc);
    const char* render =
        R"("render": {"width": 1280, "height": 720, "msaa": 4, "exposure": 0.1, "tonemap": "khronos-neutral"})";
    EXPECT_NE(text.find(render), std::string::npos) << text;
    EXPECT_NE(text.find(R"("eye": [0.0, 0.0, 5.0])"), std::string::npos) << text;
    EXPECT_NE(text.find(R"("near": 0.1)"), std::string::npos) << text;
    EXPECT_EQ(text.back(), '\n');
    EXPECT_EQ(Json::parse(text), *doc);
    // Angles: the shortest degrees that give the same radians, not glm::degrees' 30.000002.
    scene.camera.yfov = glm::radians(30.0f);
    Light spot;
    spot.type = LightType::Spot;
    spot.innerConeAngle = glm::radians(12.5f);
    spot.outerConeAngle = glm::radians(30.0f);
    scene.model.lights = {spot};
    doc = sceneToJson(scene, "out.json");
    ASSERT_TRUE(doc.ok()) << doc.error();
    EXPECT_EQ(doc->at("camera").at("fovY"), 30.0);
    EXPECT_EQ(doc->at("lights").at(0).at("innerConeAngle"), 12.5);
    EXPECT_EQ(doc->at("lights").at(0).at("outerConeAngle"), 30.0);
}

}  // namespace
}  // namespace prism::scene
