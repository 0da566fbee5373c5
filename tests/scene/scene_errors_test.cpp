// Scene files that must not load: each gives exactly one line, "FILE: /pointer: problem" (or "FILE: line L
// column C: ..." for syntax), and no scene.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "scene/scene_file.h"
#include "scene_test_util.h"

namespace prism::scene {
namespace {

using test::FakeGltf;
using test::LogCapture;
using test::ScratchDir;

std::string errorOf(const std::string& text, const LoadOptions& options = {}) {
    auto s = parseScene(text, "scene.json", options);
    if (s.ok()) return "(loaded)";
    EXPECT_EQ(s.error().find('\n'), std::string::npos) << s.error();
    return s.error();
}

struct Case {
    const char* document;
    const char* message;
};

TEST(SceneFileErrors, EveryBadValueNamesItsPointer) {
    const Case cases[] = {
        // The document and its sections.
        {R"([])", "scene.json: /: expected object"},
        {R"({"models": {}})", "scene.json: /models: expected array"},
        {R"({"lights": 3})", "scene.json: /lights: expected array"},
        {R"({"camera": []})", "scene.json: /camera: expected object"},
        {R"({"environment": "studio"})", "scene.json: /environment: expected object"},
        {R"({"render": null})", "scene.json: /render: expected object"},
        // render
        {R"({"render": {"width": 0}})", "scene.json: /render/width: must be in 1..16384, got 0"},
        {R"({"render": {"height": 16385}})", "scene.json: /render/height: must be in 1..16384, got 16385"},
        {R"({"render": {"width": -5}})", "scene.json: /render/width: must be in 1..16384, got -5"},
        {R"({"render": {"width": 12.5}})", "scene.json: /render/width: expected integer"},
        {R"({"render": {"width": "1280"}})", "scene.json: /render/width: expected integer"},
        {R"({"render": {"msaa": 3}})", "scene.json: /render/msaa: must be 1, 2, 4 or 8, got 3"},
        {R"({"render": {"exposure": "high"}})", "scene.json: /render/exposure: expected number"},
        {R"({"render": {"exposure": 1e300}})", "scene.json: /render/exposure: number 1e+300 is beyond single precision's range (about 3.4e38)"},
        // 2^200 is no float: the picture would be NaN (config::kMaxExposureEv)
        {R"({"render": {"exposure": 200}})", "scene.json: /render/exposure: must be in [-64, 64], got 200"},
        {R"({"render": {"tonemap": "filmic"}})",
         "scene.json: /render/tonemap: unknown value 'filmic' (allowed: aces, khronos-neutral, agx, reinhard, none)"},
        {R"({"render": {"tonemap": 1}})", "scene.json: /render/tonemap: expected string"},
        {R"({"render": {"output": 7}})", "scene.json: /render/output: expected string"},
        {R"({"render": {"output": ""}})", "scene.json: /render/output: empty path"},
        // The scene file's error, not a usage error of the command line (it had said "x.txt: output must be .png
        // or .exr (see --help)", exit 2)
        {R"({"render": {"output": "x.txt"}})", "scene.json: /render/output: 'x.txt' must be a .png or .exr file"},
        {R"({"render": {"output": "out/image"}})", "scene.json: /render/output: 'out/image' must be a .png or .exr file"},
        // models
        {R"({"models": [7]})", "scene.json: /models/0: expected object"},
        {R"({"models": [{"shape": "cube"}, {"gltf": "a.glb", "shape": "cube"}]})",
         "scene.json: /models/1: has both gltf and shape (give one)"},
        {R"({"models": [{"translation": [0, 0, 0]}]})",
         "scene.json: /models/0: needs gltf (a file) or shape (sphere, cube, plane, sphereGrid)"},
        // Beyond float's reach (a sphere of scale 1e20 had rendered as one flat colour, with exit 0).
        {R"({"models": [{"shape": "cube"}, {"shape": "sphere", "scale": 1e20}]})",
         "scene.json: /models/1: the model reaches 5e+19 in world space, beyond the 1e+18 that float positions and "
         "distances hold"},
        {R"({"models": [{"shape": "cube", "translation": [0, -1e20, 0]}]})",
         "scene.json: /models/0: the model reaches 1e+20 in world space, beyond the 1e+18 that float positions and "
         "distances hold"},
        {R"({"models": [{"shape": "cube", "matrix": [1e30, 0, 0, 0, 0, 1e30, 0, 0, 0, 0, 1e30, 0, 0, 0, 0, 1]}]})",
         "scene.json: /models/0: the model reaches 5e+29 in world space, beyond the 1e+18 that float positions and "
         "distances hold"},
        {R"({"models": [{"shape": "torus"}]})",
         "scene.json: /models/0/shape: unknown value 'torus' (allowed: sphere, cube, plane, sphereGrid)"},
        {R"({"models": [{"gltf": 3}]})", "scene.json: /models/0/gltf: expected string"},
        // A NUL ends a file name for the system: these had loaded a.glb and written EXR bytes into x.png.
        {R"({"models": [{"gltf": "a.glb\u0000.gltf"}]})",
         "scene.json: /models/0/gltf: a path must not hold a NUL character (\\u0000)"},
        {R"({"render": {"output": "x.png\u0000.exr"}})",
         "scene.json: /render/output: a path must not hold a NUL character (\\u0000)"},
        {R"({"models": [{"shape": "sphere", "radius": -1}]})", "scene.json: /models/0/radius: must be > 0, got -1"},
        {R"({"models": [{"shape": "sphere", "radius": 0}]})", "scene.json: /models/0/radius: must be > 0, got 0"},
        {R"({"models": [{"shape": "sphere", "segments": 2.5}]})", "scene.json: /models/0/segments: expected integer"},
        {R"({"models": [{"shape": "sphere", "segments": 2}]})", "scene.json: /models/0/segments: must be in 3..1024, got 2"},
        {R"({"models": [{"shape": "cube", "size": 0}]})", "scene.json: /models/0/size: must be > 0, got 0"},
        {R"({"models": [{"shape": "plane", "size": "big"}]})", "scene.json: /models/0/size: expected number"},
        {R"({"models": [{"shape": "sphereGrid", "rows": 0}]})", "scene.json: /models/0/rows: must be in 1..64, got 0"},
        {R"({"models": [{"shape": "sphereGrid", "spacing": -2}]})", "scene.json: /models/0/spacing: must be > 0, got -2"},
        {R"({"models": [{"shape": "sphereGrid", "baseColor": [1, 2, 0]}]})",
         "scene.json: /models/0/baseColor/1: must be in [0, 1], got 2"},
        {R"({"models": [{"shape": "cube", "translation": [0, 0]}]})",
         "scene.json: /models/0/translation: expected array of 3 numbers"},
        {R"({"models": [{"shape": "cube", "translation": [0, "1", 0]}]})",
         "scene.json: /models/0/translation: expected array of 3 numbers"},
        {R"({"models": [{"shape": "cube", "rotation": [0, 0, 0]}]})",
         "scene.json: /models/0/rotation: expected array of 4 numbers"},
        {R"({"models": [{"shape": "cube", "rotation": [0, 0, 0, 0]}]})",
         "scene.json: /models/0/rotation: must not be the zero quaternion"},
        {R"({"models": [{"shape": "cube", "scale": "2"}]})", "scene.json: /models/0/scale: expected array of 3 numbers"},
        {R"({"models": [{"shape": "cube", "matrix": [1, 0, 0, 1]}]})",
         "scene.json: /models/0/matrix: expected array of 16 numbers"},
        {R"({"models": [{"shape": "cube", "scale": [1, 1, 1], "matrix": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}]})",
         "scene.json: /models/0/matrix: cannot be combined with scale"},
        // A matrix must be affine (last row 0, 0, 0, 1): a w of 2 had halved the model, a projective row distorted it.
        {R"({"models": [{"shape": "cube", "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,2]}]})",
         "scene.json: /models/0/matrix: the last row (numbers 4, 8, 12, 16) must be 0, 0, 0, 1 (an affine "
         "transform), got 0, 0, 0, 2"},
        {R"({"models": [{"shape": "cube", "matrix": [1,0,0,0.5, 0,1,0,0, 0,0,1,0, 0,0,0,1]}]})",
         "scene.json: /models/0/matrix: the last row (numbers 4, 8, 12, 16) must be 0, 0, 0, 1 (an affine "
         "transform), got 0.5, 0, 0, 1"},
        {R"({"models": [{"shape": "cube", "material": []}]})", "scene.json: /models/0/material: expected object"},
        {R"({"models": [{"shape": "cube", "material": {"baseColor": [1, 1]}}]})",
         "scene.json: /models/0/material/baseColor: expected array of 3 or 4 numbers"},
        {R"({"models": [{"shape": "cube", "material": {"roughness": 1.5}}]})",
         "scene.json: /models/0/material/roughness: must be in [0, 1], got 1.5"},
        {R"({"models": [{"shape": "cube", "material": {"metallic": -0.1}}]})",
         "scene.json: /models/0/material/metallic: must be in [0, 1], got -0.1"},
        {R"({"models": [{"shape": "cube", "material": {"emissive": [0, -1, 0]}}]})",
         "scene.json: /models/0/material/emissive/1: must be >= 0, got -1"},
        {R"({"models": [{"shape": "cube", "material": {"ior": 0.5}}]})",
         "scene.json: /models/0/material/ior: must be >= 1, got 0.5"},
        {R"({"models": [{"shape": "cube", "material": {"alphaMode": "blend"}}]})",
         "scene.json: /models/0/material/alphaMode: unknown value 'blend' (allowed: OPAQUE, MASK, BLEND)"},
        {R"({"models": [{"shape": "cube", "material": {"doubleSided": 1}}]})",
         "scene.json: /models/0/material/doubleSided: expected boolean"},
        // camera
        {R"({"camera": {"type": "fisheye"}})",
         "scene.json: /camera/type: unknown value 'fisheye' (allowed: perspective, orthographic)"},
        {R"({"camera": {"fovY": 180}})", "scene.json: /camera/fovY: must be in [0.0001, 180), got 180"},
        {R"({"camera": {"fovY": 0}})", "scene.json: /camera/fovY: must be in [0.0001, 180), got 0"},
        // 1e-9 degrees had drawn half the image as background.
        {R"({"camera": {"fovY": 1e-9}})", "scene.json: /camera/fovY: must be in [0.0001, 180), got 1e-09"},
        {R"({"camera": {"type": "orthographic", "ymag": 0}})", "scene.json: /camera/ymag: must be in [1e-06, 1e+18], got 0"},
        {R"({"camera": {"near": 0}})", "scene.json: /camera/near: must be in [1e-06, 1e+18], got 0"},
        // Limits where float maths breaks: a near of 1e-10 rendered a wrong sky and clipped geometry, an ymag of
        // 1e-9 a broken image, an eye, near or far of 1e20 flat grey (squared distances leave float's range).
        {R"({"camera": {"near": 1e-10}})", "scene.json: /camera/near: must be in [1e-06, 1e+18], got 1e-10"},
        {R"({"camera": {"near": 1e20}})", "scene.json: /camera/near: must be in [1e-06, 1e+18], got 1e+20"},
        {R"({"camera": {"far": 1e20}})", "scene.json: /camera/far: must be in (0, 1e+18], got 1e+20"},
        {R"({"camera": {"type": "orthographic", "ymag": 1e-9}})",
         "scene.json: /camera/ymag: must be in [1e-06, 1e+18], got 1e-09"},
        {R"({"camera": {"type": "orthographic", "ymag": 1e20}})",
         "scene.json: /camera/ymag: must be in [1e-06, 1e+18], got 1e+20"},
        {R"({"camera": {"lookAt": {"eye": [0, 0, 1e20]}}})",
         "scene.json: /camera/lookAt/eye/2: must be in [-1e+18, 1e+18], got 1e+20"},
        {R"({"lights": [{"type": "point", "position": [0, 1e19, 0]}]})",
         "scene.json: /lights/0/position/1: must be in [-1e+18, 1e+18], got 1e+19"},
        {R"({"lights": [{"type": "spot", "position": [-2e18, 0, 0], "direction": [1, 0, 0]}]})",
         "scene.json: /lights/0/position/0: must be in [-1e+18, 1e+18], got -2e+18"},
        {R"({"camera": {"orbit": {"radius": 2e19}}})", "scene.json: /camera/orbit/radius: must be in (0, 1e+18], got 2e+19"},
        {R"({"camera": {"orbit": {"target": [0, 0, 9e17], "radius": 9e17}}})",
         "scene.json: /camera/orbit: the eye reaches 1.8e+18 in world space, beyond the 1e+18 that float positions and "
         "distances hold"},
        {R"({"camera": {"near": 1, "far": 0.5}})", "scene.json: /camera/far: must be greater than near (1), got 0.5"},
        {R"({"camera": {"lookAt": {"eye": [0, 0, 1]}, "orbit": {}}})",
         "scene.json: /camera: give one of lookAt, orbit or gltf, not lookAt and orbit"},
        {R"({"camera": {"lookAt": {"target": [0, 0, 0]}}})", "scene.json: /camera/lookAt/eye: missing"},
        {R"({"camera": {"lookAt": {"eye": [1, 2, 3], "target": [1, 2, 3]}}})",
         "scene.json: /camera/lookAt/target: must differ from eye"},
        {R"({"camera": {"lookAt": {"eye": [0, 0, 1], "up": [0, 0, 0]}}})",
         "scene.json: /camera/lookAt/up: must not be the zero vector"},
        {R"({"camera": {"orbit": {"radius": 0}}})", "scene.json: /camera/orbit/radius: must be in (0, 1e+18], got 0"},
        // The eye had landed on the target: only the background, with "no model is in the camera's view".
        {R"({"camera": {"orbit": {"target": [0, 0, 3], "radius": 1e-10}}})",
         "scene.json: /camera/orbit/radius: 1e-10 is below the float resolution of the target's coordinates"},
        {R"({"camera": {"orbit": {"phi": 190}}})", "scene.json: /camera/orbit/phi: must be in [0, 180], got 190"},
        {R"({"camera": {"orbit": {"theta": "north"}}})", "scene.json: /camera/orbit/theta: expected number"},
        {R"({"camera": {"orbit": [0, 90, 3]}})", "scene.json: /camera/orbit: expected object"},
        {R"({"$schema": 5})", "scene.json: /$schema: expected string"},
        {R"({"camera": {"gltf": "hero"}})", "scene.json: /camera/gltf: no camera named 'hero' (the models have no cameras)"},
        {R"({"camera": {"gltf": 0}})", "scene.json: /camera/gltf: no camera 0 (the models have no cameras)"},
        {R"({"camera": {"gltf": true}})",
         "scene.json: /camera/gltf: expected string (a camera name) or integer (an index)"},
        // environment
        {R"({"environment": {"uniform": 1, "procedural": "studio"}})",
         "scene.json: /environment: give one of hdr, ibl, uniform or procedural, not uniform and procedural"},
        {R"({"environment": {"procedural": "forest"}})",
         "scene.json: /environment/procedural: unknown value 'forest' (allowed: studio)"},
        {R"({"environment": {"uniform": "white"}})",
         "scene.json: /environment/uniform: expected number or array of 3 numbers"},
        {R"({"environment": {"uniform": -1}})", "scene.json: /environment/uniform: must be >= 0, got -1"},
        {R"({"environment": {"intensity": -1}})", "scene.json: /environment/intensity: must be >= 0, got -1"},
        {R"({"environment": {"rotation": [90]}})", "scene.json: /environment/rotation: expected number"},
        {R"({"environment": {"background": "black"}})",
         "scene.json: /environment/background: unknown value 'black' (allowed: skybox, transparent)"},
        {R"({"environment": {"background": 3}})",
         "scene.json: /environment/background: expected \"skybox\", \"transparent\", [r, g, b] or {\"blur\": roughness}"},
        {R"({"environment": {"background": {"blur": 2}}})",
         "scene.json: /environment/background/blur: must be in [0, 1], got 2"},
        {R"({"environment": {"hdr": ""}})", "scene.json: /environment/hdr: empty path"},
        {R"({"environment": {"irradiance": "sh3"}})",
         "scene.json: /environment/irradiance: unknown value 'sh3' (allowed: cube, sh9)"},
        {R"({"environment": {"irradiance": 9}})", "scene.json: /environment/irradiance: expected string"},
        // lights
        {R"({"lights": [{"type": "point"}, {"type": "point", "intensity": "bright"}]})",
         "scene.json: /lights/1/intensity: expected number"},
        {R"({"lights": [{"type": "point", "intensity": -1}]})", "scene.json: /lights/0/intensity: must be >= 0, got -1"},
        {R"({"lights": [{"intensity": 1}]})", "scene.json: /lights/0/type: missing"},
        {R"({"lights": [{"type": "area"}]})",
         "scene.json: /lights/0/type: unknown value 'area' (allowed: directional, point, spot)"},
        {R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})",
         "scene.json: /lights/0/direction: must not be the zero vector"},
        {R"({"lights": [{"type": "point", "color": [-1, 0, 0]}]})", "scene.json: /lights/0/color/0: must be >= 0, got -1"},
        {R"({"lights": [{"type": "point", "position": 3}]})", "scene.json: /lights/0/position: expected array of 3 numbers"},
        {R"({"lights": [{"type": "point", "range": 0}]})", "scene.json: /lights/0/range: must be > 0, got 0"},
        {R"({"lights": [{"type": "spot", "innerConeAngle": 30, "outerConeAngle": 30}]})",
         "scene.json: /lights/0/innerConeAngle: must be less than outerConeAngle (30)"},
        {R"({"lights": [{"type": "spot", "outerConeAngle": 100}]})",
         "scene.json: /lights/0/outerConeAngle: must be in (0, 90], got 100"},
        {R"({"lights": [{"type": "spot", "innerConeAngle": -5}]})",
         "scene.json: /lights/0/innerConeAngle: must be in [0, 90), got -5"},
        {R"({"lights": [{"type": "spot", "shadows": "yes"}]})", "scene.json: /lights/0/shadows: expected boolean"},
        // Values are printed as the file writes them, with the float they became where that differs ("got 0"
        // for 1e-300, and int64's end for 1e300, had been printed).
        {R"({"lights": [{"type": "spot", "outerConeAngle": 1e-300}]})",
         "scene.json: /lights/0/outerConeAngle: must be in (0, 90], got 1e-300 (0 in single precision)"},
        {R"({"lights": [{"type": "point", "range": 1e-50}]})",
         "scene.json: /lights/0/range: must be > 0, got 1e-50 (0 in single precision)"},
        {R"({"models": [{"shape": "sphereGrid", "rows": 1e300}]})", "scene.json: /models/0/rows: must be in 1..64, got 1e+300"},
        {R"({"models": [{"shape": "sphereGrid", "columns": 18446744073709551615}]})",
         "scene.json: /models/0/columns: must be in 1..64, got 18446744073709551615"},
        {R"({"render": {"width": -1e30}})", "scene.json: /render/width: must be in 1..16384, got -1e+30"},
    };
    LogCapture log;
    for (const Case& c : cases) EXPECT_EQ(errorOf(c.document), c.message) << c.document;
    EXPECT_TRUE(log.messages.empty());
}

