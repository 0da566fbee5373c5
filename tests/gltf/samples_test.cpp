// The Khronos sample models in ../shared/assets/models: each imports, and its counts match numbers read
// independently from its own JSON with nlohmann (triangles over the default scene's node trees, materials,
// textures); normal-mapped primitives end up with tangents; the DamagedHelmet import time is printed.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <iostream>

#include "gltf_builder.h"
#include "scene/gltf.h"
#include "scene/tangents.h"

namespace prism::test {
namespace {

const fs::path kModels = fs::path(PRISM_SHARED_DIR) / "assets" / "models";

json readDocument(const fs::path& file) {
    const std::vector<uint8_t> bytes = readBytes(file);
    if (file.extension() == ".glb") {
        const uint32_t length = uint32_t(bytes[12]) | uint32_t(bytes[13]) << 8 | uint32_t(bytes[14]) << 16 |
                                uint32_t(bytes[15]) << 24;
        return json::parse(bytes.begin() + 20, bytes.begin() + 20 + length);
    }
    return json::parse(bytes.begin(), bytes.end());
}

// Triangles of every mesh instance reachable from the default scene (TRIANGLES: count / 3, strips and fans:
// count - 2), straight from the JSON.
size_t expectedTriangles(const json& doc) {
    size_t triangles = 0;
    std::function<void(int)> visit = [&](int n) {
        const json& node = doc["nodes"][size_t(n)];
        if (node.contains("mesh"))
            for (const json& p : doc["meshes"][node["mesh"].get<size_t>()]["primitives"]) {
                const int mode = p.value("mode", 4);
                const size_t count = p.contains("indices")
                                         ? doc["accessors"][p["indices"].get<size_t>()]["count"].get<size_t>()
                                         : doc["accessors"][p["attributes"]["POSITION"].get<size_t>()]["count"].get<size_t>();
                if (mode == 4) triangles += count / 3;
                if ((mode == 5 || mode == 6) && count >= 3) triangles += count - 2;
            }
        for (const json& c : node.value("children", json::array())) visit(c.get<int>());
    };
    const size_t scene = doc.value("scene", 0);
    for (const json& n : doc["scenes"][scene]["nodes"]) visit(n.get<int>());
    return triangles;
}

std::vector<fs::path> sampleFiles() {
    std::vector<fs::path> out;
    if (!fs::exists(kModels)) return out;
    for (const auto& e : fs::recursive_directory_iterator(kModels))
        if (e.path().extension() == ".gltf" || e.path().extension() == ".glb") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(GltfSamples, CountsMatchTheirJson) {
    const std::vector<fs::path> files = sampleFiles();
    ASSERT_GE(files.size(), 13u) << kModels;
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        const json doc = readDocument(file);
        auto model = scene::importGltf(file);
        ASSERT_TRUE(model.ok()) << model.error();
        EXPECT_EQ(model->triangleCount(), expectedTriangles(doc));
        EXPECT_EQ(model->materials.size(), doc.value("materials", json::array()).size());
        EXPECT_EQ(model->textures.size(), doc.value("textures", json::array()).size());
        EXPECT_EQ(model->meshes.size(), doc.value("meshes", json::array()).size());
        EXPECT_GT(model->triangleCount(), 0u);
        for (const scene::TextureImage& img : model->images) {
            EXPECT_GT(img.width, 0u) << img.name;
            EXPECT_EQ(img.rgba8.size(), size_t(img.width) * img.height * 4) << img.name;
            EXPECT_TRUE(img.usedAsSrgb || img.usedAsLinear) << img.name;
        }
        for (const scene::Mesh& m : model->meshes)
            for (const scene::Primitive& p : m.primitives) {
                if (p.material >= 0 && model->materials[size_t(p.material)].normal.valid()) {
                    EXPECT_TRUE(p.hasTangents) << m.name;
                }
                // (Only unit length and the sign: some files' own TANGENTs are not orthogonal to their normals.)
                if (p.hasTangents)
                    for (const scene::Vertex& v : p.vertices) {
                        ASSERT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-3f) << m.name;
                        ASSERT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f);
                    }
            }
    }
}

