// Containers and file-level errors: data URI / external .bin / GLB round trips, GLB damage, missing files,
// extension policy, version, malformed JSON.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <utility>

#include "gltf_builder.h"
#include "scene/gltf.h"

namespace prism::test {
namespace {

using scene::importGltf;

GltfBuilder quad() {
    GltfBuilder b;
    const int pos = b.data(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int uv = b.data(std::vector<float>{0, 0, 1, 0, 1, 1, 0, 1}, kFloat, "VEC2", 2);
    const int idx = b.data(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kUShort, "SCALAR", 1);
    b.meshNode({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}, {"indices", idx}},
               {{"translation", {1, 2, 3}}});
    return b;
}

void expectQuad(const Result<scene::Model>& model) {
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->meshes.size(), 1u);
    const scene::Primitive& p = model->meshes[0].primitives.at(0);
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    ASSERT_EQ(p.vertices.size(), 4u);
    EXPECT_EQ(p.vertices[2].position, glm::vec3(1, 1, 0));
    EXPECT_EQ(p.vertices[3].uv0, glm::vec2(0, 1));
    EXPECT_EQ(p.vertices[1].normal, glm::vec3(0, 0, 1));
    ASSERT_EQ(model->instances.size(), 1u);
    EXPECT_EQ(model->instances[0].world[3], glm::vec4(1, 2, 3, 1));
}

TEST(GltfFiles, DataUriExternalBinAndGlbGiveTheSameModel) {
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    expectQuad(importGltf(b.write(dir, "uri", GltfBuilder::Buffers::DataUri)));
    expectQuad(importGltf(b.write(dir, "ext", GltfBuilder::Buffers::External)));
    expectQuad(importGltf(b.write(dir, "bin", GltfBuilder::Buffers::Glb)));
}

// The model lists the files it was made from (an output must not replace them): the glTF and its external
// buffer; a GLB or a data URI is the one file.
TEST(GltfFiles, TheModelListsTheFilesItWasReadFrom) {
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    const fs::path ext = b.write(dir, "files-ext", GltfBuilder::Buffers::External);
    auto model = importGltf(ext);
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->sourceFiles.size(), 2u);
    EXPECT_EQ(model->sourceFiles[0], ext);
    EXPECT_TRUE(fs::equivalent(model->sourceFiles[1], dir / "files-ext.bin")) << model->sourceFiles[1];
    for (auto buffers : {GltfBuilder::Buffers::Glb, GltfBuilder::Buffers::DataUri}) {
        const fs::path one = b.write(dir, "files-one", buffers);
        auto m = importGltf(one);
        ASSERT_TRUE(m.ok()) << m.error();
        EXPECT_EQ(m->sourceFiles, std::vector<fs::path>{one});
    }
}

TEST(GltfFiles, ExternalBufferWithUrlEncodedName) {
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    writeBytes(dir / "my data.bin", b.bin);
    // The URI of "my data.bin" is "my%20data.bin" (URIs are percent-encoded).
    GltfBuilder g = b;
    g.j["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "my%20data.bin"}}});
    writeText(dir / "x.gltf", g.j.dump());
    expectQuad(importGltf(dir / "x.gltf"));
}

TEST(GltfFiles, MissingBufferFile) {
    const fs::path dir = testScratchDir();
    const fs::path file = quad().write(dir, "model", GltfBuilder::Buffers::External);
    fs::remove(dir / "model.bin");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": missing buffer file 'model.bin'");
}

TEST(GltfFiles, EmptyBufferFileSaysSo) {
    const fs::path dir = testScratchDir();
    const fs::path file = quad().write(dir, "model", GltfBuilder::Buffers::External);
    writeBytes(dir / "model.bin", {});
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": buffer file 'model.bin': empty file");
}

