// gpu/texture_packing: separate occlusion and metallic-roughness images that a material reads the same way become
// one packed image (R occlusion, G roughness, B metallic) that both slots name; an OPAQUE material's normal map
// read the same way as its base colour and metallic-roughness goes into their alpha channels; anything else stays
// as it was.
#include <gtest/gtest.h>

#include "gpu/texture_packing.h"

namespace prism::gpu {
namespace {

scene::TextureImage image(const char* name, uint32_t w, uint32_t h, uint8_t seed) {
    scene::TextureImage im;
    im.name = name;
    im.width = w;
    im.height = h;
    for (uint32_t i = 0; i < w * h * 4; ++i) im.rgba8.push_back(uint8_t(seed + i * 7));
    return im;
}

// Images: 0 occlusion, 1 metallic-roughness (4x2 each), 2 a 2x2 one; textures 0 -> 0, 1 -> 1, 2 -> 2, 3 -> image 1
// through another sampler. Material 0 reads occlusion 0 and metallic-roughness 1 the same way.
scene::Model model() {
    scene::Model m;
    m.images = {image("ao.png", 4, 2, 1), image("mr.png", 4, 2, 100), image("small.png", 2, 2, 50)};
    scene::Sampler nearest;
    nearest.magFilter = nearest.minFilter = scene::Filter::Nearest;
    m.samplers = {scene::Sampler{}, nearest};
    m.textures = {{0, 0}, {1, 0}, {2, 0}, {1, 1}};
    scene::Material a;
    a.occlusion.texture = 0;
    a.occlusion.scale = 0.5f;
    a.metallicRoughness.texture = 1;
    m.materials = {a};
    return m;
}

TEST(TexturePacking, OcclusionAndMetallicRoughnessBecomeOneImage) {
    scene::Model m = model();
    m.materials.push_back(m.materials[0]);  // a second material with the same pair shares the packed image
    const TextureSet ts = packTextures(m);
    ASSERT_EQ(ts.packed.size(), 1u);
    ASSERT_EQ(ts.images.size(), 4u);
    ASSERT_EQ(ts.textures.size(), 5u);
    EXPECT_EQ(ts.textures[4].image, 3u);
    EXPECT_EQ(ts.textures[4].sampler, 0u);
    const scene::TextureImage& p = *ts.images[3];
    EXPECT_EQ(&p, &ts.packed[0]);
    EXPECT_EQ(p.width, 4u);
    EXPECT_EQ(p.height, 2u);
    ASSERT_EQ(p.rgba8.size(), 32u);
    for (size_t i = 0; i < 32; i += 4) {
        EXPECT_EQ(p.rgba8[i], m.images[0].rgba8[i]) << "R is occlusion";
        EXPECT_EQ(p.rgba8[i + 1], m.images[1].rgba8[i + 1]) << "G is roughness";
        EXPECT_EQ(p.rgba8[i + 2], m.images[1].rgba8[i + 2]) << "B is metallic";
        EXPECT_EQ(p.rgba8[i + 3], 255);
    }
    for (const scene::Material& mat : ts.materials) {
        EXPECT_EQ(mat.occlusion.texture, 4);
        EXPECT_EQ(mat.metallicRoughness.texture, 4);
        EXPECT_EQ(mat.occlusion.scale, 0.5f) << "the strength stays";
    }
    // The model's own lists come first, unchanged.
    for (size_t i = 0; i < m.images.size(); ++i) EXPECT_EQ(ts.images[i], &m.images[i]);
}

TEST(TexturePacking, PairsReadDifferentlyStayApart) {
    auto unchanged = [](const scene::Model& m, const char* what) {
        const TextureSet ts = packTextures(m);
        EXPECT_TRUE(ts.packed.empty()) << what;
        EXPECT_EQ(ts.textures.size(), m.textures.size()) << what;
        EXPECT_EQ(ts.materials[0].occlusion.texture, m.materials[0].occlusion.texture) << what;
        EXPECT_EQ(ts.materials[0].metallicRoughness.texture, m.materials[0].metallicRoughness.texture) << what;
    };
    scene::Model m = model();
    m.materials[0].occlusion.texCoord = 1;
    unchanged(m, "another uv set");
    m = model();
    m.materials[0].occlusion.transform.offset = {0.5f, 0.0f};
    unchanged(m, "another transform");
    m = model();
    m.materials[0].occlusion.texture = 2;
    unchanged(m, "another size");
    m = model();
    m.materials[0].metallicRoughness.texture = 3;
    unchanged(m, "another sampler");
    m = model();
    m.materials[0].occlusion.texture = 1;
    unchanged(m, "already one texture (ORM)");
    m = model();
    m.materials[0].metallicRoughness = {};
    unchanged(m, "no metallic-roughness texture");
}

// Images: 0 base colour, 1 metallic-roughness, 2 normal (4x2 each), 3 a 2x2 one; textures 0..3 -> images 0..3,
// 4 -> image 2 through another sampler. Material 0 reads base colour, metallic-roughness and normal the same way.
scene::Model normalModel() {
    scene::Model m;
    m.images = {image("bc.png", 4, 2, 1), image("mr.png", 4, 2, 100), image("n.png", 4, 2, 30),
                image("small.png", 2, 2, 50)};
    m.samplers = {scene::Sampler{}, scene::Sampler{}};
    m.textures = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {2, 1}};
    scene::Material a;
    a.baseColor.texture = 0;
    a.metallicRoughness.texture = 1;
    a.normal.texture = 2;
    a.normal.scale = 0.7f;
    m.materials = {a};
    return m;
}

TEST(TexturePacking, AnOpaqueMaterialsNormalMapGoesIntoTheAlphaChannels) {
    scene::Model m = normalModel();
    m.materials.push_back(m.materials[0]);  // the same three textures: the same packed pair
    const TextureSet ts = packTextures(m);
    ASSERT_EQ(ts.packed.size(), 2u);
    ASSERT_EQ(ts.images.size(), 6u);
    ASSERT_EQ(ts.textures.size(), 7u);
    const scene::TextureImage &bc = *ts.images[4], &mr = *ts.images[5];
    EXPECT_EQ(ts.textures[5].image, 4u);
    EXPECT_EQ(ts.textures[6].image, 5u);
    for (size_t i = 0; i < 32; i += 4)
        for (size_t c = 0; c < 3; ++c) {
            EXPECT_EQ(bc.rgba8[i + c], m.images[0].rgba8[i + c]) << "base colour RGB";
            EXPECT_EQ(mr.rgba8[i + c], m.images[1].rgba8[i + c]) << "metallic-roughness RGB";
        }
    for (size_t i = 0; i < 32; i += 4) {
        EXPECT_EQ(mr.rgba8[i + 3], m.images[2].rgba8[i]) << "the normal's x in metallic-roughness alpha";
        EXPECT_EQ(bc.rgba8[i + 3], m.images[2].rgba8[i + 1]) << "the normal's y in base colour alpha";
    }
    EXPECT_TRUE(bc.usedAsSrgb);
    EXPECT_TRUE(mr.usedAsLinear);
    ASSERT_EQ(ts.normalInAlpha.size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
        const scene::Material& mat = ts.materials[k];
        EXPECT_TRUE(ts.normalInAlpha[k]);
        EXPECT_EQ(mat.baseColor.texture, 5);
        EXPECT_EQ(mat.metallicRoughness.texture, 6);
        EXPECT_EQ(mat.normal.texture, 6) << "the normal slot names the metallic-roughness texture";
        EXPECT_EQ(mat.normal.scale, 0.7f) << "the scale stays";
    }
}

TEST(TexturePacking, OcclusionNormalAndMetallicRoughnessShareOneImage) {
    scene::Model m = normalModel();
    m.images.push_back(image("ao.png", 4, 2, 77));  // image 4, texture 5
    m.textures.push_back({4, 0});
    m.materials[0].occlusion.texture = 5;
    const TextureSet ts = packTextures(m);
    ASSERT_EQ(ts.packed.size(), 3u);  // ORM, then base colour + y and ORM + x
    const scene::Material& mat = ts.materials[0];
    EXPECT_TRUE(ts.normalInAlpha[0]);
    EXPECT_EQ(mat.occlusion.texture, mat.metallicRoughness.texture);
    const scene::TextureImage& orm = *ts.images[ts.textures[size_t(mat.metallicRoughness.texture)].image];
    for (size_t i = 0; i < 32; i += 4) {
        EXPECT_EQ(orm.rgba8[i], m.images[4].rgba8[i]) << "R is occlusion";
        EXPECT_EQ(orm.rgba8[i + 1], m.images[1].rgba8[i + 1]) << "G is roughness";
        EXPECT_EQ(orm.rgba8[i + 3], m.images[2].rgba8[i]) << "A is the normal's x";
    }
}

TEST(TexturePacking, NormalMapsReadDifferentlyOrOfNonOpaqueMaterialsStayApart) {
    auto unchanged = [](const scene::Model& m, const char* what) {
        const TextureSet ts = packTextures(m);
        EXPECT_TRUE(ts.packed.empty()) << what;
        EXPECT_FALSE(ts.normalInAlpha[0]) << what;
        EXPECT_EQ(ts.materials[0].normal.texture, m.materials[0].normal.texture) << what;
        EXPECT_EQ(ts.materials[0].baseColor.texture, m.materials[0].baseColor.texture) << what;
    };
    scene::Model m = normalModel();
    m.materials[0].alphaMode = scene::AlphaMode::Mask;
    unchanged(m, "MASK reads the base colour's alpha");
    m.materials[0].alphaMode = scene::AlphaMode::Blend;
    unchanged(m, "BLEND reads the base colour's alpha");
    m = normalModel();
    m.materials[0].normal.texCoord = 1;
    unchanged(m, "another uv set");
    m = normalModel();
    m.materials[0].baseColor.transform.rotation = 0.5f;
    unchanged(m, "another transform");
    m = normalModel();
    m.materials[0].normal.texture = 3;
    unchanged(m, "another size");
    m = normalModel();
    m.materials[0].normal.texture = 4;
    unchanged(m, "another sampler");
    m = normalModel();
    m.materials[0].baseColor = {};
    unchanged(m, "no base colour texture");
    m = normalModel();
    m.materials[0].metallicRoughness = {};
    unchanged(m, "no metallic-roughness texture");
    m = normalModel();
    m.materials[0].normal.texture = 1;
    unchanged(m, "the normal map is the metallic-roughness texture");
}

}  // namespace
}  // namespace prism::gpu