TEST(SceneFileErrors, SyntaxErrorsGiveLineAndColumn) {
    EXPECT_EQ(errorOf("{\n  \"models\": [}\n"),
              "scene.json: line 2 column 14: syntax error while parsing value - unexpected '}'; expected '[', '{', or a literal");
    EXPECT_EQ(errorOf(""), "scene.json: line 1 column 1: syntax error while parsing value - unexpected end of input; "
                           "expected '[', '{', or a literal");
    EXPECT_EQ(errorOf("{\"render\": {\"width\": 1280,}}"),
              "scene.json: line 1 column 27: syntax error while parsing object key - unexpected '}'; expected string literal");
    // A number beyond a double: nlohmann reports it without a position (and as out_of_range, not parse_error).
    EXPECT_EQ(errorOf("{\"render\": {\"exposure\": 1e999}}"), "scene.json: number 1e999 is out of range");
    EXPECT_EQ(errorOf("{\"lights\": [{\"type\": \"point\", \"intensity\": -1e999}]}"),
              "scene.json: number -1e999 is out of range");
    // A raw newline inside a string: the message stays one line (errorOf checks) and keeps the position.
    const std::string broken = errorOf("{\"a\": \"x\ny\"}");
    EXPECT_EQ(broken.rfind("scene.json: line 2 column 0: syntax error while parsing value - invalid string", 0), 0u)
        << broken;
}