TEST(GltfFiles, BufferFileOfTheWrongSize) {
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    const fs::path file = b.write(dir, "model", GltfBuilder::Buffers::External);
    writeBytes(dir / "model.bin", std::vector<uint8_t>(8, 0));
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": buffer file 'model.bin' has 8 bytes, its byteLength is " +
                                 std::to_string(b.bin.size()));
}

// A data-URI buffer whose decoded size is not its byteLength is said as an external file's is (tinygltf's own
// message had quoted the base64 and named no size), one byte more or less than the data, or none at all.
TEST(GltfFiles, DataUriBufferOfTheWrongSize) {
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    const size_t size = b.bin.size();
    for (size_t byteLength : {size + 1, size - 1, size * 2}) {
        SCOPED_TRACE(byteLength);
        const std::vector<uint8_t> text = readBytes(b.write(dir, "model", GltfBuilder::Buffers::DataUri));
        json doc = json::parse(text.begin(), text.end());
        doc["buffers"][0]["byteLength"] = byteLength;
        writeText(dir / "model.gltf", doc.dump());
        auto model = importGltf(dir / "model.gltf");
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(), (dir / "model.gltf").string() + ": buffer 0: data URI has " + std::to_string(size) +
                                     " bytes, its byteLength is " + std::to_string(byteLength));
    }
    // A character outside base64's alphabet is named (tinygltf's decoder would end the data there).
    writeText(dir / "bang.gltf", R"({"asset": {"version": "2.0"},
        "buffers": [{"byteLength": 3, "uri": "data:application/octet-stream;base64,!AAA"}]})");
    auto bang = importGltf(dir / "bang.gltf");
    ASSERT_FALSE(bang.ok());
    EXPECT_EQ(bang.error(), (dir / "bang.gltf").string() + ": buffer 0: data URI: '!' is not base64 at base64 character 0");
}

// A data URI tinygltf does not decode (another media type, or not base64) is named as such: it had been looked
// for as a file and reported as a "missing buffer file" named by the URI's whole text.
TEST(GltfFiles, DataUriBufferOfAnotherTypeNamesIt) {
    const fs::path dir = testScratchDir();
    for (const char* prefix : {"data:application/x-octets;base64,", "data:application/octet-stream,"}) {
        SCOPED_TRACE(prefix);
        writeText(dir / "other.gltf", std::string(R"({"asset": {"version": "2.0"},
            "buffers": [{"byteLength": 3, "uri": ")") + prefix + R"(AAAA"}]})");
        auto model = importGltf(dir / "other.gltf");
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(), (dir / "other.gltf").string() + ": buffer 0: data URI '" + prefix +
                                     "' is not read (only base64 ones of type application/octet-stream or "
                                     "application/gltf-buffer are)");
    }
}

TEST(GltfFiles, MissingFile) {
    auto model = importGltf(testScratchDir() / "nothing.gltf");
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("nothing.gltf: "), std::string::npos);
    EXPECT_EQ(model.error().find('\n'), std::string::npos);
}

TEST(GltfFiles, DamagedGlbsAreErrors) {
    const fs::path dir = testScratchDir();
    const std::vector<uint8_t> good = readBytes(quad().write(dir, "good", GltfBuilder::Buffers::Glb));
    auto expectError = [&](std::vector<uint8_t> bytes, const std::string& what) {
        writeBytes(dir / "bad.glb", bytes);
        auto model = importGltf(dir / "bad.glb");
        ASSERT_FALSE(model.ok()) << what;
        EXPECT_NE(model.error().find(what), std::string::npos) << model.error();
        EXPECT_EQ(model.error().find('\n'), std::string::npos) << model.error();
    };
    expectError({good.begin(), good.begin() + 14}, "truncated GLB header");
    expectError({good.begin(), good.end() - 16}, "truncated GLB");
    auto badBin = good;
    const uint32_t jsonLen = uint32_t(good[12]) | uint32_t(good[13]) << 8 | uint32_t(good[14]) << 16;
    badBin[20 + jsonLen] += 8;  // the BIN chunk claims 8 more bytes than the file has
    expectError(badBin, "BIN chunk exceeds the file");
    auto badVersion = good;
    badVersion[4] = 1;
    expectError(badVersion, "GLB version 1 is not supported");
    // Every truncation of the file is an error, never a crash.
    for (size_t n = 0; n < good.size(); n += 7) {
        writeBytes(dir / "cut.glb", {good.begin(), good.begin() + long(n)});
        EXPECT_FALSE(importGltf(dir / "cut.glb").ok()) << n;
    }
}

