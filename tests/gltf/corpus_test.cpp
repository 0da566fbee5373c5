// Debian's assimp-testmodels: every glTF 2.0 file that is valid must import, every broken one must fail with
// a one-line error naming the file, and none may crash. The expected failures are listed explicitly below with
// the reason; any file not listed must import. Skipped (with a message) when the package is not installed.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "gltf_builder.h"
#include "scene/gltf.h"

namespace prism::test {
namespace {

const fs::path kCorpus = "/usr/share/assimp/models";

// Path under kCorpus -> the text the error must contain, and why the file is broken.
struct Expected {
    const char* error;
    const char* why;
};
const std::map<std::string, Expected> kExpectedFailures = {
    // glTF 1.0 files (a different format): refused by version.
    {"glTF/BoxTextured-glTF/BoxTextured.gltf", {"glTF version 1.0 is not supported", "glTF 1.0"}},
    {"glTF/BoxTextured-glTF-Embedded/BoxTextured.gltf", {"glTF version 1.0 is not supported", "glTF 1.0"}},
    {"glTF/BoxTextured-glTF-MaterialsCommon/BoxTextured.gltf", {"glTF version 1.0 is not supported", "glTF 1.0"}},
    {"glTF/BoxTextured-glTF-Binary/BoxTextured.glb", {"GLB version 1 is not supported", "glTF 1.0 binary"}},
    {"glTF/IncorrectVertexArrays/Cube_v1.gltf", {"glTF version 1.0 is not supported", "glTF 1.0"}},
    {"glTF/TwoBoxes/TwoBoxes.gltf", {"glTF version 1.0 is not supported", "glTF 1.0"}},
    {"glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", {"glTF version 1 is not supported", "glTF 1.0, version as a number"}},
    // Broken glTF 2.0 files, each made to fail one way.
    {"glTF2/IncorrectVertexArrays/Cube.gltf", {"is not a multiple of 3", "triangle list of 35 vertices"}},
    {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", {"has index 255 >= vertex count 24", "index out of range"}},
    {"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", {">= vertex count 24", "every index out of range"}},
    {"glTF2/MissingBin/BoxTextured.gltf", {"missing buffer file 'BoxTextured0.bin'", "its .bin is not shipped"}},
    {"glTF2/RecursiveNodes/RecursiveNodes.gltf", {"is reached twice", "node hierarchy with a cycle"}},
    {"glTF2/SchemaFailures/sceneWrongType.gltf", {"glTF.scene: expected an integer >= 0", "\"scene\": \"hello\""}},
    {"glTF2/TestNoRootNode/NoScene.gltf", {"scene 0 does not exist", "\"scene\": 0 without any scenes"}},
    {"glTF2/wrongTypes/badArray.gltf", {"meshes[0].primitives: expected an array of objects", "primitives is an object"}},
    {"glTF2/wrongTypes/badExtension.gltf",
     {"baseColorTexture.extensions.KHR_texture_transform: expected an object", "extension is a string"}},
    {"glTF2/wrongTypes/badNumber.gltf", {"materials[0].normalTexture: required property 'index' is missing",
                                         "normalTexture without index, scale a string"}},
    {"glTF2/wrongTypes/badObject.gltf", {"materials[0].pbrMetallicRoughness: expected an object", "it is an array"}},
    {"glTF2/wrongTypes/badString.gltf", {"scenes[0].name: expected a string", "name is a number"}},
    {"glTF2/wrongTypes/badUint.gltf", {"baseColorTexture.index: expected an integer >= 0", "texture index -1"}},
    // Valid, but needs an extension this importer does not implement.
    {"glTF2/draco/2CylinderEngine.gltf",
     {"required extension KHR_draco_mesh_compression is not supported", "Draco-compressed"}},
    {"glTF2/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf",
     {"required extension KHR_technique_webgl is not supported", "a pre-release extension"}},
};

TEST(GltfCorpus, GoodFilesImportAndBrokenOnesFailCleanly) {
    if (!fs::exists(kCorpus / "glTF2")) GTEST_SKIP() << "assimp-testmodels not installed";
    size_t good = 0, bad = 0;
    std::set<std::string> seen;
    for (const auto& entry : fs::recursive_directory_iterator(kCorpus)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        const std::string rel = entry.path().lexically_relative(kCorpus).string();
        seen.insert(rel);
        LogCapture quiet;  // unsupported optional extensions and skipped lines warn; not under test here
        auto model = scene::importGltf(entry.path());
        auto it = kExpectedFailures.find(rel);
        if (it == kExpectedFailures.end()) {
            EXPECT_TRUE(model.ok()) << rel << ": " << model.error();
            if (model.ok()) {
                ++good;
                // Whatever imports is usable: indices in range, triangles complete, unit normals.
                for (const scene::Mesh& m : model->meshes)
                    for (const scene::Primitive& p : m.primitives) {
                        EXPECT_EQ(p.indices.size() % 3, 0u) << rel;
                        for (uint32_t i : p.indices) ASSERT_LT(i, p.vertices.size()) << rel;
                        for (const scene::Vertex& v : p.vertices)
                            ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-3f) << rel;
                    }
            }
            continue;
        }
        ++bad;
        ASSERT_FALSE(model.ok()) << rel << " should fail: " << it->second.why;
        EXPECT_EQ(model.error().rfind(entry.path().string() + ": ", 0), 0u) << model.error();
        EXPECT_NE(model.error().find(it->second.error), std::string::npos) << rel << ": " << model.error();
        EXPECT_EQ(model.error().find('\n'), std::string::npos) << model.error();
    }
    for (const auto& [rel, e] : kExpectedFailures) EXPECT_TRUE(seen.count(rel)) << "listed but not found: " << rel;
    EXPECT_GE(good, 30u);
    EXPECT_EQ(bad, kExpectedFailures.size());
}

// Specific good files whose content is known: cameras, texture transforms, the engine's instancing.
TEST(GltfCorpus, KnownContent) {
    if (!fs::exists(kCorpus / "glTF2")) GTEST_SKIP() << "assimp-testmodels not installed";
    auto cams = scene::importGltf(kCorpus / "glTF2/cameras/Cameras.gltf");
    ASSERT_TRUE(cams.ok()) << cams.error();
    ASSERT_EQ(cams->cameras.size(), 2u);
    EXPECT_EQ(cams->cameras[0].projection, scene::Projection::Perspective);
    EXPECT_FLOAT_EQ(cams->cameras[0].yfov, 0.7f);
    EXPECT_EQ(cams->cameras[0].aspectRatio, 1.0f);
    EXPECT_EQ(cams->cameras[0].zfar, 100.0f);
    EXPECT_EQ(cams->cameras[1].projection, scene::Projection::Orthographic);
    EXPECT_FLOAT_EQ(cams->cameras[1].znear, 0.01f);

    auto tt = scene::importGltf(kCorpus / "glTF2/textureTransform/TextureTransformTest.gltf");
    ASSERT_TRUE(tt.ok()) << tt.error();
    ASSERT_EQ(tt->materials.size(), 9u);
    EXPECT_EQ(tt->materials[0].baseColor.transform.offset, glm::vec2(0.5f, 0));
    EXPECT_FLOAT_EQ(tt->materials[3].baseColor.transform.rotation, 0.39269908169872414f);
    const scene::TextureTransform& t5 = tt->materials[5].baseColor.transform;
    EXPECT_EQ(t5.offset, glm::vec2(-0.2f, -0.1f));
    EXPECT_FLOAT_EQ(t5.rotation, 0.3f);
    EXPECT_EQ(t5.scale, glm::vec2(1.5f));
    EXPECT_TRUE(tt->materials[6].baseColor.transform.identity());
}

}  // namespace
}  // namespace prism::test