TEST(SceneFileErrors, ReferencedFilesMustExist) {
    ScratchDir dir;
    const std::string d = dir.path().string();
    dir.write("empty-bake/readme.txt", "no ibl.json here");
    const Case cases[] = {
        {R"({"models": [{"gltf": "missing.glb"}]})", "/models/0/gltf: file not found: {D}/missing.glb"},
        {R"({"models": [{"gltf": "sub/../missing.gltf"}]})", "/models/0/gltf: file not found: {D}/missing.gltf"},
        {R"({"environment": {"hdr": "sky.hdr"}})", "/environment/hdr: file not found: {D}/sky.hdr"},
        {R"({"environment": {"ibl": "bake"}})", "/environment/ibl: file not found: {D}/bake"},
        {R"({"environment": {"ibl": "empty-bake"}})", "/environment/ibl: file not found: {D}/empty-bake/ibl.json"},
        // A directory where a file belongs is said to be one ("file not found" misled).
        {R"({"environment": {"hdr": "empty-bake"}})", "/environment/hdr: is a directory, expected a file: {D}/empty-bake"},
        {R"({"models": [{"gltf": "empty-bake"}]})", "/models/0/gltf: is a directory, expected a file: {D}/empty-bake"},
    };
    for (const Case& c : cases) {
        const fs::path file = dir.write("scene.json", c.document);
        std::string expected = file.string() + ": " + c.message;
        expected.replace(expected.find("{D}"), 3, d);
        auto s = loadScene(file);
        ASSERT_FALSE(s.ok()) << c.document;
        EXPECT_EQ(s.error(), expected);
    }
    auto missing = loadScene(dir.path() / "nope.json");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().rfind((dir.path() / "nope.json").string() + ": ", 0), 0u) << missing.error();
}

