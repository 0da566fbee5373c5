// Golden images: scenes rendered headless on the device and compared with reviewed PNGs in tests/render/golden
// by PSNR over the 8-bit sRGB RGBA pixels. On a mismatch the test writes NAME.actual.png and NAME.diff.png
// (|difference| x 8) next to the test binary (golden-out/) and names them.
//
// Updating goldens is an explicit, reviewed step:
//   PRISM_UPDATE_GOLDENS=1 build/release/bin/prism_render_golden_tests   # writes tests/render/golden/*.png
//   then LOOK at every changed image before committing it (git diff --stat tests/render/golden).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "image/compare.h"
#include "render_fixture.h"
#include "scene/scene_file.h"

namespace prism {
namespace {

namespace fs = std::filesystem;

// 40 dB: lavapipe reproduces its own images exactly (infinite PSNR); a GPU's different texture filtering and
// float rounding stay well above it, while a wrong material, light or camera falls far below.
constexpr double kMinPsnr = 40.0;

struct GoldenCase {
    std::string name;
    std::string file;  // scene file or glTF model
    std::string camera;  // glTF camera index, or empty
};
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

void checkGolden(const GoldenCase& c) {
    auto loaded = scene::loadScene(c.file);
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    scene::Scene s = std::move(*loaded);
    s.render.width = 320;
    s.render.height = 180;
    s.render.msaa = 4;
    if (!c.camera.empty()) {
        ASSERT_LT(std::stoul(c.camera), s.model.cameras.size());
        s.camera = s.model.cameras[std::stoul(c.camera)];
    }
    test::Rendered r = test::renderScene(s, true);
    ASSERT_FALSE(r.ldr.empty());

    const fs::path golden = fs::path(PRISM_SOURCE_DIR) / "tests/render/golden" / (c.name + ".png");
    if (std::getenv("PRISM_UPDATE_GOLDENS")) {
        fs::create_directories(golden.parent_path());
        ASSERT_TRUE(image::writePng(golden, r.ldr).ok());
        std::printf("updated %s: review it before committing\n", golden.c_str());
        return;
    }
    auto expected = image::readImage(golden, {false, 4});
    ASSERT_TRUE(expected.ok()) << expected.error() << " (PRISM_UPDATE_GOLDENS=1 writes it)";
    ASSERT_EQ(expected->image.width, r.ldr.width);
    ASSERT_EQ(expected->image.height, r.ldr.height);
    auto difference = image::compareImages(expected->image, r.ldr);
    ASSERT_TRUE(difference.ok()) << c.name << ": " << difference.error();
    const double p = difference->psnr;
    if (difference->identical()) std::printf("%s: identical to the golden\n", c.name.c_str());
    else std::printf("%s: PSNR %.1f dB\n", c.name.c_str(), p);
    if (p < kMinPsnr) {
        const fs::path out = fs::path(PRISM_BINARY_DIR) / "tests/render/golden-out";
        fs::create_directories(out);
        EXPECT_TRUE(image::writePng(out / (c.name + ".actual.png"), r.ldr).ok());
        EXPECT_TRUE(image::writePng(out / (c.name + ".diff.png"), image::diffImage(r.ldr, expected->image)).ok());
        ADD_FAILURE() << c.name << ": PSNR " << p << " dB < " << kMinPsnr << " dB; wrote "
                      << (out / (c.name + ".actual.png")) << " and " << (out / (c.name + ".diff.png"));
    }
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};
TEST_P(Golden, MatchesReviewedImage) { checkGolden(GetParam()); }

const std::string kAssimp = "/usr/share/assimp/models/glTF2/";
INSTANTIATE_TEST_SUITE_P(
    Core, Golden,
    ::testing::Values(GoldenCase{"sphere_grid", PRISM_SOURCE_DIR "/renderer/scene/default/default.json", ""},
                      GoldenCase{"box_textured", kAssimp + "BoxTextured-glTF/BoxTextured.gltf", ""},
                      GoldenCase{"two_cylinder_engine", kAssimp + "2CylinderEngine-glTF-Binary/2CylinderEngine.glb", ""},
                      GoldenCase{"texture_transform", kAssimp + "textureTransform/TextureTransformTest.gltf", ""},
                      GoldenCase{"cameras_camera1", kAssimp + "cameras/Cameras.gltf", "1"},
                      // Blurred environment background, a rotated environment, a BLEND cube, a shadowing spot
                      // light, ACES with exposure.
                      GoldenCase{"blur_background", PRISM_SOURCE_DIR "/tests/render/scenes/blur_background.json", ""}),
    [](const auto& p) { return p.param.name; });

#ifdef PRISM_SHARED_DIR
const std::string kShared = PRISM_SHARED_DIR "/assets/models/";
INSTANTIATE_TEST_SUITE_P(
    Extended, Golden,
    ::testing::Values(GoldenCase{"damaged_helmet", kShared + "DamagedHelmet/glTF-Binary/DamagedHelmet.glb", ""},
                      GoldenCase{"flight_helmet", kShared + "FlightHelmet/glTF/FlightHelmet.gltf", ""},
                      GoldenCase{"normal_tangent", kShared + "NormalTangentTest/glTF-Binary/NormalTangentTest.glb", ""},
                      GoldenCase{"normal_tangent_mirror",
                                 kShared + "NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb", ""},
                      GoldenCase{"texture_coordinate",
                                 kShared + "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb", ""},
                      GoldenCase{"two_sided_plane", kShared + "TwoSidedPlane/glTF/TwoSidedPlane.gltf", ""}),
    [](const auto& p) { return p.param.name; });

// The visibility path against the forward pass's MSAA render on real models: they differ only at a mesh's smooth
// internal edges (shaded once a pixel there). A uv seam whose samples joined the other side's shade had kept
// DamagedHelmet at 49 dB and Suzanne at 56 here (640x360; now 61 and 82).
TEST(VisibilityOnModels, MatchesTheForwardPass) {
    const struct {
        const char* file;
        double minPsnr;
    } models[] = {{"DamagedHelmet/glTF-Binary/DamagedHelmet.glb", 58.0}, {"Suzanne/glTF/Suzanne.gltf", 70.0}};
    for (const auto& m : models) {
        auto loaded = scene::loadScene(kShared + m.file);
        ASSERT_TRUE(loaded.ok()) << loaded.error();
        scene::Scene s = std::move(*loaded);
        s.render.width = 640;
        s.render.height = 360;
        s.render.msaa = 4;
        passes::RenderOptions forward, visibility;
        forward.path = passes::ShadingPath::Forward;
        visibility.path = passes::ShadingPath::Visibility;
        const test::Rendered f = test::renderScene(s, true, forward), v = test::renderScene(s, true, visibility);
        ASSERT_FALSE(f.ldr.empty());
        ASSERT_FALSE(v.ldr.empty());
        ASSERT_TRUE(v.output.visibility) << m.file;
        auto d = image::compareImages(f.ldr, v.ldr);
        ASSERT_TRUE(d.ok()) << d.error();
        std::printf("%s: forward against visibility %.1f dB, max difference %.3f\n", m.file, d->psnr, d->maxAbs);
        EXPECT_GE(d->psnr, m.minPsnr) << m.file;
    }
}
#endif

}  // namespace
}  // namespace prism