TEST(GltfFiles, RequiredUnsupportedExtensionIsAnError) {
    GltfBuilder b = quad();
    b.j["extensionsUsed"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
    b.j["extensionsRequired"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
    const fs::path file = b.write(testScratchDir(), "draco");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": required extension KHR_draco_mesh_compression is not supported");
}

TEST(GltfFiles, OptionalUnsupportedExtensionsGiveOneWarning) {
    GltfBuilder b = quad();
    b.j["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_lights_punctual", "KHR_materials_sheen"};
    b.j["extensionsRequired"] = {"KHR_lights_punctual"};
    LogCapture log;
    const fs::path file = b.write(testScratchDir(), "opt");
    expectQuad(importGltf(file));
    ASSERT_EQ(log.warnings.size(), 1u);
    EXPECT_EQ(log.warnings[0], file.string() + ": extensions not supported, rendered without them: "
                                               "KHR_materials_clearcoat, KHR_materials_sheen");
}

// glTF requires the keys of an object to be unique (glTF 2.0, "JSON encoding"); tinygltf takes the last value
// silently. A file that repeats keys is one warning naming them by JSON pointer, in each container, and loads as
// tinygltf reads it (the last value); a file without repeats has no warning.
TEST(GltfFiles, KeysGivenTwiceAreOneWarning) {
    GltfBuilder b = quad();
    // Keys of the same length, renamed in the written bytes (a GLB's chunk length stays right): "copyright"
    // becomes a second "generator", "alphaModa" a first "alphaMode" (nlohmann writes keys sorted).
    b.j["asset"]["copyright"] = "first";
    b.j["asset"]["generator"] = "last";
    b.j["materials"] = json::array({{{"alphaModa", "OPAQUE"}, {"alphaMode", "MASK"}}});
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    const fs::path dir = testScratchDir();
    for (auto buffers : {GltfBuilder::Buffers::DataUri, GltfBuilder::Buffers::External, GltfBuilder::Buffers::Glb}) {
        const fs::path file = b.write(dir, "twice", buffers);
        {
            LogCapture log;
            auto model = importGltf(file);
            ASSERT_TRUE(model.ok()) << model.error();
            EXPECT_EQ(log.warnings, std::vector<std::string>{}) << file;  // no repeats yet
        }
        std::ifstream in(file, std::ios::binary);
        std::string bytes{std::istreambuf_iterator<char>(in), {}};
        in.close();
        for (auto [from, to] : {std::pair{"\"copyright\"", "\"generator\""}, {"\"alphaModa\"", "\"alphaMode\""}}) {
            const size_t at = bytes.find(from);
            ASSERT_NE(at, std::string::npos) << from;
            bytes.replace(at, std::strlen(from), to);
        }
        writeText(file, bytes);
        LogCapture log;
        auto model = importGltf(file);
        ASSERT_TRUE(model.ok()) << model.error();
        ASSERT_EQ(model->materials.size(), 1u);
        EXPECT_EQ(model->materials[0].alphaMode, scene::AlphaMode::Mask);  // the last value
        ASSERT_EQ(log.warnings.size(), 1u) << file;
        EXPECT_EQ(log.warnings[0], file.string() + ": keys given twice, the last value used: /asset/generator, "
                                                   "/materials/0/alphaMode");
    }
}

TEST(GltfFiles, Gltf1IsRefused) {
    const fs::path dir = testScratchDir();
    writeText(dir / "old.gltf", R"({"asset": {"version": "1.0"}, "scene": "defaultScene", "scenes": {}})");
    auto model = importGltf(dir / "old.gltf");
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), (dir / "old.gltf").string() + ": glTF version 1.0 is not supported (2.x only)");
}

