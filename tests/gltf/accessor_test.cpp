// Accessor decoding through the public importer: every component type, normalized or not, against values
// computed by hand from the spec's formulas; byteStride interleaving; sparse accessors with and without a
// bufferView; and the bounds checks.
#include <gtest/gtest.h>

#include "gltf_builder.h"
#include "scene/gltf.h"

namespace prism::test {
namespace {

using scene::importGltf;

// Imports a triangle whose TEXCOORD_0 is `accessor` (added by `add`) and returns the 3 decoded UVs.
template <class T>
std::vector<glm::vec2> uvsOf(const std::vector<T>& raw, int componentType, bool normalized) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int uv = b.accessor(b.view(raw), componentType, 3, "VEC2", normalized);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}});
    auto model = importGltf(b.write(testScratchDir(), "uv"));
    EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error());
    std::vector<glm::vec2> out;
    if (model.ok())
        for (const scene::Vertex& v : model->meshes.at(0).primitives.at(0).vertices) out.push_back(v.uv0);
    return out;
}

void expectUvs(const std::vector<glm::vec2>& got, const std::vector<float>& want) {
    ASSERT_EQ(got.size() * 2, want.size());
    for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_FLOAT_EQ(got[i].x, want[2 * i]) << "vertex " << i;
        EXPECT_FLOAT_EQ(got[i].y, want[2 * i + 1]) << "vertex " << i;
    }
}

TEST(GltfAccessors, NormalizedByteUsesMaxOfCOver127AndMinusOne) {
    // -128 and -127 both map to -1 (the spec's max(c / 127, -1)).
    expectUvs(uvsOf<int8_t>({-128, -127, 0, 64, 127, 1}, kByte, true),
              {-1.0f, -1.0f, 0.0f, 64.0f / 127.0f, 1.0f, 1.0f / 127.0f});
}
TEST(GltfAccessors, NormalizedUnsignedByteIsCOver255) {
    expectUvs(uvsOf<uint8_t>({0, 255, 128, 1, 51, 204}, kUByte, true),
              {0.0f, 1.0f, 128.0f / 255.0f, 1.0f / 255.0f, 0.2f, 0.8f});
}
TEST(GltfAccessors, NormalizedShortUsesMaxOfCOver32767AndMinusOne) {
    expectUvs(uvsOf<int16_t>({-32768, -32767, 32767, 16384, 0, -1}, kShort, true),
              {-1.0f, -1.0f, 1.0f, 16384.0f / 32767.0f, 0.0f, -1.0f / 32767.0f});
}
TEST(GltfAccessors, NormalizedUnsignedShortIsCOver65535) {
    expectUvs(uvsOf<uint16_t>({0, 65535, 32768, 1, 13107, 52428}, kUShort, true),
              {0.0f, 1.0f, 32768.0f / 65535.0f, 1.0f / 65535.0f, 0.2f, 0.8f});
}
TEST(GltfAccessors, UnnormalizedIntegersAreTheirValues) {
    expectUvs(uvsOf<int8_t>({-5, 7, 0, 127, -128, 1}, kByte, false), {-5, 7, 0, 127, -128, 1});
    expectUvs(uvsOf<uint8_t>({0, 255, 3, 4, 5, 6}, kUByte, false), {0, 255, 3, 4, 5, 6});
    expectUvs(uvsOf<int16_t>({-300, 300, 0, 1, -32768, 32767}, kShort, false), {-300, 300, 0, 1, -32768, 32767});
    expectUvs(uvsOf<uint16_t>({65535, 2, 3, 4, 5, 6}, kUShort, false), {65535, 2, 3, 4, 5, 6});
    expectUvs(uvsOf<uint32_t>({7, 100000, 0, 1, 2, 3}, kUInt, false), {7, 100000, 0, 1, 2, 3});
}
TEST(GltfAccessors, FloatsAreCopied) {
    expectUvs(uvsOf<float>({0.25f, -1.5f, 3e5f, 0, 1, 0.125f}, kFloat, false), {0.25f, -1.5f, 3e5f, 0, 1, 0.125f});
}

TEST(GltfAccessors, IndicesOfEveryUnsignedType) {
    for (int type : {kUByte, kUShort, kUInt}) {
        GltfBuilder b;
        const int pos = b.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, kFloat, "VEC3", 3);
        const int nrm = b.data(std::vector<float>(12, 0.0f), kFloat, "VEC3", 3);
        const std::vector<uint32_t> want = {0, 1, 2, 2, 1, 3};
        int idx = -1;
        if (type == kUByte) idx = b.data(std::vector<uint8_t>(want.begin(), want.end()), type, "SCALAR", 1);
        if (type == kUShort) idx = b.data(std::vector<uint16_t>(want.begin(), want.end()), type, "SCALAR", 1);
        if (type == kUInt) idx = b.data(want, type, "SCALAR", 1);
        b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}});
        auto model = importGltf(b.write(testScratchDir(), "idx"));
        ASSERT_TRUE(model.ok()) << model.error();
        EXPECT_EQ(model->meshes[0].primitives[0].indices, want) << "componentType " << type;
    }
}

