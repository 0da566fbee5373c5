// Tangent generation (scene/tangents.h) and when the importer runs it.
#include <gtest/gtest.h>

#include <cmath>

#include "gltf_builder.h"
#include "image/image.h"
#include "scene/gltf.h"
#include "scene/tangents.h"

namespace prism::test {
namespace {

using scene::Vertex;

// A grid quad in z = 0 (normal +Z) from x0..x1, y 0..1, with uv = uvOf(position).
template <class F>
void addQuad(std::vector<Vertex>& v, std::vector<uint32_t>& idx, float x0, float x1, F uvOf) {
    const auto base = uint32_t(v.size());
    for (glm::vec3 p : {glm::vec3(x0, 0, 0), glm::vec3(x1, 0, 0), glm::vec3(x1, 1, 0), glm::vec3(x0, 1, 0)}) {
        Vertex x;
        x.position = p;
        x.normal = glm::vec3(0, 0, 1);
        x.uv0 = uvOf(p);
        v.push_back(x);
    }
    idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

void expectFrame(const Vertex& v, glm::vec3 tangent, float sign) {
    EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), v.normal), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), tangent), 1.0f, 1e-5f) << v.tangent.x << " " << v.tangent.y;
    EXPECT_EQ(v.tangent.w, sign);
}

// glTF's convention: the bitangent cross(N, T) * w is the normal map's +Y, up the image, and v grows down the
// image, so an unmirrored mapping has cross(N, T) = -dP/dv and w = +1 (as the MikkTSpace tangents shipped in
// NormalTangentMirrorTest have: see samples_test.cpp).
TEST(GltfTangents, GltfStyleVDownIsUnmirrored) {
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    // u along +X, v down the quad (image rows): T = +X, cross(N, T) = +Y = -dP/dv: sign +1.
    addQuad(v, idx, 0, 1, [](glm::vec3 p) { return glm::vec2(p.x, 1 - p.y); });
    scene::generateTangents(v, idx, 0);
    ASSERT_EQ(v.size(), 4u);
    for (const Vertex& x : v) expectFrame(x, {1, 0, 0}, 1.0f);
}

TEST(GltfTangents, VUpTheImageIsMirrored) {
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    // u along +X, v along +Y: dP/dv = +Y = cross(N, T), so the image is mirrored: sign -1.
    addQuad(v, idx, 0, 1, [](glm::vec3 p) { return glm::vec2(p.x, p.y); });
    scene::generateTangents(v, idx, 0);
    for (const Vertex& x : v) expectFrame(x, {1, 0, 0}, -1.0f);
}

TEST(GltfTangents, RotatedUvsRotateTheTangent) {
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    // u along +Y, v along +X: cross(N, T) = -X = -dP/dv, unmirrored (a rotation of the glTF-style mapping).
    addQuad(v, idx, 0, 1, [](glm::vec3 p) { return glm::vec2(p.y, p.x) * 3.0f; });
    scene::generateTangents(v, idx, 0);
    for (const Vertex& x : v) expectFrame(x, {0, 1, 0}, 1.0f);
}

TEST(GltfTangents, UsesTheRequestedUvSet) {
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    addQuad(v, idx, 0, 1, [](glm::vec3 p) { return glm::vec2(p.x, p.y); });
    for (Vertex& x : v) x.uv1 = glm::vec2(-x.position.y, -x.position.x);  // u along -Y, v along -X: unmirrored
    scene::generateTangents(v, idx, 1);
    for (const Vertex& x : v) expectFrame(x, {0, -1, 0}, 1.0f);
}