TEST(SceneFileErrors, GltfImportFailuresKeepTheirMessage) {
    ScratchDir dir;
    dir.write("broken.glb", "x");
    const fs::path file = dir.write("scene.json", R"({"models": [{"shape": "cube"}, {"gltf": "broken.glb"}]})");
    LoadOptions options;
    options.importModel = [](const fs::path& p) -> Result<Model> {
        return fail("%s: accessor 3 reads past its buffer view", p.filename().c_str());
    };
    auto s = loadScene(file, options);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), file.string() + ": /models/1/gltf: broken.glb: accessor 3 reads past its buffer view");
    // A .glb given as the scene: the importer's message as it is.
    auto direct = loadScene(dir.path() / "broken.glb", options);
    ASSERT_FALSE(direct.ok());
    EXPECT_EQ(direct.error(), "broken.glb: accessor 3 reads past its buffer view");
}

TEST(SceneFileErrors, GltfCameraNotFoundListsTheAvailableOnes) {
    ScratchDir dir;
    dir.write("m.glb", "x");
    FakeGltf fake;
    for (const auto& [camera, message] : {std::pair{R"("hero")", "no camera named 'hero' (the models have 2: 'front', 'side')"},
                                          std::pair{"2", "no camera 2 (the models have 2: 'front', 'side')"},
                                          std::pair{"-1", "no camera -1 (the models have 2: 'front', 'side')"}}) {
        const fs::path file =
            dir.write("scene.json", std::string(R"({"models": [{"gltf": "m.glb"}], "camera": {"gltf": )") + camera + "}}");
        auto s = loadScene(file, fake.options());
        ASSERT_FALSE(s.ok());
        EXPECT_EQ(s.error(), file.string() + ": /camera/gltf: " + message);
    }
}