// asset.minVersion: a client must not load an asset whose minVersion it does not support, and Prism reads 2.0.
// A 2.1 asset without one, or with 2.0, loads (minor versions only add what older readers may ignore); one that
// needs 2.1 or anything other than 2.0 is refused, naming it. "version": "2.1", "minVersion": "2.1" had loaded.
TEST(GltfFiles, AMinVersionOtherThan20IsRefused) {
    const fs::path dir = testScratchDir();
    for (const char* minVersion : {"", "2.0", "02.00"}) {
        SCOPED_TRACE(minVersion);
        GltfBuilder b = quad();
        b.j["asset"] = {{"version", "2.1"}};
        if (*minVersion) b.j["asset"]["minVersion"] = minVersion;
        expectQuad(importGltf(b.write(dir, "min")));
    }
    for (const char* minVersion : {"2.1", "2.10", "3.0", "1.0", "2", "2.0.1", " 2.0", "+2.0", "2.x"}) {
        SCOPED_TRACE(minVersion);
        GltfBuilder b = quad();
        b.j["asset"] = {{"version", "2.1"}, {"minVersion", minVersion}};
        const fs::path file = b.write(dir, "min");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(),
                  file.string() + ": glTF minVersion " + minVersion + " is not supported (2.0 only)");
    }
}

// The asset's text fields are strings, as the schema has them: a number for a generator had loaded.
TEST(GltfFiles, TheAssetsTextFieldsAreStrings) {
    const fs::path dir = testScratchDir();
    for (const char* key : {"generator", "copyright"}) {
        SCOPED_TRACE(key);
        GltfBuilder b = quad();
        b.j["asset"][key] = "Prism tests";
        expectQuad(importGltf(b.write(dir, "asset")));
        b.j["asset"][key] = 7;
        const fs::path file = b.write(dir, "asset");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(), file.string() + ": asset." + key + ": expected a string");
    }
}

TEST(GltfFiles, MalformedJsonIsAOneLineError) {
    const fs::path dir = testScratchDir();
    for (const char* text : {"", "{", "[1, 2]", "{\"asset\": {}}", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": 5}",
                             "{\"asset\": {\"version\": \"2.0\"}, \"accessors\": [{\"count\": -1}]}", "\x89PNG"}) {
        writeText(dir / "bad.gltf", text);
        auto model = importGltf(dir / "bad.gltf");
        if (model.ok()) {
            // Tolerated shapes must still give an empty, valid model.
            EXPECT_TRUE(model->meshes.empty()) << text;
            continue;
        }
        EXPECT_EQ(model.error().rfind((dir / "bad.gltf").string() + ": ", 0), 0u) << model.error();
        EXPECT_EQ(model.error().find('\n'), std::string::npos) << model.error();
    }
}

// A broken data URI of a big model: the message quotes its start, not megabytes of base64. (tinygltf's message
// quotes it whole; a byteLength of 0 passes the size check, and tinygltf refuses the empty data itself.)
TEST(GltfFiles, ABadDataUriIsQuotedShort) {
    const fs::path dir = testScratchDir();
    const std::string uri = "data:application/octet-stream;base64," + std::string(100000, '!');
    writeText(dir / "uri.gltf", R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 0, "uri": ")" + uri +
                                    R"("}]})");
    auto model = importGltf(dir / "uri.gltf");
    ASSERT_FALSE(model.ok());
    EXPECT_LT(model.error().size(), 400u) << model.error().substr(0, 400);
    EXPECT_EQ(model.error(), (dir / "uri.gltf").string() + ": buffer 0: data URI: '!' is not base64 at base64 character 0")
        << model.error().substr(0, 400);
}