// Indices of a type glTF does not allow are named as such, also when their bounds, computed for elements of
// that type, exceed the bufferView (the tester's FLOAT indices in a 12-byte view had been reported as
// "6 elements of stride 4 exceed bufferView 3", which hid the real problem).
TEST(GltfAccessors, IndicesOfAnotherTypeAreNamedBeforeTheirBounds) {
    struct Case {
        int componentType;
        const char* type;
        const char* problem;
    };
    for (const Case& c : {Case{kFloat, "SCALAR", "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT "
                                                 "(got 5126)"},
                          Case{kShort, "SCALAR", "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT "
                                                 "(got 5122)"},
                          Case{kUShort, "VEC3", "indices must be SCALAR"}}) {
        SCOPED_TRACE(c.problem);
        GltfBuilder b;
        const int pos = b.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, kFloat, "VEC3", 3);
        const int idx = b.accessor(b.view(std::vector<uint16_t>{0, 1, 2, 2, 1, 3}), c.componentType, 6, c.type);
        b.meshNode({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
        const fs::path file = b.write(testScratchDir(), "idx");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(), file.string() + ": mesh 0 primitive 0: indices: accessor 1: " + c.problem);
    }
}

// The same for attributes: a POSITION declared VEC4 over a view of 3 VEC3s is named as the wrong type, not
// as 3 elements of 16 bytes exceeding a 36-byte view; and a MAT4 as a matrix, not by its bounds.
TEST(GltfAccessors, AttributesOfAnotherTypeAreNamedBeforeTheirBounds) {
    struct Case {
        const char* type;
        const char* problem;
    };
    for (const Case& c : {Case{"VEC4", "4 components per element are not allowed here"},
                          Case{"MAT4", "matrix type where a scalar or vector is expected"}}) {
        SCOPED_TRACE(c.type);
        GltfBuilder b;
        const int pos = b.accessor(b.view(trianglePositions()), kFloat, 3, c.type);
        b.meshNode({{"attributes", {{"POSITION", pos}}}});
        const fs::path file = b.write(testScratchDir(), "attr");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok());
        EXPECT_NE(model.error().find("accessor 0: " + std::string(c.problem)), std::string::npos)
            << model.error();
    }
}

TEST(GltfAccessors, ByteStrideInterleavesAttributes) {
    // One view, 24-byte records: position (12), uv (8), 4 bytes of padding.
    struct Record { float p[3]; float uv[2]; float pad; };
    std::vector<Record> recs = {{{0, 0, 0}, {0.1f, 0.2f}, 99}, {{1, 0, 0}, {0.3f, 0.4f}, 99},
                                {{0, 1, 0}, {0.5f, 0.6f}, 99}};
    GltfBuilder b;
    const int v = b.view(recs.data(), recs.size() * sizeof(Record), sizeof(Record));
    const int pos = b.accessor(v, kFloat, 3, "VEC3");
    const int uv = b.accessor(v, kFloat, 3, "VEC2", false, 12);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}});
    auto model = importGltf(b.write(testScratchDir(), "stride"));
    ASSERT_TRUE(model.ok()) << model.error();
    // No NORMAL: flat normals unweld, but the single triangle keeps its corner order.
    const auto& verts = model->meshes[0].primitives[0].vertices;
    ASSERT_EQ(verts.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(verts[i].position, glm::vec3(recs[i].p[0], recs[i].p[1], recs[i].p[2]));
        EXPECT_EQ(verts[i].uv0, glm::vec2(recs[i].uv[0], recs[i].uv[1]));
    }
}

