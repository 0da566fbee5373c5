// The specialised shader variants (shaders/shared/features.h, passes/surface_features.cpp): each draw's pipeline
// compiles out the features neither it nor the frame uses, and must give the picture of the generic shader,
// which tests every feature at run time. The scene uses every feature a variant can drop: all seven texture
// slots (one through TEXCOORD_1 with a transform), vertex colours, vertex tangents and derived frames, MASK,
// unlit, point and spot lights, shadows, on both shading paths, under each tone mapper and background.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/gpu_scene.h"
#include "image/compare.h"
#include "passes/surface_features.h"
#include "render_fixture.h"
#include "scene/camera.h"
#include "scene/procedural.h"
#include "shared/features.h"

namespace prism {
namespace {

// A 16x16 image whose channels vary across it, so that every slot that reads it shows in the picture.
scene::TextureImage patternImage() {
    scene::TextureImage im;
    im.name = "pattern";
    im.width = im.height = 16;
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
            const bool check = ((x / 4) + (y / 4)) % 2 == 0;
            im.rgba8.push_back(uint8_t(40 + x * 13));
            im.rgba8.push_back(uint8_t(check ? 220 : 60));
            im.rgba8.push_back(uint8_t(200 - y * 9));
            im.rgba8.push_back(uint8_t(check ? 255 : 90));
        }
    im.usedAsSrgb = im.usedAsLinear = true;
    return im;
}

// A sphere whose material reads the pattern through the slots `use` names.
scene::Model texturedSphere(scene::Material m, bool tangents, bool colours) {
    scene::Model s = scene::makeSphere(0.45f, 40, m);
    s.images.push_back(patternImage());
    s.samplers.push_back(scene::Sampler{});
    s.textures.push_back(scene::Texture{0, 0});
    scene::Primitive& p = s.meshes[0].primitives[0];
    p.hasTangents = tangents;
    if (colours)
        for (scene::Vertex& v : p.vertices)
            v.color = glm::vec4(0.6f + 0.4f * v.position.x / 0.45f, 0.8f, 0.6f - 0.4f * v.position.y / 0.45f, 1.0f);
    for (scene::Vertex& v : p.vertices) v.uv1 = glm::vec2(v.uv0.y, v.uv0.x) * 3.0f;  // differs from uv0
    return s;
}

scene::TextureRef pattern(uint32_t texCoord = 0) {
    scene::TextureRef r;
    r.texture = 0;
    r.texCoord = texCoord;
    return r;
}

scene::Scene featureScene(uint32_t msaa) {
    scene::Scene s = test::blankScene(160, 96);
    s.render.msaa = msaa;
    s.render.tonemap = scene::ToneMapper::Aces;
    s.environment.source = scene::EnvironmentSource::Procedural;
    s.environment.background = scene::BackgroundKind::Skybox;

    scene::Material all;  // every slot, the normal map through TEXCOORD_1 with a transform
    all.baseColor = all.metallicRoughness = all.occlusion = all.emissive = all.specular = all.specularColor =
        pattern();
    all.occlusion.transform.offset = glm::vec2(0.25f, 0.0f);  // its own fetch (not the metallic-roughness one)
    all.normal = pattern(1);
    all.normal.transform.scale = glm::vec2(2.0f);
    all.normal.transform.rotation = 0.3f;
    all.emissiveFactor = glm::vec3(0.4f);
    all.metallicFactor = 0.6f;
    all.specularColorFactor = glm::vec3(0.8f, 1.0f, 0.9f);
    scene::appendModel(s.model, texturedSphere(all, true, true), glm::translate(glm::mat4(1), glm::vec3(-1.0f, 0.5f, 0)));

    scene::Material masked;  // a normal map without tangents (derived frame), cut by alpha, occlusion in MR's R
    masked.baseColor = masked.normal = masked.metallicRoughness = masked.occlusion = pattern();
    masked.alphaMode = scene::AlphaMode::Mask;
    masked.alphaCutoff = 0.5f;
    masked.doubleSided = true;
    masked.metallicFactor = 0.0f;
    scene::appendModel(s.model, texturedSphere(masked, false, false), glm::translate(glm::mat4(1), glm::vec3(0, 0.5f, 0)));

    scene::Material unlit;
    unlit.baseColor = pattern();
    unlit.unlit = true;
    scene::appendModel(s.model, texturedSphere(unlit, true, true), glm::translate(glm::mat4(1), glm::vec3(1.0f, 0.5f, 0)));

    scene::Material floor;  // no texture at all
    floor.baseColorFactor = glm::vec4(0.7f, 0.7f, 0.65f, 1.0f);
    floor.metallicFactor = 0.0f;
    floor.roughnessFactor = 0.6f;
    scene::appendModel(s.model, scene::makePlane(6.0f, floor), glm::translate(glm::mat4(1), glm::vec3(0, -0.2f, 0)));

    s.model.lights.push_back(test::shadowedSun({-0.4f, -0.8f, -0.45f}, 2.0f));
    scene::Light point;
    point.type = scene::LightType::Point;
    point.position = glm::vec3(0.5f, 1.2f, 1.0f);
    point.intensity = 3.0f;
    point.color = glm::vec3(1.0f, 0.6f, 0.4f);
    s.model.lights.push_back(point);
    scene::Light spot;
    spot.type = scene::LightType::Spot;
    spot.position = glm::vec3(-1.5f, 2.0f, 1.5f);
    spot.direction = glm::normalize(glm::vec3(0.5f, -1.0f, -0.6f));
    spot.intensity = 8.0f;
    spot.outerConeAngle = 0.5f;
    spot.castShadows = true;
    s.model.lights.push_back(spot);
    s.camera = scene::lookAtCamera({0.3f, 1.6f, 3.2f}, {0, 0.2f, 0});
    return s;
}

// Specialised against generic, tone-mapped and scene-linear: the variants only drop code the draw never runs, so
// the pictures agree to float rounding (measured: see the printed figures), while a dropped feature a draw
// uses changes hundreds of pixels by far more.
void expectSameAsGeneric(const scene::Scene& s, passes::ShadingPath path, const char* what) {
    passes::RenderOptions generic, specialised;
    generic.path = specialised.path = path;
    generic.specialize = false;
    const test::Rendered g = test::renderScene(s, true, generic);
    const test::Rendered v = test::renderScene(s, true, specialised);
    ASSERT_FALSE(g.ldr.empty());
    ASSERT_FALSE(v.ldr.empty());
    EXPECT_EQ(g.output.visibility, path == passes::ShadingPath::Visibility) << what;
    EXPECT_EQ(v.output.visibility, path == passes::ShadingPath::Visibility) << what;
    auto ldr = image::compareImages(g.ldr, v.ldr);
    auto hdr = image::compareImages(g.hdr, v.hdr);
    ASSERT_TRUE(ldr.ok()) << ldr.error();
    ASSERT_TRUE(hdr.ok()) << hdr.error();
    std::printf("%s: generic against specialised: PNG %.1f dB (max %.4f), EXR max %.2e, %zu pixels differ\n", what,
                ldr->psnr, ldr->maxAbs, hdr->maxAbs, ldr->differingPixels);
    EXPECT_GE(ldr->psnr, 70.0) << what;
    EXPECT_LE(ldr->maxAbs, 2.0 / 255.0) << what;
}

TEST(ShaderVariants, EveryFeatureGivesTheGenericPictureOnBothPaths) {
    for (uint32_t msaa : {1u, 4u}) {
        const scene::Scene s = featureScene(msaa);
        expectSameAsGeneric(s, passes::ShadingPath::Forward, msaa == 1 ? "forward, 1 sample" : "forward, 4 samples");
        expectSameAsGeneric(s, passes::ShadingPath::Visibility,
                            msaa == 1 ? "visibility, 1 sample" : "visibility, 4 samples");
    }
}

TEST(ShaderVariants, CompositeIsSpecialisedPerToneMapperAndBackground) {
    scene::Scene s = featureScene(1);
    for (scene::ToneMapper t : {scene::ToneMapper::Aces, scene::ToneMapper::KhronosNeutral, scene::ToneMapper::Agx,
                                scene::ToneMapper::Reinhard, scene::ToneMapper::None}) {
        s.render.tonemap = t;
        expectSameAsGeneric(s, passes::ShadingPath::Forward, "tone mapper");
    }
    s.render.tonemap = scene::ToneMapper::KhronosNeutral;
    for (scene::BackgroundKind b : {scene::BackgroundKind::Blur, scene::BackgroundKind::Color,
                                    scene::BackgroundKind::Transparent}) {
        s.environment.background = b;
        s.environment.backgroundColor = glm::vec3(0.2f, 0.4f, 0.9f);
        expectSameAsGeneric(s, passes::ShadingPath::Forward, "background");
    }
}

// Occlusion in the metallic-roughness texel's R (one fetch for both, kMaterialOcclusionInMr) against occlusion
// fetched on its own (through TEXCOORD_1, equal to TEXCOORD_0 here): the same picture, both for glTF's ORM (one
// texture for both slots) and for two images that the GPU scene packs into one (gpu/texture_packing.h).
TEST(ShaderVariants, OcclusionReadWithMetallicRoughnessEqualsItsOwnFetch) {
    auto render = [](bool twoImages, bool ownFetch) {
        scene::Scene s = test::blankScene(96, 64);
        s.environment.source = scene::EnvironmentSource::Procedural;
        scene::Material m;
        m.baseColor = m.metallicRoughness = m.occlusion = pattern();
        m.occlusion.scale = 0.9f;
        if (twoImages) m.occlusion.texture = 1;
        if (ownFetch) m.occlusion.texCoord = 1;
        scene::Model sphere = texturedSphere(m, true, false);
        if (twoImages) {  // an occlusion image of its own: the pattern's green as grey
            scene::TextureImage ao = patternImage();
            for (size_t i = 0; i < ao.rgba8.size(); i += 4) ao.rgba8[i] = ao.rgba8[i + 2] = ao.rgba8[i + 1];
            sphere.images.push_back(std::move(ao));
            sphere.textures.push_back(scene::Texture{1, 0});
        }
        for (scene::Vertex& v : sphere.meshes[0].primitives[0].vertices) v.uv1 = v.uv0;
        s.model = std::move(sphere);
        s.camera = scene::lookAtCamera({0, 0, 1.6f}, {0, 0, 0});
        return test::renderScene(s, true);
    };
    for (bool twoImages : {false, true}) {
        const test::Rendered once = render(twoImages, false), twice = render(twoImages, true);
        ASSERT_FALSE(once.ldr.empty());
        ASSERT_FALSE(twice.ldr.empty());
        auto d = image::compareImages(once.hdr, twice.hdr);
        ASSERT_TRUE(d.ok()) << d.error();
        EXPECT_LE(d->maxAbs, 1e-3) << (twoImages ? "two images, packed: " : "one texture: ") << d->differingPixels
                                   << " pixels differ";
    }
    const test::Rendered once = render(false, false);
    // And the occlusion shows: without it the picture is brighter.
    auto none = [&] {
        scene::Scene s = test::blankScene(96, 64);
        s.environment.source = scene::EnvironmentSource::Procedural;
        scene::Material m;
        m.baseColor = m.metallicRoughness = pattern();
        s.model = texturedSphere(m, true, false);
        s.camera = scene::lookAtCamera({0, 0, 1.6f}, {0, 0, 0});
        return test::renderScene(s, true);
    }();
    auto e = image::compareImages(once.hdr, none.hdr);
    ASSERT_TRUE(e.ok()) << e.error();
    EXPECT_GT(e->maxAbs, 0.05) << "occlusion had no effect";
}

// A 16x16 normal map of bumps, unit vectors encoded in 8 bits.
scene::TextureImage bumpImage() {
    scene::TextureImage im;
    im.name = "bumps";
    im.width = im.height = 16;
    for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) {
            const glm::vec3 n = glm::normalize(glm::vec3(0.8f * std::sin(float(x) * 0.8f),
                                                         0.6f * std::cos(float(y) * 1.1f), 1.0f));
            for (int c = 0; c < 3; ++c) im.rgba8.push_back(uint8_t(std::lround((n[c] * 0.5f + 0.5f) * 255.0f)));
            im.rgba8.push_back(255);
        }
    im.usedAsLinear = true;
    return im;
}