// A camera's name with a NUL in it: the list goes on past it (the message had been cut at the NUL).
TEST(SceneFileErrors, TheCameraListGoesOnPastANulInAName) {
    ScratchDir dir;
    dir.write("m.glb", "x");
    FakeGltf fake;
    fake.sideName = std::string("si\0de", 5);
    const fs::path file = dir.write("scene.json", R"({"models": [{"gltf": "m.glb"}], "camera": {"gltf": "hero"}})");
    auto s = loadScene(file, fake.options());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), file.string() + ": /camera/gltf: no camera named 'hero' (the models have 2: 'front', 'si" +
                             std::string(1, '\0') + "de')");
}

// A glTF camera that its model's placement puts beyond float's reach is refused like an eye given there.
TEST(SceneFileErrors, AGltfCameraBeyondTheWorldReachIsAnError) {
    ScratchDir dir;
    dir.write("m.glb", "x");
    FakeGltf fake;
    const fs::path file = dir.write("scene.json", R"({"models": [{"gltf": "m.glb", "scale": 3e17}], "camera": {"gltf": 0}})");
    auto s = loadScene(file, fake.options());
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), file.string() + ": /camera/gltf: the eye reaches 1.5e+18 in world space, beyond the 1e+18 that "
                                         "float positions and distances hold");
}

