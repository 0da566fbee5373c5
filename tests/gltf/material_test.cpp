// Materials, textures, samplers, images and the material/texture extensions.
#include <unistd.h>

#include <gtest/gtest.h>

#include <utility>

#include "gltf_builder.h"
#include "image/image.h"
#include "scene/gltf.h"

namespace prism::test {
namespace {

using scene::importGltf;

// A 2x1 PNG: left pixel (255, 0, 0, 255), right (0, 128, 255, 64) as 8-bit codes.
std::vector<uint8_t> twoPixelPng(const fs::path& dir, uint32_t bits = 8) {
    image::Image img(2, 1, 4);
    const float px[8] = {1, 0, 0, 1, 0, 128.0f / 255.0f, 1, 64.0f / 255.0f};
    std::copy(px, px + 8, img.pixels.begin());
    EXPECT_TRUE(image::writePng(dir / "tmp.png", img, {bits, false}).ok());
    return readBytes(dir / "tmp.png");
}

GltfBuilder withTriangle(int material) {
    GltfBuilder b;
    const int pos = b.data(trianglePositions(), kFloat, "VEC3", 3);
    const int nrm = b.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    const int uv = b.data(std::vector<float>{0, 0, 1, 0, 0, 1}, kFloat, "VEC2", 2);
    json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}, {"TEXCOORD_1", uv}}}};
    if (material >= 0) prim["material"] = material;
    b.meshNode(prim);
    return b;
}