// The normal map in the base colour and metallic-roughness texels' alpha (kMaterialNormalInAlpha, packed by the
// GPU scene) against the map fetched on its own (through an identical sampler of its own, which the packing
// does not join): the same picture up to the rebuilt z, on both shading paths, with tangents and without.
TEST(ShaderVariants, NormalMapInTheAlphaChannelsEqualsItsOwnFetch) {
    auto render = [](bool ownFetch, bool tangents, passes::ShadingPath path, bool withMap, bool* packed) {
        scene::Scene s = test::blankScene(96, 64);
        s.environment.source = scene::EnvironmentSource::Procedural;
        scene::Material m;
        m.baseColor = pattern();
        m.metallicRoughness = pattern();
        m.metallicRoughness.texture = 1;
        m.roughnessFactor = 0.5f;
        m.metallicFactor = 0.3f;
        if (withMap) {
            m.normal = pattern();
            m.normal.texture = ownFetch ? 3 : 2;
            m.normal.scale = 0.8f;
        }
        scene::Model sphere = texturedSphere(m, tangents, false);
        sphere.images.push_back(patternImage());  // image 1: metallic-roughness, apart from the base colour
        sphere.images.push_back(bumpImage());     // image 2
        sphere.samplers.push_back(scene::Sampler{});
        sphere.textures.push_back(scene::Texture{1, 0});
        sphere.textures.push_back(scene::Texture{2, 0});
        sphere.textures.push_back(scene::Texture{2, 1});  // the same map through sampler 1
        scene::Light sun;
        sun.direction = glm::normalize(glm::vec3(-0.4f, -0.5f, -1.0f));
        sun.intensity = 2.0f;
        sphere.lights.push_back(sun);
        auto gs = gpu::GpuScene::create(test::gpu(), sphere);
        EXPECT_TRUE(gs.ok()) << gs.error();
        if (gs.ok()) *packed = ((*gs)->materialRecords()[0].flags.y & gpu::kMaterialNormalInAlpha) != 0u;
        s.model = std::move(sphere);
        s.camera = scene::lookAtCamera({0, 0, 1.6f}, {0, 0, 0});
        passes::RenderOptions o;
        o.path = path;
        return test::renderScene(s, true, o);
    };
    for (passes::ShadingPath path : {passes::ShadingPath::Forward, passes::ShadingPath::Visibility})
        for (bool tangents : {true, false}) {
            const char* what = tangents ? "tangents" : "derived frame";
            bool packed = false, apart = true, none = true;
            const test::Rendered inAlpha = render(false, tangents, path, true, &packed);
            const test::Rendered own = render(true, tangents, path, true, &apart);
            const test::Rendered flat = render(false, tangents, path, false, &none);
            ASSERT_FALSE(inAlpha.ldr.empty());
            ASSERT_FALSE(own.ldr.empty());
            ASSERT_FALSE(flat.ldr.empty());
            EXPECT_TRUE(packed) << what << ": the map was not packed";
            EXPECT_FALSE(apart) << what << ": the map with a sampler of its own was packed";
            auto d = image::compareImages(inAlpha.ldr, own.ldr);
            ASSERT_TRUE(d.ok()) << d.error();
            std::printf("%s: in the alpha channels against its own fetch %.1f dB, max %.4f\n", what, d->psnr,
                        d->maxAbs);
            EXPECT_GE(d->psnr, 50.0) << what;
            // And the map shows: without it the picture is far off.
            auto e = image::compareImages(inAlpha.ldr, flat.ldr);
            ASSERT_TRUE(e.ok()) << e.error();
            EXPECT_LT(e->psnr, 35.0) << what << ": the normal map had no effect";
        }
}