// The procedural shapes of a scene have a budget of triangles, checked before anything is generated: a
// schema-valid sphere grid of 64 x 64 spheres of 256 segments (266 million triangles, 23 GB) had run the
// machine out of memory. The budget is over the whole scene: the 17th sphere of 1024 segments is one too many.
TEST(SceneFileErrors, ProceduralShapesHaveATriangleBudget) {
    std::string spheres = R"({"models": [)";
    for (int i = 0; i < 17; ++i) spheres += std::string(i ? ", " : "") + R"({"shape": "sphere", "segments": 1024})";
    ASSERT_EQ(errorOf(spheres + "]}"),  // ASSERT: without the budget, the next scene exhausts the machine
              "scene.json: /models/16: this sphere makes 1046528 triangles, 17790976 with the shapes before it, "
              "beyond the 16777216 a scene's procedural shapes may make");
    // Cubes (12 triangles) and planes (2) count too.
    EXPECT_EQ(errorOf(R"({"models": [{"shape": "cube"}, {"shape": "plane"}, {"shape": "sphere", "segments": 256},
                                     {"shape": "sphereGrid", "rows": 4, "columns": 4, "segments": 1024}]})"),
              "scene.json: /models/3: this sphereGrid makes 16744448 triangles (4 x 4 spheres of 1046528), 16809486 "
              "with the shapes before it, beyond the 16777216 a scene's procedural shapes may make");
    EXPECT_EQ(errorOf(R"({"models": [{"shape": "sphereGrid", "rows": 64, "columns": 64, "segments": 256}]})"),
              "scene.json: /models/0: this sphereGrid makes 266338304 triangles (64 x 64 spheres of 65024), beyond "
              "the 16777216 a scene's procedural shapes may make");
    // Just under the budget loads: 16 spheres of 1024 segments and a cube, 16744460 triangles.
    std::string under = R"({"models": [{"shape": "cube"})";
    for (int i = 0; i < 16; ++i) under += R"(, {"shape": "sphere", "segments": 1024})";
    auto s = parseScene(under + "]}", "scene.json");
    ASSERT_TRUE(s.ok()) << s.error();
    EXPECT_EQ(s->model.triangleCount(), 16744460u);
}