TEST(GltfAccessors, SparseSubstitutesIntoABufferView) {
    GltfBuilder b;
    const int base = b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    const int sparseIdx = b.view(std::vector<uint16_t>{1, 3});
    const int sparseVal = b.view(std::vector<float>{5, 6, 7, 8, 9, 10});
    const int pos = b.accessor(base, kFloat, 4, "VEC3");
    b.j["accessors"][pos]["sparse"] = {{"count", 2},
                                       {"indices", {{"bufferView", sparseIdx}, {"componentType", kUShort}}},
                                       {"values", {{"bufferView", sparseVal}}}};
    b.meshNode({{"attributes", {{"POSITION", pos}}}, {"mode", 5}});  // strip: 2 triangles
    auto model = importGltf(b.write(testScratchDir(), "sparse"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& verts = model->meshes[0].primitives[0].vertices;  // unwelded: triangles (0,1,2), (1,3,2)
    ASSERT_EQ(verts.size(), 6u);
    EXPECT_EQ(verts[0].position, glm::vec3(0, 0, 0));
    EXPECT_EQ(verts[1].position, glm::vec3(5, 6, 7));
    EXPECT_EQ(verts[2].position, glm::vec3(0, 1, 0));
    EXPECT_EQ(verts[4].position, glm::vec3(8, 9, 10));
}

TEST(GltfAccessors, SparseWithoutBufferViewStartsFromZeros) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int sparseIdx = b.view(std::vector<uint8_t>{2});
    const int sparseVal = b.view(std::vector<uint16_t>{65535, 32768});
    const int uv = b.accessor(-1, kUShort, 3, "VEC2", true);
    b.j["accessors"][uv]["sparse"] = {{"count", 1},
                                      {"indices", {{"bufferView", sparseIdx}, {"componentType", kUByte}}},
                                      {"values", {{"bufferView", sparseVal}}}};
    b.meshNode({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}});
    auto model = importGltf(b.write(testScratchDir(), "zeros"));
    ASSERT_TRUE(model.ok()) << model.error();
    const auto& verts = model->meshes[0].primitives[0].vertices;
    EXPECT_EQ(verts[0].uv0, glm::vec2(0));
    EXPECT_EQ(verts[1].uv0, glm::vec2(0));
    EXPECT_FLOAT_EQ(verts[2].uv0.x, 1.0f);
    EXPECT_FLOAT_EQ(verts[2].uv0.y, 32768.0f / 65535.0f);
}

TEST(GltfAccessors, SparseIndexOutOfRangeIsAnError) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int sparseIdx = b.view(std::vector<uint8_t>{3});
    const int sparseVal = b.view(std::vector<float>{1, 1, 1});
    b.j["accessors"][pos]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", sparseIdx}, {"componentType", kUByte}}},
                                       {"values", {{"bufferView", sparseVal}}}};
    b.meshNode({{"attributes", {{"POSITION", pos}}}});
    const fs::path file = b.write(testScratchDir(), "bad");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": mesh 0 primitive 0: POSITION: accessor 0: sparse index 3 >= count 3");
}

TEST(GltfAccessors, AccessorPastItsBufferViewIsAnError) {
    GltfBuilder b;
    const int v = b.view(trianglePositions());
    const int pos = b.accessor(v, kFloat, 4, "VEC3");  // 48 bytes in a 36-byte view
    b.meshNode({{"attributes", {{"POSITION", pos}}}});
    const fs::path file = b.write(testScratchDir(), "bad");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() +
                                 ": mesh 0 primitive 0: POSITION: accessor 0: byteOffset 0 + 4 elements of stride "
                                 "12 exceed bufferView 0 (36 bytes)");
}

TEST(GltfAccessors, BufferViewPastItsBufferIsAnError) {
    GltfBuilder b;
    const int v = b.view(trianglePositions());
    b.j["bufferViews"][v]["byteLength"] = 400;
    const int pos = b.accessor(v, kFloat, 3, "VEC3");
    b.meshNode({{"attributes", {{"POSITION", pos}}}});
    const fs::path file = b.write(testScratchDir(), "bad");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find(": mesh 0 primitive 0: POSITION: accessor 0: bufferView 0 (offset 0, length 400) "
                                 "exceeds buffer 0 (36 bytes)"),
              std::string::npos)
        << model.error();
}

TEST(GltfAccessors, HugeCountWithoutBufferViewIsRefusedBeforeAllocating) {
    GltfBuilder b;
    const int pos = b.accessor(-1, kFloat, size_t(1) << 40, "VEC3");
    b.meshNode({{"attributes", {{"POSITION", pos}}}});
    auto model = importGltf(b.write(testScratchDir(), "huge"));
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("accessor 0: absurd count 1099511627776"), std::string::npos) << model.error();
}

TEST(GltfAccessors, StrideSmallerThanTheElementIsAnError) {
    GltfBuilder b;
    const int v = b.view(trianglePositions(), 8);
    const int pos = b.accessor(v, kFloat, 3, "VEC3");
    b.meshNode({{"attributes", {{"POSITION", pos}}}});
    auto model = importGltf(b.write(testScratchDir(), "stride"));
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("invalid byteStride 8 for 12-byte elements"), std::string::npos) << model.error();
}

}  // namespace
}  // namespace prism::test
