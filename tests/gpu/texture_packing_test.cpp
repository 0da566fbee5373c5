// gpu/texture_packing: separate occlusion and metallic-roughness images that a material reads the same way become
// one packed image (R occlusion, G roughness, B metallic) that both slots name; anything else stays as it was.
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

}  // namespace
}  // namespace prism::gpu