TEST(GltfMaterials, MetallicRoughnessWithEveryTextureAndExtension) {
    const fs::path dir = testScratchDir();
    writeBytes(dir / "a.png", twoPixelPng(dir));
    writeBytes(dir / "b.png", twoPixelPng(dir));
    GltfBuilder b = withTriangle(0);
    b.j["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_ior",
                             "KHR_materials_specular", "KHR_materials_unlit"};
    b.j["images"] = json::array({{{"uri", "a.png"}}, {{"uri", "b.png"}}});
    b.j["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9986}, {"wrapS", 33071}, {"wrapT", 33648}},
                                   json::object()});
    b.j["textures"] = json::array({{{"source", 0}, {"sampler", 0}},  // 0: colour and data
                                   {{"source", 1}},                   // 1: no sampler -> default
                                   {{"source", 1}, {"sampler", 1}}});
    json transform = {{"offset", {0.5, 0.25}}, {"rotation", 1.5}, {"scale", {2, 3}}, {"texCoord", 1}};
    b.j["materials"] = json::array({{
        {"name", "everything"},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", {0.5, 0.6, 0.7, 0.8}},
          {"metallicFactor", 0.25},
          {"roughnessFactor", 0.75},
          {"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}},
          {"metallicRoughnessTexture", {{"index", 2}, {"texCoord", 1}}}}},
        {"normalTexture", {{"index", 0}, {"scale", 0.5}}},
        {"occlusionTexture", {{"index", 1}, {"strength", 0.3}, {"texCoord", 1}}},
        {"emissiveTexture", {{"index", 1}}},
        {"emissiveFactor", {1, 0.5, 0}},
        {"alphaMode", "MASK"},
        {"alphaCutoff", 0.3},
        {"doubleSided", true},
        {"extensions",
         {{"KHR_materials_emissive_strength", {{"emissiveStrength", 5}}},
          {"KHR_materials_ior", {{"ior", 1.33}}},
          {"KHR_materials_specular",
           {{"specularFactor", 0.4},
            {"specularColorFactor", {0.1, 0.2, 0.3}},
            {"specularTexture", {{"index", 2}}},
            {"specularColorTexture", {{"index", 2}, {"texCoord", 1}}}}},
          {"KHR_materials_unlit", json::object()}}},
    }});
    LogCapture log;
    auto model = importGltf(b.write(dir, "mat"));
    ASSERT_TRUE(model.ok()) << model.error();
    EXPECT_TRUE(log.warnings.empty()) << log.warnings[0];
    ASSERT_EQ(model->materials.size(), 1u);
    const scene::Material& m = model->materials[0];
    EXPECT_EQ(m.name, "everything");
    EXPECT_EQ(m.baseColorFactor, glm::vec4(0.5f, 0.6f, 0.7f, 0.8f));
    EXPECT_EQ(m.metallicFactor, 0.25f);
    EXPECT_EQ(m.roughnessFactor, 0.75f);
    EXPECT_EQ(m.emissiveFactor, glm::vec3(1, 0.5f, 0));
    EXPECT_EQ(m.alphaMode, scene::AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_TRUE(m.doubleSided);
    EXPECT_EQ(m.emissiveStrength, 5.0f);
    EXPECT_FLOAT_EQ(m.ior, 1.33f);
    EXPECT_FLOAT_EQ(m.specularFactor, 0.4f);
    EXPECT_EQ(m.specularColorFactor, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_TRUE(m.unlit);
    // Texture infos: index, texCoord (transform override), scale/strength, transform.
    EXPECT_EQ(m.baseColor.texture, 0);
    EXPECT_EQ(m.baseColor.texCoord, 1u);  // KHR_texture_transform's texCoord wins
    EXPECT_EQ(m.baseColor.transform.offset, glm::vec2(0.5f, 0.25f));
    EXPECT_EQ(m.baseColor.transform.rotation, 1.5f);
    EXPECT_EQ(m.baseColor.transform.scale, glm::vec2(2, 3));
    EXPECT_FALSE(m.baseColor.transform.identity());
    EXPECT_EQ(m.metallicRoughness.texture, 2);
    EXPECT_EQ(m.metallicRoughness.texCoord, 1u);
    EXPECT_TRUE(m.metallicRoughness.transform.identity());
    EXPECT_EQ(m.normal.texture, 0);
    EXPECT_EQ(m.normal.scale, 0.5f);
    EXPECT_EQ(m.occlusion.texture, 1);
    EXPECT_FLOAT_EQ(m.occlusion.scale, 0.3f);
    EXPECT_EQ(m.occlusion.texCoord, 1u);
    EXPECT_EQ(m.emissive.texture, 1);
    EXPECT_EQ(m.specular.texture, 2);
    EXPECT_EQ(m.specularColor.texture, 2);
    EXPECT_EQ(m.specularColor.texCoord, 1u);
    // Samplers: two from the file plus one default for texture 1.
    ASSERT_EQ(model->samplers.size(), 3u);
    const scene::Sampler& s0 = model->samplers[0];
    EXPECT_EQ(s0.magFilter, scene::Filter::Nearest);
    EXPECT_EQ(s0.minFilter, scene::Filter::Nearest);
    EXPECT_EQ(s0.mipFilter, scene::MipFilter::Linear);
    EXPECT_EQ(s0.wrapS, scene::Wrap::ClampToEdge);
    EXPECT_EQ(s0.wrapT, scene::Wrap::MirroredRepeat);
    EXPECT_EQ(model->samplers[1], scene::Sampler{});
    ASSERT_EQ(model->textures.size(), 3u);
    EXPECT_EQ(model->textures[0].sampler, 0u);
    EXPECT_EQ(model->textures[1].sampler, 2u);  // the added default
    EXPECT_EQ(model->textures[2].sampler, 1u);
    // Images: 0 is base colour (sRGB) and normal (linear); 1 is occlusion, emissive, metallicRoughness,
    // specular (linear) and specular colour (sRGB).
    ASSERT_EQ(model->images.size(), 2u);
    EXPECT_TRUE(model->images[0].usedAsSrgb);
    EXPECT_TRUE(model->images[0].usedAsLinear);
    EXPECT_TRUE(model->images[1].usedAsSrgb);
    EXPECT_TRUE(model->images[1].usedAsLinear);
    EXPECT_EQ(model->images[0].name, "a.png");
    EXPECT_EQ(model->images[0].width, 2u);
    EXPECT_EQ(model->images[0].rgba8, (std::vector<uint8_t>{255, 0, 0, 255, 0, 128, 255, 64}));
}

TEST(GltfMaterials, DefaultsAndSlotFlags) {
    const fs::path dir = testScratchDir();
    writeBytes(dir / "a.png", twoPixelPng(dir));
    writeBytes(dir / "b.png", twoPixelPng(dir));
    GltfBuilder b = withTriangle(0);
    b.j["images"] = json::array({{{"uri", "a.png"}}, {{"uri", "b.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}, {{"source", 1}}});
    b.j["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                                     {"normalTexture", {{"index", 1}}}}});
    auto model = importGltf(b.write(dir, "mat"));
    ASSERT_TRUE(model.ok()) << model.error();
    const scene::Material& m = model->materials[0];
    EXPECT_EQ(m.baseColorFactor, glm::vec4(1));
    EXPECT_EQ(m.metallicFactor, 1.0f);
    EXPECT_EQ(m.alphaMode, scene::AlphaMode::Opaque);
    EXPECT_EQ(m.alphaCutoff, 0.5f);
    EXPECT_FALSE(m.doubleSided);
    EXPECT_FALSE(m.unlit);
    EXPECT_EQ(m.ior, 1.5f);
    EXPECT_FALSE(m.emissive.valid());
    EXPECT_TRUE(model->images[0].usedAsSrgb);
    EXPECT_FALSE(model->images[0].usedAsLinear);
    EXPECT_FALSE(model->images[1].usedAsSrgb);
    EXPECT_TRUE(model->images[1].usedAsLinear);
}

TEST(GltfMaterials, ImagesFromBufferViewDataUriAndFile) {
    const fs::path dir = testScratchDir();
    const std::vector<uint8_t> png8 = twoPixelPng(dir), png16 = twoPixelPng(dir, 16);
    writeBytes(dir / "file.png", png8);
    GltfBuilder b = withTriangle(0);
    const int view = b.view(png16);
    b.j["images"] = json::array({{{"bufferView", view}, {"mimeType", "image/png"}},
                                 {{"uri", "data:image/png;base64," + base64(png8)}},
                                 {{"uri", "file.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}, {{"source", 1}}, {{"source", 2}}});
    b.j["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                                     {"emissiveTexture", {{"index", 1}}},
                                     {"occlusionTexture", {{"index", 2}}}}});
    for (auto mode : {GltfBuilder::Buffers::DataUri, GltfBuilder::Buffers::Glb}) {
        auto model = importGltf(b.write(dir, "img", mode));
        ASSERT_TRUE(model.ok()) << model.error();
        ASSERT_EQ(model->images.size(), 3u);
        for (const scene::TextureImage& img : model->images) {
            EXPECT_EQ(img.width, 2u);
            EXPECT_EQ(img.height, 1u);
            // The 16-bit PNG holds 128/255 * 65535 = 32896, back to 8 bits: 128.
            EXPECT_EQ(img.rgba8, (std::vector<uint8_t>{255, 0, 0, 255, 0, 128, 255, 64})) << img.name;
        }
        EXPECT_EQ(model->images[0].name, "image 0");
        EXPECT_EQ(model->images[2].name, "file.png");
    }
}

TEST(GltfMaterials, ImagesOfTheSameBytesAreOneImage) {
    // Images naming one file, or one buffer view, are decoded (and uploaded) once; their slots' view formats
    // add up. A data URI image and another file stay their own.
    const fs::path dir = testScratchDir();
    const std::vector<uint8_t> png = twoPixelPng(dir);
    writeBytes(dir / "a.png", png);
    writeBytes(dir / "b.png", png);
    GltfBuilder b = withTriangle(0);
    const int view = b.view(png);
    b.j["images"] = json::array({{{"uri", "a.png"}}, {{"uri", "a.png"}}, {{"bufferView", view}, {"mimeType", "image/png"}},
                                 {{"bufferView", view}, {"mimeType", "image/png"}}, {{"uri", "b.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}, {{"source", 1}}, {{"source", 2}}, {{"source", 3}}, {{"source", 4}}});
    b.j["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}},
                                                              {"metallicRoughnessTexture", {{"index", 2}}}}},
                                     {"normalTexture", {{"index", 1}}},
                                     {"emissiveTexture", {{"index", 3}}},
                                     {"occlusionTexture", {{"index", 4}}}}});
    auto model = importGltf(b.write(dir, "same"));
    ASSERT_TRUE(model.ok()) << model.error();
    ASSERT_EQ(model->images.size(), 3u);
    ASSERT_EQ(model->textures.size(), 5u);
    const std::vector<uint32_t> expected = {0, 0, 1, 1, 2};
    for (size_t t = 0; t < 5; ++t) EXPECT_EQ(model->textures[t].image, expected[t]) << "texture " << t;
    EXPECT_EQ(model->images[0].name, "a.png");
    EXPECT_EQ(model->images[2].name, "b.png");
    for (const scene::TextureImage& img : model->images) {
        EXPECT_TRUE(img.usedAsLinear) << img.name;
        EXPECT_EQ(img.rgba8, (std::vector<uint8_t>{255, 0, 0, 255, 0, 128, 255, 64})) << img.name;
    }
    EXPECT_TRUE(model->images[0].usedAsSrgb);   // base colour, with the normal map's linear view
    EXPECT_TRUE(model->images[1].usedAsSrgb);   // emissive, with metallic-roughness
    EXPECT_FALSE(model->images[2].usedAsSrgb);  // occlusion alone
}

TEST(GltfMaterials, GreyImagesAreReplicatedToRgb) {
    const fs::path dir = testScratchDir();
    image::Image grey(1, 1, 1, 0.2f);
    ASSERT_TRUE(image::writePng(dir / "g.png", grey).ok());
    GltfBuilder b = withTriangle(0);
    b.j["images"] = json::array({{{"uri", "g.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}});
    b.j["materials"] = json::array({{{"occlusionTexture", {{"index", 0}}}}});
    auto model = importGltf(b.write(dir, "grey"));
    ASSERT_TRUE(model.ok()) << model.error();
    EXPECT_EQ(model->images[0].rgba8, (std::vector<uint8_t>{51, 51, 51, 255}));
}

TEST(GltfMaterials, UnsupportedTextureSourcesAreDroppedWithAWarning) {
    GltfBuilder b = withTriangle(0);
    b.j["extensionsUsed"] = {"EXT_texture_webp"};
    b.j["images"] = json::array({{{"uri", "x.webp"}}});
    b.j["textures"] = json::array({{{"extensions", {{"EXT_texture_webp", {{"source", 0}}}}}}});
    b.j["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
    LogCapture log;
    auto model = importGltf(b.write(testScratchDir(), "webp"));
    ASSERT_TRUE(model.ok()) << model.error();
    EXPECT_FALSE(model->materials[0].baseColor.valid());
    EXPECT_TRUE(model->textures.empty());
    EXPECT_TRUE(model->images.empty());  // the webp image is never decoded
    ASSERT_EQ(log.warnings.size(), 2u);  // the unsupported extension, the dropped texture
    EXPECT_NE(log.warnings[0].find("extensions not supported, rendered without them: EXT_texture_webp"),
              std::string::npos);
    EXPECT_NE(log.warnings[1].find("1 textures have only an unsupported source"), std::string::npos);
}

TEST(GltfMaterials, TextureWithoutAnySourceIsAnError) {
    GltfBuilder b = withTriangle(-1);
    b.j["textures"] = json::array({json::object()});
    const fs::path file = b.write(testScratchDir(), "nosource");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": texture 0 has no source image");
}

TEST(GltfMaterials, MissingImageFileIsAnError) {
    GltfBuilder b = withTriangle(0);
    b.j["images"] = json::array({{{"uri", "gone.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}});
    b.j["materials"] = json::array({{{"emissiveTexture", {{"index", 0}}}}});
    const fs::path file = b.write(testScratchDir(), "gone");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": missing image file 'gone.png'");
}

// An image file that is there but cannot be read says why, as a buffer file does (both had been reported as
// missing, or in tinygltf's "File open error"). Not readable is checked as a non-root user only (root reads it).
TEST(GltfMaterials, AnEmptyOrUnreadableImageFileSaysWhy) {
    GltfBuilder b = withTriangle(0);
    b.j["images"] = json::array({{{"uri", "empty.png"}}});
    b.j["textures"] = json::array({{{"source", 0}}});
    b.j["materials"] = json::array({{{"emissiveTexture", {{"index", 0}}}}});
    const fs::path dir = testScratchDir();
    const fs::path file = b.write(dir, "empty");
    writeText(dir / "empty.png", "");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error(), file.string() + ": image file 'empty.png': empty file");
    if (::geteuid() != 0) {
        writeText(dir / "empty.png", "x");
        fs::permissions(dir / "empty.png", fs::perms::none);
        model = importGltf(file);
        fs::permissions(dir / "empty.png", fs::perms::owner_all);
        ASSERT_FALSE(model.ok());
        EXPECT_EQ(model.error(), file.string() + ": image file 'empty.png': Permission denied");
    }
}

TEST(GltfMaterials, CorruptImageIsAnError) {
    GltfBuilder b = withTriangle(0);
    std::vector<uint8_t> junk = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 1, 2, 3};
    b.j["images"] = json::array({{{"uri", "data:image/png;base64," + base64(junk)}}});
    b.j["textures"] = json::array({{{"source", 0}}});
    b.j["materials"] = json::array({{{"emissiveTexture", {{"index", 0}}}}});
    const fs::path file = b.write(testScratchDir(), "junk");
    auto model = importGltf(file);
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error().rfind(file.string() + ": image 0 'image 0': ", 0), 0u) << model.error();
}

// A data URI image that is not PNG or JPEG names its type (a KTX2 one had been "empty data URI": tinygltf
// decodes data URIs of a few fixed types only and leaves the others unread); one of those types in a form
// tinygltf does not read (not base64) says which forms are read.
TEST(GltfMaterials, DataUriImagesOfAnotherTypeNameIt) {
    const std::string bytes = base64({0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'});
    const std::pair<std::string, std::string> cases[] = {
        {"data:image/ktx2;base64," + bytes, "data URI of type image/ktx2 is not supported (PNG or JPEG images only)"},
        {"data:image/webp;base64," + bytes, "data URI of type image/webp is not supported (PNG or JPEG images only)"},
        {"data:;base64," + bytes, "data URI of type (none) is not supported (PNG or JPEG images only)"},
        {"data:image/png,rawbytes", "data URI not read (only base64 ones that start 'data:image/png;base64,' or "
                                    "'data:image/jpeg;base64,' are)"},
    };
    for (const auto& [uri, problem] : cases) {
        GltfBuilder b = withTriangle(0);
        b.j["images"] = json::array({{{"uri", uri}}});
        b.j["textures"] = json::array({{{"source", 0}}});
        b.j["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
        const fs::path file = b.write(testScratchDir(), "uri");
        auto model = importGltf(file);
        ASSERT_FALSE(model.ok()) << uri;
        EXPECT_EQ(model.error(), file.string() + ": image 0 'image 0': " + problem);
    }
}

TEST(GltfMaterials, MaterialIndexOutOfRangeIsAnError) {
    GltfBuilder b = withTriangle(3);
    auto model = importGltf(b.write(testScratchDir(), "mat"));
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("mesh 0 primitive 0: material 3 does not exist"), std::string::npos);
}

// Factors outside the ranges of the glTF schema and of the material extensions: errors naming the material and
// the value (emissiveFactor 1e39 and emissiveStrength -5 had rendered Inf and negative pixels).
TEST(GltfMaterials, FactorsOutOfRangeAreErrors) {
    struct Case {
        json material;
        const char* message;
    };
    const Case cases[] = {
        {{{"emissiveFactor", {1e39, 1, 1}}}, "materials[0].emissiveFactor[0]: 1e+39 is beyond single precision's range"},
        {{{"emissiveFactor", {2, 1, 1}}}, "material 0: emissiveFactor[0] 2: expected 0..1"},
        {{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1.5, 1}}}}}, "material 0: baseColorFactor[2] 1.5: expected 0..1"},
        {{{"pbrMetallicRoughness", {{"metallicFactor", -0.1}}}}, "material 0: metallicFactor -0.1: expected 0..1"},
        {{{"pbrMetallicRoughness", {{"roughnessFactor", 2}}}}, "material 0: roughnessFactor 2: expected 0..1"},
        {{{"alphaCutoff", -1}}, "material 0: alphaCutoff -1: expected a number >= 0"},
        {{{"occlusionTexture", {{"index", 0}, {"strength", 3}}}}, "material 0: occlusionTexture.strength 3: expected 0..1"},
        {{{"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", -5}}}}}},
         "material 0: emissiveStrength -5: expected a number >= 0"},
        {{{"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 1e39}}}}}},
         "materials[0].extensions.KHR_materials_emissive_strength.emissiveStrength: 1e+39 is beyond single "
         "precision's range"},
        {{{"extensions", {{"KHR_materials_ior", {{"ior", 0.5}}}}}}, "material 0: ior 0.5: expected 0 or a number >= 1"},
        {{{"extensions", {{"KHR_materials_specular", {{"specularFactor", 1.5}}}}}},
         "material 0: specularFactor 1.5: expected 0..1"},
        {{{"extensions", {{"KHR_materials_specular", {{"specularColorFactor", {1, -1, 1}}}}}}},
         "material 0: specularColorFactor[1] -1: expected a number >= 0"},
    };
    const fs::path dir = testScratchDir();
    writeBytes(dir / "a.png", twoPixelPng(dir));
    for (const Case& c : cases) {
        GltfBuilder b = withTriangle(0);
        b.j["images"] = json::array({{{"uri", "a.png"}}});
        b.j["textures"] = json::array({{{"source", 0}}});
        b.j["materials"] = json::array({c.material});
        auto model = importGltf(b.write(dir, "range"));
        ASSERT_FALSE(model.ok()) << c.material.dump();
        EXPECT_NE(model.error().find(c.message), std::string::npos) << model.error();
    }
    // The ends of each range load, and so does ior 0, which the KHR_materials_ior schema allows besides >= 1.
    GltfBuilder b = withTriangle(0);
    b.j["materials"] = json::array({{{"emissiveFactor", {0, 1, 0}},
                                     {"alphaCutoff", 0},
                                     {"pbrMetallicRoughness", {{"metallicFactor", 0}, {"roughnessFactor", 1}}},
                                     {"extensions", {{"KHR_materials_ior", {{"ior", 0}}},
                                                     {"KHR_materials_emissive_strength", {{"emissiveStrength", 0}}}}}}});
    auto model = importGltf(b.write(dir, "edges"));
    EXPECT_TRUE(model.ok()) << model.error();
}

}  // namespace
}  // namespace prism::test