// Base64 that runs on past its end: tinygltf decodes up to the first character outside the alphabet and drops
// the rest, so these had loaded as if whole.
TEST(GltfFiles, DataUrisWithMoreThanBase64AreErrors) {
    const fs::path dir = testScratchDir();
    struct Case {
        const char* payload;
        const char* message;
    };
    for (const Case c : {Case{"AAAA!!!!garbage", "'!' is not base64 at base64 character 4"},
                         Case{"AAA====", "'=' beyond the padding at base64 character 5"},
                         Case{"AA AA", "' ' is not base64 at base64 character 2"}}) {
        writeText(dir / "uri.gltf", std::string(R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 3, "uri": )") +
                                        R"("data:application/octet-stream;base64,)" + c.payload + R"("}]})");
        auto model = importGltf(dir / "uri.gltf");
        ASSERT_FALSE(model.ok()) << c.payload;
        EXPECT_EQ(model.error(), (dir / "uri.gltf").string() + ": buffer 0: data URI: " + c.message);
    }
}

// What tinygltf reads into an int, a size_t or a float must fit there: it had read a mesh index of 2^32 as mesh
// 0, and a translation of 1e39 as infinity. Sizes may pass 2^31; extras hold anything. Objects nest at most
// 512 deep: 50,000 levels of extras had overflowed tinygltf's stack. And a node has a matrix or TRS, not both.
TEST(GltfFiles, NumbersBeyondWhatTheReaderHoldsAndDeepNestingAreErrors) {
    const fs::path dir = testScratchDir();
    struct Case {
        std::string doc;
        std::string message;  // empty: loads
    };
    const std::string head = R"({"asset": {"version": "2.0"}, )";
    const Case cases[] = {
        {head + R"("nodes": [{"mesh": 4294967296}]})", "nodes[0].mesh: 4294967296 is out of range (at most 2147483647)"},
        {head + R"("scenes": [{"nodes": [1, 2147483648]}]})",
         "scenes[0].nodes[1]: 2147483648 is out of range (at most 2147483647)"},
        {head + R"("nodes": [{"translation": [0, 1e39, 0]}]})",
         "nodes[0].translation[1]: 1e+39 is beyond single precision's range"},
        {head + R"("nodes": [{"extras": {"big": 1e300, "id": 99999999999}}]})", ""},
        {head + R"("buffers": [{"byteLength": 8589934592, "uri": "none.bin"}]})", "missing buffer file 'none.bin'"},
        {head + R"("extras": )" + std::string(50000, '[') + std::string(50000, ']') + "}",
         "invalid JSON: nested deeper than 512 objects and arrays"},
        {head + R"("extras": )" + std::string(500, '[') + std::string(500, ']') + "}", ""},
        {head + R"("nodes": [{"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "scale": [2, 2, 2]}]})",
         "nodes[0]: has both matrix and scale (glTF allows one or the other)"},
    };
    for (const Case& c : cases) {
        writeText(dir / "n.gltf", c.doc);
        auto model = importGltf(dir / "n.gltf");
        if (c.message.empty()) {
            EXPECT_TRUE(model.ok()) << model.error();
            continue;
        }
        ASSERT_FALSE(model.ok()) << c.doc.substr(0, 200);
        EXPECT_EQ(model.error(), (dir / "n.gltf").string() + ": " + c.message);
    }
}

// A NUL in a uri would end the file name for the system ("a.bin\u0000x" had read a.bin).
TEST(GltfFiles, UrisWithANulAreErrors) {
    const fs::path dir = testScratchDir();
    writeText(dir / "nul.gltf", R"({"asset": {"version": "2.0"}, "images": [{"uri": "a.png\u0000.jpg"}]})");
    auto model = importGltf(dir / "nul.gltf");
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), (dir / "nul.gltf").string() + ": images[0].uri: a URI must not hold a NUL character (\\u0000)");
}

