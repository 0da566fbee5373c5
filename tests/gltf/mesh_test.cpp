// Primitives: topology conversion, non-indexed input, flat normals, vertex colours, skipped modes, index checks.
#include <gtest/gtest.h>

#include "gltf_builder.h"
#include "scene/gltf.h"

namespace prism::test {
namespace {

using scene::importGltf;

// Five vertices in a zig-zag with normals (so no unwelding changes the indices).
json fiveVertexPrimitive(GltfBuilder& b, int mode) {
    const int pos = b.data(std::vector<float>{0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0}, kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    return {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"mode", mode}};
}

TEST(GltfMesh, TriangleStripBecomesAListWithAlternatingWinding) {
    GltfBuilder b;
    b.meshNode(fiveVertexPrimitive(b, 5));
    auto model = importGltf(b.write(testScratchDir(), "strip"));
    ASSERT_TRUE(model.ok()) << model.error();
    // glTF: strip triangle i = {v_i, v_{i+1+i%2}, v_{i+2-i%2}}.
    EXPECT_EQ(model->meshes[0].primitives[0].indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
}

TEST(GltfMesh, TriangleFanBecomesAList) {
    GltfBuilder b;
    b.meshNode(fiveVertexPrimitive(b, 6));
    auto model = importGltf(b.write(testScratchDir(), "fan"));
    ASSERT_TRUE(model.ok()) << model.error();
    // glTF: fan triangle i = {v_{i+1}, v_{i+2}, v_0}.
    EXPECT_EQ(model->meshes[0].primitives[0].indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
}

TEST(GltfMesh, IndexedStripUsesTheIndexOrder) {
    GltfBuilder b;
    json prim = fiveVertexPrimitive(b, 5);
    prim["indices"] = b.data(std::vector<uint16_t>{4, 3, 2, 1}, kUShort, "SCALAR", 1);
    b.meshNode(prim);
    auto model = importGltf(b.write(testScratchDir(), "strip"));
    ASSERT_TRUE(model.ok()) << model.error();
    EXPECT_EQ(model->meshes[0].primitives[0].indices, (std::vector<uint32_t>{4, 3, 2, 3, 1, 2}));
}

TEST(GltfMesh, NonIndexedTrianglesGetSequentialIndices) {
    GltfBuilder b;
    const int pos = b.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1}, kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>(18, 0.0f), kFloat, "VEC3", 3);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    auto model = importGltf(b.write(testScratchDir(), "list"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& p = model->meshes[0].primitives[0];
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(p.vertices.size(), 6u);
    EXPECT_EQ(p.material, -1);  // no material: the glTF default
    EXPECT_EQ(p.bounds.min, glm::vec3(0));
    EXPECT_EQ(p.bounds.max, glm::vec3(1));
    EXPECT_EQ(model->triangleCount(), 2u);
}

TEST(GltfMesh, MissingNormalsGiveFlatNormalsOnUnweldedVertices) {
    // A tetrahedron sharing its 4 vertices between 4 faces.
    GltfBuilder b;
    const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int pos = b.data(p, kFloat, "VEC3", 3);
    const int idx = b.data(std::vector<uint8_t>{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}, kUByte, "SCALAR", 1);
    b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
    auto model = importGltf(b.write(testScratchDir(), "tet"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& prim = model->meshes[0].primitives[0];
    ASSERT_EQ(prim.vertices.size(), 12u);  // one vertex per corner
    ASSERT_EQ(prim.indices.size(), 12u);
    for (size_t t = 0; t < 4; ++t) {
        const auto& a = prim.vertices[prim.indices[3 * t]];
        const auto& c1 = prim.vertices[prim.indices[3 * t + 1]];
        const auto& c2 = prim.vertices[prim.indices[3 * t + 2]];
        const glm::vec3 face = glm::normalize(glm::cross(c1.position - a.position, c2.position - a.position));
        for (const auto* v : {&a, &c1, &c2}) {
            EXPECT_NEAR(glm::length(v->normal), 1.0f, 1e-6f);
            EXPECT_NEAR(glm::dot(v->normal, face), 1.0f, 1e-6f);  // along the face normal, same orientation
            EXPECT_NEAR(glm::dot(v->normal, c1.position - a.position), 0.0f, 1e-6f);
            EXPECT_NEAR(glm::dot(v->normal, c2.position - a.position), 0.0f, 1e-6f);
        }
    }
    // The first face (0, 2, 1) lies in z = 0 and winds clockwise seen from +Z: its normal is -Z.
    EXPECT_EQ(prim.vertices[0].normal, glm::vec3(0, 0, -1));
    EXPECT_FALSE(prim.hasTangents);
}

// The corners of every triangle, as positions and normals, in order: what a draw rasterizes.
std::vector<glm::vec3> corners(const scene::Primitive& p) {
    std::vector<glm::vec3> out;
    for (uint32_t i : p.indices) out.insert(out.end(), {p.vertices[i].position, p.vertices[i].normal});
    return out;
}

TEST(GltfMesh, NonIndexedCornersThatAreTheSameVertexBecomeOne) {
    // A unit quad as two non-indexed triangles: the diagonal's two corners are given twice, equal in every
    // attribute; a third triangle repeats a position with another normal, which keeps its own vertex.
    GltfBuilder b;
    const std::vector<float> p = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0, 1, 2, 0};
    std::vector<float> n;
    for (int i = 0; i < 9; ++i) n.insert(n.end(), {0, 0, 1});
    n[3 * 6 + 1] = 1;  // vertex 6: the corner (1, 1, 0) again, with a normal (0, 1, 1)
    b.meshNode({{"attributes", {{"POSITION", b.data(p, kFloat, "VEC3", 3)}, {"NORMAL", b.data(n, kFloat, "VEC3", 3)}}}});
    auto model = importGltf(b.write(testScratchDir(), "weld"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& prim = model->meshes[0].primitives[0];
    EXPECT_EQ(prim.vertices.size(), 7u);  // 9 corners: (0,0,0) and (1,1,0) of the quad each once
    EXPECT_EQ(prim.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6}));
    std::vector<glm::vec3> given;
    for (int i = 0; i < 9; ++i)
        given.insert(given.end(), {glm::vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]), glm::normalize(glm::vec3(n[3 * i], n[3 * i + 1], n[3 * i + 2]))});
    EXPECT_EQ(corners(prim), given);  // the same triangles (the loader normalises normals)
}

TEST(GltfMesh, FlatNormalsShareTheVerticesOfCoplanarNeighbours) {
    // A cube of 8 indexed vertices without normals: flat normals give each face's 4 corners one normal, so the two
    // triangles of a face share 2 vertices (24 vertices, not 36), and faces meeting at a corner do not.
    GltfBuilder b;
    std::vector<float> p;
    for (int i = 0; i < 8; ++i) p.insert(p.end(), {float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
    const std::vector<uint8_t> idx = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                      2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    b.meshNode({{"attributes", {{"POSITION", b.data(p, kFloat, "VEC3", 3)}}},
                {"indices", b.data(idx, kUByte, "SCALAR", 1)}});
    auto model = importGltf(b.write(testScratchDir(), "cube"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& prim = model->meshes[0].primitives[0];
    EXPECT_EQ(prim.vertices.size(), 24u);
    ASSERT_EQ(prim.indices.size(), 36u);
    for (size_t t = 0; t < 12; ++t) {
        const auto& a = prim.vertices[prim.indices[3 * t]];
        const auto& b1 = prim.vertices[prim.indices[3 * t + 1]];
        const auto& c = prim.vertices[prim.indices[3 * t + 2]];
        EXPECT_EQ(a.position, glm::vec3(p[3 * idx[3 * t]], p[3 * idx[3 * t] + 1], p[3 * idx[3 * t] + 2]));
        const glm::vec3 face = glm::normalize(glm::cross(b1.position - a.position, c.position - a.position));
        for (const auto* v : {&a, &b1, &c}) EXPECT_NEAR(glm::dot(v->normal, face), 1.0f, 1e-6f);
    }
}

TEST(GltfMesh, VertexColoursFromNormalizedIntegersAndFloats) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int c3 = b.data(std::vector<uint8_t>{255, 0, 51, 0, 255, 0, 0, 0, 255}, kUByte, "VEC3", 3, true);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"COLOR_0", c3}}}});
    const int c4 = b.data(std::vector<uint16_t>{65535, 0, 0, 32768, 0, 65535, 0, 65535, 0, 0, 65535, 0},
                          kUShort, "VEC4", 4, true);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"COLOR_0", c4}}}});
    const int cf = b.data(std::vector<float>{0.5f, 0.25f, 1, 0.75f, 0, 0, 0, 0, 0, 0, 0, 0}, kFloat, "VEC4", 4);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"COLOR_0", cf}}}});
    auto model = importGltf(b.write(testScratchDir(), "colors"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& v0 = model->meshes[0].primitives[0].vertices;
    EXPECT_EQ(v0[0].color, glm::vec4(1, 0, 0.2f, 1));  // RGB: alpha 1
    EXPECT_EQ(v0[2].color, glm::vec4(0, 0, 1, 1));
    const auto& v1 = model->meshes[1].primitives[0].vertices;
    EXPECT_FLOAT_EQ(v1[0].color.a, 32768.0f / 65535.0f);
    EXPECT_EQ(v1[1].color, glm::vec4(0, 1, 0, 1));
    const auto& v2 = model->meshes[2].primitives[0].vertices;
    EXPECT_EQ(v2[0].color, glm::vec4(0.5f, 0.25f, 1, 0.75f));
}

TEST(GltfMesh, PointsAndLinesAreSkippedWithOneWarning) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    b.j["meshes"] = json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", pos}}}, {"mode", 0}},
                                                              {{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
                                                              {{"attributes", {{"POSITION", pos}}}, {"mode", 3}},
                                                              {{"attributes", {{"POSITION", pos}}}}})}}});
    b.j["nodes"] = json::array({{{"mesh", 0}}});
    LogCapture log;
    auto model = importGltf(b.write(testScratchDir(), "lines"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->meshes[0].primitives.size(), 1u);  // the triangle
    EXPECT_EQ(model->meshes[0].primitives[0].indices.size(), 3u);
    ASSERT_EQ(log.warnings.size(), 1u);
    EXPECT_NE(log.warnings[0].find("3 point/line primitives skipped"), std::string::npos) << log.warnings[0];
}