// The keys themselves: what each draw of the scene above asks for.
TEST(ShaderVariants, DrawFeaturesNameWhatTheDrawAndFrameUse) {
    const scene::Scene s = featureScene(1);
    auto gs = gpu::GpuScene::create(test::gpu(), s.model);
    ASSERT_TRUE(gs.ok()) << gs.error();
    const auto& draws = (*gs)->draws();
    ASSERT_EQ(draws.size(), 4u);
    gpu::Frame frame{};
    frame.counts.x = 2;
    frame.lights[0].direction.w = float(gpu::kLightDirectional);
    frame.lights[0].color.w = -1.0f;
    frame.lights[1].direction.w = float(gpu::kLightSpot);
    frame.lights[1].color.w = 0.0f;  // shadow layer 0
    const uint32_t frameBits = passes::frameFeatures(frame);
    const auto lights = [](uint32_t n) { return (n + 1u) << gpu::kFeatureLightCountShift; };
    EXPECT_EQ(frameBits, gpu::kFeatureLocalLights | gpu::kFeatureShadows | gpu::kFeatureIrradianceCube | lights(2));
    frame.counts.x = 1;
    frame.counts.z = gpu::kFrameShIrradiance;
    EXPECT_EQ(passes::frameFeatures(frame), gpu::kFeatureShIrradiance | lights(1)) << "one unshadowed sun, SH9";
    frame.counts.x = 0;
    EXPECT_EQ(passes::frameFeatures(frame), gpu::kFeatureShIrradiance | lights(0)) << "no light";
    frame.counts.x = PRISM_MAX_LIGHTS;
    for (uint32_t i = 0; i < PRISM_MAX_LIGHTS; ++i) frame.lights[i].color.w = -1.0f;
    EXPECT_EQ(passes::frameFeatures(frame) & gpu::kFeatureLightCountMask, lights(PRISM_MAX_LIGHTS)) << "the most";
    // The specular mips' roughness: prism-bake's table m / (mips - 1) needs no lookup, any other does.
    frame.env.w = 6.0f;
    for (uint32_t m = 0; m < 6; ++m) frame.mipRoughness[m / 4][m % 4] = float(m) / 5.0f;
    EXPECT_EQ(passes::frameFeatures(frame) & gpu::kFeatureMipRoughnessTable, 0u) << "linear table";
    frame.mipRoughness[0][2] = 0.5f;
    EXPECT_NE(passes::frameFeatures(frame) & gpu::kFeatureMipRoughnessTable, 0u) << "another table";

    const auto& materials = (*gs)->materialRecords();
    const uint32_t all = passes::drawFeatures(0, draws[0], materials[draws[0].material]);
    EXPECT_EQ(all, gpu::kFeatureTextures | gpu::kFeatureTangentFrame | gpu::kFeatureVertexColor | gpu::kFeatureUv1 |
                       gpu::kFeatureSpecularColor)
        << "a specular colour (its texture, and a factor that is not grey)";
    const uint32_t masked = passes::drawFeatures(0, draws[1], materials[draws[1].material]);
    EXPECT_EQ(masked, (1u << gpu::kMaterialTextureBaseColor) | (1u << gpu::kMaterialTextureNormal) |
                          (1u << gpu::kMaterialTextureMetallicRoughness) | gpu::kFeatureAlphaMask |
                          gpu::kFeatureDerivedFrame)
        << "occlusion is read with the metallic-roughness texel";
    const uint32_t unlit = passes::drawFeatures(0, draws[2], materials[draws[2].material]);
    EXPECT_EQ(unlit, (1u << gpu::kMaterialTextureBaseColor) | gpu::kFeatureUnlit | gpu::kFeatureVertexColor)
        << "tangents without a normal map are not fetched";
    EXPECT_EQ(passes::drawFeatures(frameBits, draws[3], materials[draws[3].material]), frameBits);
    gpu::Material tinted = materials[draws[3].material];
    tinted.specularColor = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    EXPECT_EQ(passes::drawFeatures(0, draws[3], tinted) & gpu::kFeatureSpecularColor, 0u) << "a grey factor";
    tinted.specularColor = glm::vec4(0.5f, 0.6f, 0.5f, 1.0f);
    EXPECT_NE(passes::drawFeatures(0, draws[3], tinted) & gpu::kFeatureSpecularColor, 0u) << "a tinted factor";

    // Four distinct keys: each draw its own within the limit, their union for all beyond it.
    const auto own = passes::featureKeys(draws, materials, frameBits, 4);
    EXPECT_EQ(own, (std::vector<uint32_t>{all | frameBits, masked | frameBits, unlit | frameBits, frameBits}));
    const auto shared = passes::featureKeys(draws, materials, frameBits, 3);
    EXPECT_EQ(shared, std::vector<uint32_t>(4, all | masked | unlit | frameBits));
}

}  // namespace
}  // namespace prism