// Every attribute names an accessor that exists, read or not (a dangling JOINTS_0 or _CUSTOM had passed).
TEST(GltfFiles, AttributesNamingNoAccessorAreErrors) {
    const fs::path dir = testScratchDir();
    for (const char* attribute : {"_CUSTOM", "JOINTS_0", "TEXCOORD_5"}) {
        GltfBuilder b = quad();
        b.j["meshes"][0]["primitives"][0]["attributes"][attribute] = 999;
        auto model = importGltf(b.write(dir, "dangling"));
        ASSERT_FALSE(model.ok()) << attribute;
        EXPECT_NE(model.error().find(std::string("meshes[0].primitives[0].attributes.") + attribute +
                                     ": accessor 999 does not exist (4 accessors)"),
                  std::string::npos)
            << model.error();
    }
    GltfBuilder b = quad();
    b.j["meshes"][0]["primitives"][0]["targets"] = json::array({{{"POSITION", 7}}});
    auto model = importGltf(b.write(dir, "target"));
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("meshes[0].primitives[0].targets[0].POSITION: accessor 7 does not exist"),
              std::string::npos)
        << model.error();
}

TEST(GltfFiles, ExternalFilesResolveOnlyAgainstTheModelDirectory) {
    // A buffer named like a file in the current directory must not be found there.
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    writeBytes(fs::current_path() / "cwd_only.bin", b.bin);
    GltfBuilder g = b;
    g.j["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "cwd_only.bin"}}});
    writeText(dir / "x.gltf", g.j.dump());
    auto model = importGltf(dir / "x.gltf");
    fs::remove(fs::current_path() / "cwd_only.bin");
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("missing buffer file 'cwd_only.bin'"), std::string::npos) << model.error();
    // An absolute path is not read either, though the file exists: the message says why.
    writeBytes(dir / "abs.bin", b.bin);
    g.j["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", (dir / "abs.bin").string()}}});
    writeText(dir / "abs.gltf", g.j.dump());
    model = importGltf(dir / "abs.gltf");
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("missing buffer file '" + (dir / "abs.bin").string() +
                                 "' (an absolute path: a glTF's files are read from its own directory)"),
              std::string::npos)
        << model.error();
    g.j["buffers"] = json::array({{{"byteLength", b.bin.size()}, {"uri", "."}}});
    writeText(dir / "dot.gltf", g.j.dump());
    model = importGltf(dir / "dot.gltf");
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), (dir / "dot.gltf").string() + ": missing buffer file (a buffer's uri names no file)");
}

TEST(GltfFiles, MutatedFilesNeverCrash) {
    // Deterministic byte mutations of a valid GLB (JSON and BIN) and of a .gltf: each must import or fail with
    // a one-line error; a crash or hang fails the test run.
    const fs::path dir = testScratchDir();
    GltfBuilder b = quad();
    for (auto mode : {GltfBuilder::Buffers::Glb, GltfBuilder::Buffers::DataUri}) {
        const std::vector<uint8_t> good = readBytes(b.write(dir, "good", mode));
        uint32_t seed = 12345;
        auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
        for (int i = 0; i < 300; ++i) {
            std::vector<uint8_t> bytes = good;
            for (int k = 0, n = 1 + int(next() % 4); k < n; ++k) {
                const size_t at = next() % bytes.size();
                const uint32_t r = next();
                bytes[at] = r & 1 ? uint8_t(r >> 8) : uint8_t("0123456789-.e\"\"[]{}:,"[(r >> 8) % 22]);
            }
            const fs::path file = dir / (mode == GltfBuilder::Buffers::Glb ? "m.glb" : "m.gltf");
            writeBytes(file, bytes);
            LogCapture quiet;
            auto model = importGltf(file);
            if (!model.ok()) {
                EXPECT_EQ(model.error().find('\n'), std::string::npos) << model.error();
            }
        }
    }
}

}  // namespace
}  // namespace prism::test