TEST(GltfMesh, IndexBeyondTheVertexCountIsAnError) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int idx = b.data(std::vector<uint16_t>{0, 1, 7}, kUShort, "SCALAR", 1);
    b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
    const fs::path file = b.write(testScratchDir(), "bad");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": mesh 0 primitive 0: indices: accessor 1 has index 7 >= vertex count 3");
}

TEST(GltfMesh, AttributeCountMismatchIsAnError) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    auto model = importGltf(b.write(testScratchDir(), "bad"));
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("NORMAL: accessor 1 has 2 elements, POSITION has 3"), std::string::npos)
        << model.error();
}

TEST(GltfMesh, GivenTangentsAreKept) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int tan = b.data(std::vector<float>{0, 2, 0, -1, 0, 1, 0, -1, 0, 1, 0, 1}, kFloat, "VEC4", 4);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TANGENT", tan}}}});
    auto model = importGltf(b.write(testScratchDir(), "tan"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& p = model->meshes[0].primitives[0];
    EXPECT_TRUE(p.hasTangents);
    EXPECT_EQ(p.vertices[0].tangent, glm::vec4(0, 1, 0, -1));  // renormalised
    EXPECT_EQ(p.vertices[2].tangent, glm::vec4(0, 1, 0, 1));
}

// Normals and tangents of any non-zero length keep their direction (robustNormalize): one of length 1e20 had
// overflowed and one of 1e-30 underflowed float to the +Z fallback; only a zero vector gets it. Flat normals of
// a triangle whose cross product's square overflows (edges of 1e19) too.
TEST(GltfMesh, HugeAndTinyNormalsAndTangentsKeepTheirDirection) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{1e20f, 0, 0, 0, 1e-30f, 0, 0, 0, 0}, kFloat, "VEC3", 3);
    const int tan = b.data(std::vector<float>{0, 1e20f, 0, 1, 0, 0, -1e-30f, 1, 1e-30f, 0, 0, 1}, kFloat, "VEC4", 4);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TANGENT", tan}}}});
    const std::vector<float> big = {0, 0, 0, 0, 1e19f, 0, 0, 0, 1e19f};  // in the YZ plane, facing +X
    b.meshNode({{"attributes", {{"POSITION", b.data(big, kFloat, "VEC3", 3)}}}});
    auto model = importGltf(b.write(testScratchDir(), "sizes"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& p = model->meshes[0].primitives[0];
    EXPECT_EQ(p.vertices[0].normal, glm::vec3(1, 0, 0));
    EXPECT_EQ(p.vertices[1].normal, glm::vec3(0, 1, 0));
    EXPECT_EQ(p.vertices[2].normal, glm::vec3(0, 0, 1));  // zero: the fallback
    EXPECT_EQ(p.vertices[0].tangent, glm::vec4(0, 1, 0, 1));
    EXPECT_EQ(p.vertices[1].tangent, glm::vec4(0, 0, -1, 1));
    EXPECT_EQ(p.vertices[2].tangent, glm::vec4(1, 0, 0, 1));
    for (const scene::Vertex& v : model->meshes[1].primitives[0].vertices) EXPECT_EQ(v.normal, glm::vec3(1, 0, 0));
}

}  // namespace
}  // namespace prism::test