// The normal texture's KHR_texture_transform turns the uvs the tangents come from: T is the direction of growing
// transformed u, and w the handedness of the transformed uvs. On the glTF-style mapping (u along +X, v down the
// quad), a rotation r gives u' = cos r u + sin r v (gpu_scene.cpp's rows): T = (cos r, -sin r), unmirrored; a
// scale of [-1, 1] mirrors u (T = -X) and [1, -1] v (T = +X), both w = -1. The offset turns nothing.
TEST(GltfTangents, FollowTheTextureTransform) {
    struct Case {
        scene::TextureTransform transform;
        glm::vec3 tangent;
        float sign;
    };
    const float quarter = 1.5707963267948966f, r30 = 0.5235987755982988f;
    for (const Case& c : {Case{{}, {1, 0, 0}, 1.0f}, Case{{.rotation = quarter}, {0, -1, 0}, 1.0f},
                          Case{{.rotation = r30}, {std::cos(r30), -std::sin(r30), 0}, 1.0f},
                          Case{{.scale = {-1, 1}}, {-1, 0, 0}, -1.0f}, Case{{.scale = {1, -1}}, {1, 0, 0}, -1.0f},
                          Case{{.offset = {0.3f, -2}, .scale = {4, 0.5f}, .rotation = quarter}, {0, -1, 0}, 1.0f}}) {
        SCOPED_TRACE(testing::Message() << "rotation " << c.transform.rotation << " scale " << c.transform.scale.x
                                        << " " << c.transform.scale.y);
        std::vector<Vertex> v;
        std::vector<uint32_t> idx;
        addQuad(v, idx, 0, 1, [](glm::vec3 p) { return glm::vec2(p.x, 1 - p.y); });
        scene::generateTangents(v, idx, 0, c.transform);
        ASSERT_EQ(v.size(), 4u);
        for (const Vertex& x : v) expectFrame(x, c.tangent, c.sign);
    }
}

TEST(GltfTangents, MirroredUvsSplitSharedSeamVertices) {
    // Two quads side by side sharing the seam x = 1; the right one mirrors u (u = 2 - x), as symmetric models
    // do. The seam vertices are shared by the index buffer, so they must be split to keep one sign each.
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    addQuad(v, idx, 0, 1, [](glm::vec3 p) { return glm::vec2(p.x, 1 - p.y); });
    addQuad(v, idx, 1, 2, [](glm::vec3 p) { return glm::vec2(2 - p.x, 1 - p.y); });
    // Weld: the right quad's x = 1 corners (4 and 7) become the left quad's 1 and 2.
    for (uint32_t& i : idx) i = i == 4 ? 1 : i == 7 ? 2 : i;
    const size_t before = v.size();
    scene::generateTangents(v, idx, 0);
    EXPECT_EQ(v.size(), before + 2);  // the two seam vertices got a mirrored copy
    // Every triangle's corners agree on the sign; left triangles +1 with T = +X, right (mirrored) -1 with T = -X.
    for (size_t t = 0; t < idx.size(); t += 3) {
        const bool right = t >= 6;
        for (size_t k = 0; k < 3; ++k)
            expectFrame(v[idx[t + k]], right ? glm::vec3(-1, 0, 0) : glm::vec3(1, 0, 0), right ? -1.0f : 1.0f);
    }
}

TEST(GltfTangents, DegenerateUvsGetAFallbackFrame) {
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    addQuad(v, idx, 0, 1, [](glm::vec3) { return glm::vec2(0.5f); });
    for (Vertex& x : v) x.normal = glm::normalize(glm::vec3(0.3f, -0.2f, 1));
    scene::generateTangents(v, idx, 0);
    for (const Vertex& x : v) {
        EXPECT_NEAR(glm::length(glm::vec3(x.tangent)), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::vec3(x.tangent), x.normal), 0.0f, 1e-5f);
        EXPECT_EQ(x.tangent.w, 1.0f);
    }
}

TEST(GltfTangents, CurvedSurfaceTangentsAreOrthogonalToTheirNormals) {
    // A bent strip: per-vertex normals differ from face normals; the result must still be orthonormal.
    std::vector<Vertex> v;
    std::vector<uint32_t> idx;
    for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 1; ++j) {
            const float a = float(i) * 0.2f;
            Vertex x;
            x.position = glm::vec3(std::sin(a), float(j), std::cos(a));
            x.normal = glm::vec3(std::sin(a), 0, std::cos(a));
            x.uv0 = glm::vec2(float(i) / 8.0f, float(j));
            v.push_back(x);
        }
    for (uint32_t i = 0; i < 8; ++i) idx.insert(idx.end(), {2 * i, 2 * i + 2, 2 * i + 3, 2 * i, 2 * i + 3, 2 * i + 1});
    scene::generateTangents(v, idx, 0);
    for (const Vertex& x : v) {
        const glm::vec3 t(x.tangent);
        EXPECT_NEAR(glm::dot(t, x.normal), 0.0f, 1e-5f);
        // dP/du goes around the bend: (cos a, 0, -sin a).
        const float a = std::atan2(x.normal.x, x.normal.z);
        EXPECT_NEAR(glm::dot(t, glm::vec3(std::cos(a), 0, -std::sin(a))), 1.0f, 1e-4f);
    }
}