// Camera names need not be unique (the same model placed twice): a name picks the first in node order, with a
// warning, and an index reaches the others.
TEST(SceneFileErrors, ADuplicateCameraNamePicksTheFirstWithAWarning) {
    ScratchDir dir;
    dir.write("m.glb", "x");
    FakeGltf fake;
    const std::string models = R"({"models": [{"gltf": "m.glb"}, {"gltf": "m.glb", "translation": [10, 0, 0]}], )";
    {
        LogCapture log;
        const fs::path file = dir.write("scene.json", models + R"("camera": {"gltf": "front"}})");
        auto s = loadScene(file, fake.options());
        ASSERT_TRUE(s.ok()) << s.error();
        EXPECT_EQ(s->camera.world[3], glm::vec4(0, 0, 5, 1));
        ASSERT_EQ(log.messages.size(), 1u);
        EXPECT_EQ(log.messages[0], file.string() + ": /camera/gltf: 2 cameras are named 'front': using the first, index 0");
    }
    LogCapture log;
    const fs::path file = dir.write("scene.json", models + R"("camera": {"gltf": 2}})");
    auto s = loadScene(file, fake.options());
    ASSERT_TRUE(s.ok()) << s.error();
    EXPECT_EQ(s->camera.world[3], glm::vec4(10, 0, 5, 1));
    EXPECT_TRUE(log.messages.empty());
}

TEST(SceneFileErrors, UnknownKeysAreStillReportedWhenAnotherKeyFails) {
    LogCapture log;
    EXPECT_EQ(errorOf(R"({"colour": 1, "render": {"msaa": 3}})"), "scene.json: /render/msaa: must be 1, 2, 4 or 8, got 3");
    ASSERT_EQ(log.messages.size(), 1u);
    EXPECT_EQ(log.messages[0], "scene.json: unknown keys ignored: /colour");
}