TEST(GltfSamples, DamagedHelmet) {
    const fs::path file = kModels / "DamagedHelmet/glTF-Binary/DamagedHelmet.glb";
    double best = 1e9;
    Result<scene::Model> model = Error{"not run"};
    for (int run = 0; run < 3; ++run) {
        const auto t0 = std::chrono::steady_clock::now();
        model = scene::importGltf(file);
        best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        ASSERT_TRUE(model.ok()) << model.error();
    }
    std::cout << "DamagedHelmet importGltf: " << best << " ms (best of 3)\n";
    RecordProperty("import_ms", std::to_string(best));
    ASSERT_EQ(model->images.size(), 5u);
    ASSERT_EQ(model->materials.size(), 1u);
    const scene::Material& m = model->materials[0];
    // All five metallic-roughness slots are textured; base colour and emissive read sRGB, the rest linear.
    for (const scene::TextureRef* r : {&m.baseColor, &m.metallicRoughness, &m.normal, &m.occlusion, &m.emissive})
        EXPECT_TRUE(r->valid());
    EXPECT_TRUE(model->images[model->textures[size_t(m.baseColor.texture)].image].usedAsSrgb);
    EXPECT_TRUE(model->images[model->textures[size_t(m.normal.texture)].image].usedAsLinear);
    EXPECT_EQ(model->images[0].width, 2048u);
    EXPECT_TRUE(model->meshes[0].primitives[0].hasTangents);
}

// The mirror test's right half mirrors its UVs: generated tangents must come out with both signs.
TEST(GltfSamples, NormalTangentMirrorTestHasBothSigns) {
    const fs::path file = kModels / "NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb";
    auto model = scene::importGltf(file);
    ASSERT_TRUE(model.ok()) << model.error();
    size_t positive = 0, negative = 0;
    for (const scene::Mesh& mesh : model->meshes)
        for (const scene::Primitive& p : mesh.primitives)
            for (const scene::Vertex& v : p.vertices) (v.tangent.w > 0 ? positive : negative)++;
    EXPECT_GT(positive, 0u);
    EXPECT_GT(negative, 0u);
}

// An independent reference for scene/tangents.h: NormalTangentMirrorTest ships MikkTSpace tangents (TANGENT).
// Regenerating them from its normals and UVs must give the same handedness at every corner and nearly the same
// direction (MikkTSpace also splits and averages by angle, so directions may differ a little at seams).
TEST(GltfSamples, GeneratedTangentsAgreeWithTheShippedMikkTSpaceOnes) {
    const fs::path file = kModels / "NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb";
    auto model = scene::importGltf(file);
    ASSERT_TRUE(model.ok()) << model.error();
    size_t corners = 0, signAgrees = 0, close = 0;
    for (const scene::Mesh& mesh : model->meshes)
        for (const scene::Primitive& p : mesh.primitives) {
            ASSERT_TRUE(p.hasTangents);
            std::vector<scene::Vertex> vertices = p.vertices;
            std::vector<uint32_t> indices = p.indices;
            scene::generateTangents(vertices, indices, 0);
            for (size_t c = 0; c < p.indices.size(); ++c) {
                const glm::vec4 shipped = p.vertices[p.indices[c]].tangent;
                const glm::vec4 made = vertices[indices[c]].tangent;
                ++corners;
                signAgrees += (shipped.w > 0) == (made.w > 0);
                close += glm::dot(glm::vec3(shipped), glm::vec3(made)) > 0.98f;  // within ~11 degrees
            }
        }
    ASSERT_GT(corners, 1000u);
    EXPECT_EQ(signAgrees, corners) << "handedness differs from MikkTSpace";
    EXPECT_GT(double(close), 0.99 * double(corners)) << close << " of " << corners << " corners within 11 degrees";
}

}  // namespace
}  // namespace prism::test