// Import: tangents are generated exactly when a material has a normal texture and TANGENT is absent.
TEST(GltfTangents, GeneratedOnImportForNormalMappedPrimitives) {
    const fs::path dir = testScratchDir();
    ASSERT_TRUE(image::writePng(dir / "n.png", image::Image(2, 2, 3, 0.5f)).ok());
    GltfBuilder b;
    const int pos = b.data(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0}, kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int uv = b.data(std::vector<float>{0, 1, 1, 1, 1, 0}, kFloat, "VEC2", 2);  // v down
    b.j["images"] = json::array({{{"uri", "n.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}});
    b.j["materials"] = json::array({{{"normalTexture", {{"index", 0}}}}, json::object()});
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}, {"material", 0}});
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}, {"material", 1}});
    const fs::path file = b.write(dir, "nm");
    auto model = scene::importGltf(file);
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& mapped = model->meshes[0].primitives[0];
    EXPECT_TRUE(mapped.hasTangents);
    for (const Vertex& x : mapped.vertices) expectFrame(x, {1, 0, 0}, 1.0f);
    EXPECT_FALSE(model->meshes[1].primitives[0].hasTangents);
    auto off = scene::importGltf(file, {.generateTangents = false});
    ASSERT_TRUE(off.ok());
    EXPECT_FALSE(off->meshes[0].primitives[0].hasTangents);
}

// What a tangent-space normal `tn` becomes through a vertex's frame, as the shader builds it (surface.glsl):
// T, the bitangent cross(N, T) * w, N.
glm::vec3 mappedNormal(const Vertex& v, glm::vec3 tn) {
    const glm::vec3 t(v.tangent);
    return t * tn.x + glm::cross(v.normal, t) * v.tangent.w * tn.y + v.normal * tn.z;
}

// Import: the tangents follow the normal texture's KHR_texture_transform (the glTF spec generates them from
// the normal texture's coordinates). A texel's x points along growing transformed u and its y up the
// transformed image (falling v'). On a quad with u along +X and v down it (v = 1 - y), a tilted texel
// (a, b, c) is then, in the world: (a, b, c) untransformed; (b, -a, c) under a quarter turn (u' = v grows
// along -Y, -v' = u along +X); (-a, b, c) under a scale of [-1, 1] (u' = -u grows along -X, -v' along +Y).
// The tangents had ignored the transform: every case gave (a, b, c).
TEST(GltfTangents, GeneratedOnImportThroughTheNormalTextureTransform) {
    const fs::path dir = testScratchDir();
    ASSERT_TRUE(image::writePng(dir / "n.png", image::Image(2, 2, 3, 0.5f)).ok());
    GltfBuilder b;
    const int pos = b.data(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int uv = b.data(std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0}, kFloat, "VEC2", 2);  // v down
    const int idx = b.data(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kUShort, "SCALAR", 1);
    b.j["extensionsUsed"] = {"KHR_texture_transform"};
    b.j["images"] = json::array({{{"uri", "n.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}});
    auto material = [](const json& transform) {
        json normal = {{"index", 0}};
        if (!transform.is_null()) normal["extensions"] = {{"KHR_texture_transform", transform}};
        return json{{"normalTexture", normal}};
    };
    b.j["materials"] = json::array({material(nullptr), material({{"rotation", 1.5707963267948966}}),
                                    material({{"scale", {-1, 1}}, {"offset", {0.25, 0}}})});
    for (int m = 0; m < 3; ++m)
        b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
                    {"indices", idx},
                    {"material", m}});
    auto model = scene::importGltf(b.write(dir, "ntt"));
    ASSERT_TRUE(model.ok()) << model.error();
    const float a = 0.5f, bb = 0.3f, c = std::sqrt(1 - a * a - bb * bb);
    const glm::vec3 expected[3] = {{a, bb, c}, {bb, -a, c}, {-a, bb, c}};
    for (int m = 0; m < 3; ++m) {
        SCOPED_TRACE(testing::Message() << "material " << m);
        const scene::Primitive& p = model->meshes[size_t(m)].primitives.at(0);
        ASSERT_TRUE(p.hasTangents);
        for (const Vertex& x : p.vertices) {
            const glm::vec3 n = mappedNormal(x, {a, bb, c});
            EXPECT_NEAR(glm::distance(n, expected[m]), 0.0f, 1e-5f) << n.x << " " << n.y << " " << n.z;
        }
    }
}

}  // namespace
}  // namespace prism::test