// Every number of a scene that uses most keys (shapes, transforms, both camera forms, the three light types,
// a blurred background), each replaced by values at the edges of its type: the scene loads, or gives one line
// naming the file; never a crash (the asan preset checks for undefined behaviour as well). Rendering such
// mutations (prism-render on each, 1407 runs) gave exit 0, 1 or 2 and one-line errors throughout; that run is
// too slow for the suite, so it is not one of its tests.
TEST(SceneFileErrors, EveryNumberAtItsEdgesLoadsOrIsAnError) {
    using Json = nlohmann::json;
    const Json base = Json::parse(R"({
      "models": [
        {"shape": "sphereGrid", "rows": 2, "columns": 3, "spacing": 1.25, "radius": 0.5, "segments": 16,
         "baseColor": [1.0, 0.71, 0.29]},
        {"shape": "plane", "size": 10, "translation": [0, -1, 0], "rotation": [0, 0, 0, 1], "scale": [1, 1, 1],
         "material": {"baseColor": [0.45, 0.45, 0.45], "metallic": 0, "roughness": 0.8}},
        {"shape": "sphere", "radius": 0.3, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 2, 0, 0, 1]}
      ],
      "camera": {"type": "perspective", "fovY": 45, "near": 0.1, "far": 100,
                 "orbit": {"target": [0, 0, 0], "theta": 10, "phi": 80, "radius": 9}},
      "environment": {"procedural": "studio", "intensity": 1.0, "rotation": 30, "background": {"blur": 0.3}},
      "lights": [
        {"type": "directional", "direction": [0.55, -0.6, -0.6], "color": [1, 0.98, 0.95], "intensity": 2,
         "shadows": true},
        {"type": "point", "position": [0, 2, 2], "intensity": 5, "range": 10},
        {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "intensity": 20, "innerConeAngle": 10,
         "outerConeAngle": 30}
      ],
      "render": {"width": 48, "height": 27, "msaa": 4, "exposure": 0, "tonemap": "aces"}})");
    Json orthographic = base;
    orthographic["camera"] = Json::parse(R"({"type": "orthographic", "ymag": 3, "near": 0.1, "far": 50,
                                       "lookAt": {"eye": [0, 2, 8], "target": [0, 0, 0], "up": [0, 1, 0]}})");
    const Json edges[] = {0, 1, -1, 2, 3, 33, 65535, 4294967295u, 4294967296u, -2147483648, 0.5, -0.5,
                          1e30, -1e30, 1e-30, 1e38, 1e39, 1e-45, 89.9999, 90, 180, 360};
    size_t loaded = 0, refused = 0;
    for (const Json* doc : {&base, static_cast<const Json*>(&orthographic)}) {
        ASSERT_TRUE(parseScene(doc->dump(), "scene.json").ok()) << doc->dump();
        std::vector<Json::json_pointer> numbers;
        auto collect = [&](auto&& self, const Json& j, const Json::json_pointer& at) -> void {
            if (j.is_number()) numbers.push_back(at);
            else if (j.is_object()) for (auto it = j.begin(); it != j.end(); ++it) self(self, *it, at / it.key());
            else if (j.is_array()) for (size_t i = 0; i < j.size(); ++i) self(self, j[i], at / i);
        };
        collect(collect, *doc, Json::json_pointer());
        for (const auto& at : numbers)
            for (const Json& v : edges) {
                Json j = *doc;
                j[at] = v;
                SCOPED_TRACE(at.to_string() + " = " + v.dump());
                auto s = parseScene(j.dump(), "scene.json");
                if (s.ok()) {
                    ++loaded;
                    EXPECT_TRUE(std::isfinite(s->render.exposure) && std::isfinite(s->environment.intensity));
                    continue;
                }
                ++refused;
                EXPECT_EQ(s.error().rfind("scene.json: ", 0), 0u) << s.error();
                EXPECT_EQ(s.error().find('\n'), std::string::npos) << s.error();
            }
    }
    std::printf("%zu loaded, %zu refused\n", loaded, refused);
    EXPECT_GT(loaded, 0u);
    EXPECT_GT(refused, 0u);
}

}  // namespace
}  // namespace prism::scene
