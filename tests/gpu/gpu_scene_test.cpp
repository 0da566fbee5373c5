// GpuScene from hand-made models: the uploaded buffers byte for byte, material records (factors, flags, texture
// transforms), draws, GPU-generated mip chains (sRGB filtered in linear light), sampler dedup, neutral textures,
// the empty model and the size limit.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/gpu_scene.h"
#include "gpu_test.h"
#include "image/image.h"
#include "scene/procedural.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace prism::gpu {
namespace {

using test::gpu;

scene::TextureImage makeImage(const std::string& name, uint32_t w, uint32_t h, uint32_t seed) {
    scene::TextureImage im;
    im.name = name;
    im.width = w;
    im.height = h;
    im.rgba8.resize(size_t(w) * h * 4);
    uint32_t x = seed * 2654435761u + 12345u;
    for (auto& b : im.rgba8) {  // deterministic noise: every 2x2 average is different
        x = x * 1664525u + 1013904223u;
        b = uint8_t(x >> 24);
    }
    return im;
}

scene::Vertex vertex(float x, float y, float z, float u, float v) {
    scene::Vertex out;
    out.position = {x, y, z};
    out.uv0 = {u, v};
    out.uv1 = {v, u};
    out.color = {x, y, z, 1};
    return out;
}

constexpr float kPi = 3.14159265358979f;

// Two meshes (two primitives + one), three images (12x20 used as sRGB and linear, 8x8, odd 5x3), samplers with a
// duplicate, two materials, three instances (one mirrored).
scene::Model makeModel() {
    scene::Model m;
    m.images = {makeImage("a.png", 12, 20, 1), makeImage("b.png", 8, 8, 2), makeImage("c.png", 5, 3, 3)};
    scene::Sampler nearest;
    nearest.magFilter = nearest.minFilter = scene::Filter::Nearest;
    nearest.mipFilter = scene::MipFilter::None;
    nearest.wrapS = scene::Wrap::ClampToEdge;
    nearest.wrapT = scene::Wrap::MirroredRepeat;
    m.samplers = {scene::Sampler{}, scene::Sampler{}, nearest};
    m.textures = {{0, 0}, {0, 1}, {1, 2}, {2, 0}};

    scene::Material a;
    a.name = "a";
    a.baseColorFactor = {0.5f, 0.25f, 1.0f, 0.75f};
    a.metallicFactor = 0.3f;
    a.roughnessFactor = 0.6f;
    a.baseColor.texture = 0;
    a.baseColor.texCoord = 1;
    a.baseColor.transform.offset = {0.25f, 0.5f};
    a.baseColor.transform.scale = {2.0f, 4.0f};
    a.baseColor.transform.rotation = kPi / 6;
    a.metallicRoughness.texture = 1;
    a.occlusion.texture = 1;
    a.occlusion.scale = 0.8f;
    a.ior = 1.4f;
    scene::Material b;
    b.name = "b";
    b.normal.texture = 2;
    b.normal.scale = 0.7f;
    b.emissive.texture = 3;
    b.emissiveFactor = {1.0f, 0.5f, 0.25f};
    b.emissiveStrength = 4.0f;
    b.specularFactor = 0.9f;
    b.specularColorFactor = {0.1f, 0.2f, 0.3f};
    b.alphaMode = scene::AlphaMode::Mask;
    b.alphaCutoff = 0.3f;
    b.doubleSided = true;
    b.unlit = true;
    m.materials = {a, b};

    scene::Mesh mesh0;
    mesh0.name = "two";
    scene::Primitive p0;
    p0.vertices = {vertex(0, 0, 0, 0, 0), vertex(1, 0, 0, 1, 0), vertex(0, 1, 0, 0, 1)};
    p0.indices = {0, 1, 2};
    p0.material = 0;
    scene::Primitive p1;
    p1.vertices = {vertex(0, 0, 1, 0, 0), vertex(2, 0, 1, 1, 0), vertex(2, 2, 1, 1, 1), vertex(0, 2, 1, 0, 1)};
    p1.indices = {0, 1, 2, 0, 2, 3};
    p1.material = 1;
    mesh0.primitives = {p0, p1};
    scene::Mesh mesh1;
    mesh1.name = "default";
    scene::Primitive p2;
    p2.vertices = {vertex(-1, -1, -1, 0, 0), vertex(1, -1, -1, 1, 0), vertex(0, 1, -1, 0, 1)};
    p2.indices = {2, 1, 0};
    mesh1.primitives = {p2};
    for (auto* p : {&mesh0.primitives[0], &mesh0.primitives[1], &mesh1.primitives[0]})
        for (const auto& v : p->vertices) p->bounds.extend(v.position);
    m.meshes = {mesh0, mesh1};

    scene::Instance i0;
    i0.mesh = 0;
    scene::Instance i1;
    i1.mesh = 0;
    i1.world = glm::scale(glm::translate(glm::mat4(1), glm::vec3(5, 0, 0)), glm::vec3(-1, 2, 1));
    scene::Instance i2;
    i2.mesh = 1;
    i2.world = glm::translate(glm::mat4(1), glm::vec3(0, 0, -3));
    m.instances = {i0, i1, i2};
    return m;
}

std::unique_ptr<GpuScene> create(const scene::Model& m) {
    auto s = GpuScene::create(gpu(), m);
    EXPECT_TRUE(s) << s.error();
    return s ? std::move(*s) : nullptr;
}

TEST(GpuScene, BuffersHoldTheConcatenatedVerticesIndicesAndMaterials) {
    const scene::Model model = makeModel();
    auto s = create(model);
    ASSERT_TRUE(s);

    std::vector<uint8_t> vertices, indices;
    for (const auto& mesh : model.meshes)
        for (const auto& p : mesh.primitives) {
            const auto* v = reinterpret_cast<const uint8_t*>(p.vertices.data());
            vertices.insert(vertices.end(), v, v + p.vertices.size() * sizeof(scene::Vertex));
            const auto* i = reinterpret_cast<const uint8_t*>(p.indices.data());
            indices.insert(indices.end(), i, i + p.indices.size() * 4);
        }
    auto gotV = vk::readbackBuffer(gpu(), s->vertexBuffer());
    auto gotI = vk::readbackBuffer(gpu(), s->indexBuffer());
    ASSERT_GE(gotV.size(), vertices.size());
    ASSERT_GE(gotI.size(), indices.size());
    EXPECT_EQ(std::memcmp(gotV.data(), vertices.data(), vertices.size()), 0);
    EXPECT_EQ(std::memcmp(gotI.data(), indices.data(), indices.size()), 0);

    const VkDeviceSize align = gpu().properties().limits.minUniformBufferOffsetAlignment;
    EXPECT_GE(s->materialStride(), sizeof(Material));
    EXPECT_EQ(s->materialStride() % align, 0u);
    EXPECT_LT(s->materialStride(), sizeof(Material) + align);
    ASSERT_EQ(s->materialCount(), 3u);
    auto gotM = vk::readbackBuffer(gpu(), s->materialBuffer());
    ASSERT_GE(gotM.size(), s->materialStride() * 3);
    for (uint32_t r = 0; r < 3; ++r)
        EXPECT_EQ(std::memcmp(gotM.data() + r * s->materialStride(), &s->materialRecords()[r], sizeof(Material)), 0)
            << "record " << r;

    EXPECT_EQ(s->stats().vertices, 10u);
    EXPECT_EQ(s->stats().triangles, 3u + 3u + 1u);
    EXPECT_EQ(s->stats().materials, 3u);
    EXPECT_EQ(s->stats().draws, 5u);
    EXPECT_EQ(s->stats().textures, 4u);  // a.png twice (sRGB + linear), b.png, c.png
}

TEST(GpuScene, MaterialRecordsFollowSharedMaterialH) {
    auto s = create(makeModel());
    ASSERT_TRUE(s);
    const Material& a = s->materialRecords()[0];
    EXPECT_EQ(a.baseColorFactor, glm::vec4(0.5f, 0.25f, 1.0f, 0.75f));
    EXPECT_EQ(a.params, glm::vec4(0.3f, 0.6f, 1.0f, 0.8f));
    EXPECT_EQ(a.params2.x, 0.5f);
    EXPECT_FLOAT_EQ(a.params2.y, 1.4f);
    // Occlusion reads the metallic-roughness texture the same way (glTF's ORM packing): one fetch for both, so
    // its slot bit is clear and the record says where occlusion is.
    EXPECT_EQ(a.flags, glm::uvec4(kAlphaOpaque, kMaterialOcclusionInMr,
                                  (1u << kMaterialTextureBaseColor) | (1u << kMaterialTextureMetallicRoughness), 0u));
    // KHR_texture_transform, rotation 30 degrees, scale (2, 4), offset (0.25, 0.5), texCoord 1:
    //   u' =  cos30*2 u + sin30*4 v + 0.25 = 1.7320508 u + 2 v + 0.25
    //   v' = -sin30*2 u + cos30*4 v + 0.5  = -1 u + 3.4641016 v + 0.5
    // (uv (1, 0) -> (1.98, -0.5): counter-clockwise in UV space with v down, as the Sample Viewer does.)
    const glm::vec4 r0 = a.uv[2 * kMaterialTextureBaseColor], r1 = a.uv[2 * kMaterialTextureBaseColor + 1];
    EXPECT_NEAR(r0.x, 1.7320508f, 1e-6f);
    EXPECT_NEAR(r0.y, 2.0f, 1e-6f);
    EXPECT_NEAR(r0.z, 0.25f, 1e-7f);
    EXPECT_EQ(r0.w, 1.0f);  // texCoord set
    EXPECT_NEAR(r1.x, -1.0f, 1e-6f);
    EXPECT_NEAR(r1.y, 3.4641016f, 1e-6f);
    EXPECT_NEAR(r1.z, 0.5f, 1e-7f);
    EXPECT_EQ(r1.w, 0.0f);
    // Untextured and untransformed slots: identity, texCoord 0.
    for (uint32_t slot : {kMaterialTextureMetallicRoughness, kMaterialTextureNormal}) {
        EXPECT_EQ(a.uv[2 * slot], glm::vec4(1, 0, 0, 0));
        EXPECT_EQ(a.uv[2 * slot + 1], glm::vec4(0, 1, 0, 0));
    }

    const Material& b = s->materialRecords()[1];
    EXPECT_EQ(b.emissive, glm::vec4(4.0f, 2.0f, 1.0f, 0.0f));  // factor * strength
    EXPECT_EQ(b.specularColor, glm::vec4(0.1f, 0.2f, 0.3f, 0.9f));
    EXPECT_FLOAT_EQ(b.params.z, 0.7f);  // normal scale
    EXPECT_FLOAT_EQ(b.params2.x, 0.3f);
    EXPECT_EQ(b.flags.x, kAlphaMask);
    EXPECT_EQ(b.flags.y, kMaterialUnlit | kMaterialDoubleSided);
    EXPECT_EQ(b.flags.z, (1u << kMaterialTextureNormal) | (1u << kMaterialTextureEmissive));

    // The glTF default material, last.
    ASSERT_EQ(s->defaultMaterial(), 2u);
    const Material& d = s->materialRecords()[2];
    EXPECT_EQ(d.baseColorFactor, glm::vec4(1));
    EXPECT_EQ(d.params, glm::vec4(1, 1, 1, 1));
    EXPECT_EQ(d.emissive, glm::vec4(0));
    EXPECT_EQ(d.flags, glm::uvec4(0));
    EXPECT_FLOAT_EQ(d.params2.y, 1.5f);

    // Read through another uv set, the same texture is a separate occlusion fetch.
    scene::Model apart = makeModel();
    apart.materials[0].occlusion.texCoord = 1;
    auto t = create(std::move(apart));
    ASSERT_TRUE(t);
    EXPECT_EQ(t->materialRecords()[0].flags.y, 0u);
    EXPECT_EQ(t->materialRecords()[0].flags.z, (1u << kMaterialTextureBaseColor) |
                                                   (1u << kMaterialTextureMetallicRoughness) |
                                                   (1u << kMaterialTextureOcclusion));
}

TEST(GpuScene, DrawsPerInstanceAndPrimitive) {
    auto s = create(makeModel());
    ASSERT_TRUE(s);
    const auto& d = s->draws();
    ASSERT_EQ(d.size(), 5u);
    const uint32_t first[5] = {0, 3, 0, 3, 9};
    const int32_t offset[5] = {0, 3, 0, 3, 7};
    const uint32_t count[5] = {3, 6, 3, 6, 3};
    const uint32_t material[5] = {0, 1, 0, 1, 2};
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(d[i].firstIndex, first[i]) << i;
        EXPECT_EQ(d[i].vertexOffset, offset[i]) << i;
        EXPECT_EQ(d[i].indexCount, count[i]) << i;
        EXPECT_EQ(d[i].material, material[i]) << i;
    }
    EXPECT_EQ(d[1].alphaMode, scene::AlphaMode::Mask);
    EXPECT_TRUE(d[1].doubleSided);
    EXPECT_FALSE(d[0].doubleSided);
    EXPECT_FALSE(d[0].mirrored);
    EXPECT_TRUE(d[2].mirrored);
    EXPECT_FALSE(d[4].mirrored);
    // Normal matrix of scale (-1, 2, 1): inverse transpose = diag(-1, 0.5, 1).
    EXPECT_NEAR(d[2].normalMatrix[0][0], -1.0f, 1e-6f);
    EXPECT_NEAR(d[2].normalMatrix[1][1], 0.5f, 1e-6f);
    EXPECT_NEAR(d[2].normalMatrix[2][2], 1.0f, 1e-6f);
    EXPECT_EQ(d[2].normalMatrix[3], glm::vec4(0, 0, 0, 1));
    // Mirrored instance of primitive 1 (x 0..2 -> 5..3, y 0..2 -> 0..4, z 1).
    EXPECT_EQ(d[3].worldBounds.min, glm::vec3(3, 0, 1));
    EXPECT_EQ(d[3].worldBounds.max, glm::vec3(5, 4, 1));
    EXPECT_EQ(s->bounds().min, glm::vec3(-1, -1, -4));
    EXPECT_EQ(s->bounds().max, glm::vec3(5, 4, 1));
}

// Texel of an RGBA8 level as float, decoded from sRGB (colour channels) when asked.
float texel(const std::vector<uint8_t>& px, uint32_t w, uint32_t x, uint32_t y, uint32_t c, bool srgb) {
    const float v = px[(size_t(y) * w + x) * 4 + c] / 255.0f;
    return srgb && c < 3 ? image::srgbToLinear(v) : v;
}

// What a linear-filtered blit from (sw x sh) to (dw x dh) gives at dst texel (x, y): bilinear at the texel
// centre mapped into the source, clamped at the edges. For even sides this is exactly the 2x2 box average.
float blitExpected(const std::vector<uint8_t>& src, uint32_t sw, uint32_t sh, uint32_t dw, uint32_t dh, uint32_t x,
                   uint32_t y, uint32_t c, bool srgb) {
    const float u = (x + 0.5f) * float(sw) / float(dw) - 0.5f, v = (y + 0.5f) * float(sh) / float(dh) - 0.5f;
    const float fu = std::floor(u), fv = std::floor(v);
    const float au = u - fu, av = v - fv;
    auto at = [&](int xi, int yi) {
        xi = std::clamp(xi, 0, int(sw) - 1);
        yi = std::clamp(yi, 0, int(sh) - 1);
        return texel(src, sw, uint32_t(xi), uint32_t(yi), c, srgb);
    };
    const int x0 = int(fu), y0 = int(fv);
    return (1 - av) * ((1 - au) * at(x0, y0) + au * at(x0 + 1, y0)) + av * ((1 - au) * at(x0, y0 + 1) + au * at(x0 + 1, y0 + 1));
}

TEST(GpuScene, MipLevelsAreGeneratedOnTheGpu) {
    const scene::Model model = makeModel();
    auto s = create(model);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->stats().gpuMips);
    struct Case { uint32_t image; bool srgb; };
    int checked = 0;
    for (Case c : {Case{0, true}, Case{0, false}, Case{1, false}, Case{2, true}}) {
        const vk::Image* im = s->textureImage(c.image, c.srgb);
        ASSERT_NE(im, nullptr) << c.image << (c.srgb ? " sRGB" : " linear");
        EXPECT_EQ(im->desc().format, c.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM);
        const auto& src = model.images[c.image];
        ASSERT_EQ(im->desc().mipLevels, vk::fullMipCount(src.width, src.height));
        std::vector<uint8_t> prev = vk::readbackImage(gpu(), *im, 0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        ASSERT_EQ(prev, src.rgba8) << "level 0 is the image as stored";
        for (uint32_t l = 1; l < im->desc().mipLevels; ++l) {
            const auto cur = vk::readbackImage(gpu(), *im, l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
            const uint32_t sw = im->width(l - 1), sh = im->height(l - 1), dw = im->width(l), dh = im->height(l);
            int worst = 0;
            for (uint32_t y = 0; y < dh; ++y)
                for (uint32_t x = 0; x < dw; ++x)
                    for (uint32_t ch = 0; ch < 4; ++ch) {
                        float e = blitExpected(prev, sw, sh, dw, dh, x, y, ch, c.srgb && ch < 3);
                        if (c.srgb && ch < 3) e = image::linearToSrgb(e);
                        const int code = int(std::lround(std::clamp(e, 0.0f, 1.0f) * 255.0f));
                        worst = std::max(worst, std::abs(code - int(cur[(size_t(y) * dw + x) * 4 + ch])));
                    }
            // Rounding of the filtered value (and sRGB encode/decode precision of the implementation).
            EXPECT_LE(worst, 1) << "image " << c.image << (c.srgb ? " sRGB" : " linear") << " level " << l << " ("
                                << sw << "x" << sh << " -> " << dw << "x" << dh << ")";
            prev = cur;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 4 + 4 + 3 + 2);

    // sRGB levels really are filtered in linear light: a 2x2 of black and white is ~188, not 128.
    scene::Model bw;
    scene::TextureImage im;
    im.name = "checker";
    im.width = im.height = 2;
    im.rgba8 = {0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255};
    bw.images = {im};
    bw.samplers = {scene::Sampler{}};
    bw.textures = {{0, 0}};
    scene::Material m;
    m.baseColor.texture = 0;
    bw.materials = {m};
    auto s2 = create(bw);
    ASSERT_TRUE(s2);
    const auto top = vk::readbackImage(gpu(), *s2->textureImage(0, true), 1, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    EXPECT_NEAR(int(top[0]), 188, 1);
    EXPECT_EQ(s2->textureImage(0, false), nullptr);
}

// Batches of one image each (a tiny staging limit): the same texels as one batch, several submits.
TEST(GpuScene, SmallUploadBatchesGiveTheSameTexels) {
    const scene::Model model = makeModel();
    auto one = create(model);
    ASSERT_TRUE(one);
    EXPECT_EQ(one->stats().submits, 1u);
    GpuSceneOptions o;
    o.uploadBatchBytes = 1;
    auto many = GpuScene::create(gpu(), model, o);
    ASSERT_TRUE(many) << many.error();
    EXPECT_EQ((*many)->stats().submits, 4u);  // one per texture (the buffers ride with the first)
    for (uint32_t i = 0; i < 3; ++i)
        for (bool srgb : {false, true}) {
            const vk::Image* a = one->textureImage(i, srgb);
            const vk::Image* b = (*many)->textureImage(i, srgb);
            ASSERT_EQ(a == nullptr, b == nullptr);
            if (!a) continue;
            for (uint32_t l = 0; l < a->desc().mipLevels; ++l)
                EXPECT_EQ(vk::readbackImage(gpu(), *a, l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
                          vk::readbackImage(gpu(), *b, l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL))
                    << "image " << i << " level " << l;
        }
    EXPECT_EQ(vk::readbackBuffer(gpu(), one->materialBuffer()), vk::readbackBuffer(gpu(), (*many)->materialBuffer()));
}

// The fallback for devices without linear blits: CPU box-filtered mips, the same as the GPU's where the source
// sides are even (odd sides: the GPU's bilinear footprint and the CPU's 2x2-plus-remainder box differ).
TEST(GpuScene, CpuMipFallbackMatchesTheGpuOnEvenSides) {
    const scene::Model model = makeModel();
    auto gpuMade = create(model);
    ASSERT_TRUE(gpuMade);
    GpuSceneOptions o;
    o.cpuMips = true;
    auto cpuMade = GpuScene::create(gpu(), model, o);
    ASSERT_TRUE(cpuMade) << cpuMade.error();
    EXPECT_FALSE((*cpuMade)->stats().gpuMips);
    int compared = 0;
    for (uint32_t i = 0; i < 3; ++i)
        for (bool srgb : {false, true}) {
            const vk::Image* a = gpuMade->textureImage(i, srgb);
            const vk::Image* b = (*cpuMade)->textureImage(i, srgb);
            if (!a) continue;
            for (uint32_t l = 1; l < a->desc().mipLevels && a->width(l - 1) % 2 == 0 && a->height(l - 1) % 2 == 0; ++l) {
                const auto x = vk::readbackImage(gpu(), *a, l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
                const auto y = vk::readbackImage(gpu(), *b, l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
                ASSERT_EQ(x.size(), y.size());
                int worst = 0;
                for (size_t k = 0; k < x.size(); ++k) worst = std::max(worst, std::abs(int(x[k]) - int(y[k])));
                // Each level is filtered from the previous one as stored (8 bits), so rounding may drift a little.
                EXPECT_LE(worst, 2) << "image " << i << (srgb ? " sRGB" : " linear") << " level " << l;
                ++compared;
            }
        }
    EXPECT_GE(compared, 4);
}

TEST(GpuScene, SamplersAreDeduplicatedAndSlotsGetTheirViews) {
    auto s = create(makeModel());
    ASSERT_TRUE(s);
    EXPECT_EQ(s->samplerCount(), 2u);  // default (twice in the model, also the neutral slots') + nearest
    const auto a = s->materialTextures(0);
    const auto b = s->materialTextures(1);
    const auto d = s->materialTextures(s->defaultMaterial());
    ASSERT_EQ(a.size(), kMaterialTextureCount);
    EXPECT_EQ(a[kMaterialTextureBaseColor].sampler, a[kMaterialTextureMetallicRoughness].sampler);
    EXPECT_NE(b[kMaterialTextureNormal].sampler, a[kMaterialTextureBaseColor].sampler);
    EXPECT_EQ(a[kMaterialTextureBaseColor].imageView, s->textureImage(0, true)->view());
    EXPECT_EQ(a[kMaterialTextureMetallicRoughness].imageView, s->textureImage(0, false)->view());
    EXPECT_EQ(a[kMaterialTextureOcclusion].imageView, s->textureImage(0, false)->view());
    EXPECT_EQ(b[kMaterialTextureNormal].imageView, s->textureImage(1, false)->view());
    EXPECT_EQ(b[kMaterialTextureEmissive].imageView, s->textureImage(2, true)->view());
    EXPECT_EQ(s->textureImage(1, true), nullptr);
    EXPECT_EQ(s->textureImage(2, false), nullptr);
    // Empty slots: neutral textures.
    EXPECT_EQ(a[kMaterialTextureNormal].imageView, s->neutralImage(true).view());
    EXPECT_EQ(a[kMaterialTextureEmissive].imageView, s->neutralImage(false).view());
    for (const auto& info : d) {
        EXPECT_EQ(info.imageLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        EXPECT_NE(info.sampler, VK_NULL_HANDLE);
    }
    EXPECT_EQ(d[kMaterialTextureNormal].imageView, s->neutralImage(true).view());
    EXPECT_EQ(d[kMaterialTextureBaseColor].imageView, s->neutralImage(false).view());
    const auto white = vk::readbackImage(gpu(), s->neutralImage(false), 0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    const auto flat = vk::readbackImage(gpu(), s->neutralImage(true), 0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    EXPECT_EQ(white, (std::vector<uint8_t>{255, 255, 255, 255}));
    EXPECT_EQ(flat, (std::vector<uint8_t>{128, 128, 255, 255}));
}

TEST(GpuScene, EmptyModelWorks) {
    auto s = create(scene::Model{});
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->draws().empty());
    EXPECT_TRUE(s->bounds().empty());
    EXPECT_GT(s->vertexBuffer().size(), 0u);
    EXPECT_GT(s->indexBuffer().size(), 0u);
    EXPECT_EQ(s->materialCount(), 1u);  // the default material
    EXPECT_EQ(s->materialTextures(0).size(), kMaterialTextureCount);
    EXPECT_EQ(s->stats().textures, 0u);
}

TEST(GpuScene, ImageLargerThanTheDeviceLimitIsAnErrorNamingIt) {
    scene::Model m;
    const uint32_t max = gpu().properties().limits.maxImageDimension2D;
    scene::TextureImage im;
    im.name = "huge.png";
    im.width = max + 1;
    im.height = 1;
    im.rgba8.assign(size_t(im.width) * 4, 0);
    m.images = {im};
    auto s = GpuScene::create(gpu(), m);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().find("huge.png"), std::string::npos) << s.error();
    EXPECT_NE(s.error().find("maxImageDimension2D"), std::string::npos) << s.error();
    EXPECT_EQ(s.error().find('\n'), std::string::npos);
}

// A primitive's levels of detail are uploaded after it, each a range of its own in the draw, with the errors
// in world units (scaled by the instance's largest scale); a level's bad index is an error like the
// primitive's own.
TEST(GpuScene, LevelsOfDetailAreRangesOfTheirDraw) {
    scene::Model m = scene::makeSphere(0.5f, scene::kAutoSegments);
    m.instances[0].world = glm::scale(glm::mat4(1), glm::vec3(1, 3, 2));
    const scene::Primitive& p = m.meshes[0].primitives[0];
    auto s = create(m);
    ASSERT_TRUE(s);
    ASSERT_EQ(s->draws().size(), 1u);
    const DrawItem& d = s->draws()[0];
    EXPECT_EQ(d.indexCount, p.indices.size());
    EXPECT_FLOAT_EQ(d.error, p.error * 3);
    ASSERT_EQ(d.lods.size(), p.lods.size());
    auto gotV = vk::readbackBuffer(gpu(), s->vertexBuffer());
    auto gotI = vk::readbackBuffer(gpu(), s->indexBuffer());
    for (size_t i = 0; i < p.lods.size(); ++i) {
        SCOPED_TRACE(i);
        const scene::PrimitiveLod& l = p.lods[i];
        const DrawLod& r = d.lods[i];
        EXPECT_FLOAT_EQ(r.error, l.error * 3);
        ASSERT_EQ(r.indexCount, l.indices.size());
        ASSERT_LE((r.firstIndex + r.indexCount) * 4, gotI.size());
        ASSERT_LE((size_t(r.vertexOffset) + l.vertices.size()) * sizeof(scene::Vertex), gotV.size());
        EXPECT_EQ(std::memcmp(gotI.data() + r.firstIndex * 4, l.indices.data(), l.indices.size() * 4), 0);
        EXPECT_EQ(std::memcmp(gotV.data() + size_t(r.vertexOffset) * sizeof(scene::Vertex), l.vertices.data(),
                              l.vertices.size() * sizeof(scene::Vertex)),
                  0);
    }
    EXPECT_EQ(s->stats().triangles, p.indices.size() / 3) << "the scene's triangles are its finest levels'";
    m.meshes[0].primitives[0].lods[1].indices[4] = 1u << 20;
    auto bad = GpuScene::create(gpu(), m);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("index 1048576"), std::string::npos) << bad.error();
}

TEST(GpuScene, BadIndicesAreErrors) {
    scene::Model m = makeModel();
    m.meshes[0].primitives[0].indices[1] = 99;
    auto s = GpuScene::create(gpu(), m);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().find("index 99"), std::string::npos) << s.error();
    m = makeModel();
    m.materials[0].baseColor.texture = 17;
    s = GpuScene::create(gpu(), m);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().find("material 'a'"), std::string::npos) << s.error();
}

// Upload time of a DamagedHelmet-like texture set: five 2048^2 images (base colour and emissive sRGB, the others
// linear), with full GPU mip chains, one submit. Occlusion and metallic-roughness are packed into one image, and
// the normal map into its alpha and the base colour's (gpu/texture_packing.h): three images; the same set with
// occlusion through another uv set is uploaded as four, for comparison.
TEST(GpuScene, UploadTimeOf2048TextureSet) {
    scene::Model m;
    m.samplers = {scene::Sampler{}};
    for (uint32_t i = 0; i < 5; ++i) {
        m.images.push_back(makeImage("tex" + std::to_string(i) + ".png", 2048, 2048, i));
        m.textures.push_back({i, 0});
    }
    scene::Material mat;
    mat.baseColor.texture = 0;
    mat.metallicRoughness.texture = 1;
    mat.normal.texture = 2;
    mat.occlusion.texture = 3;
    mat.emissive.texture = 4;
    m.materials = {mat};
    scene::Mesh mesh;
    scene::Primitive p;
    p.vertices.resize(14556);  // DamagedHelmet's vertex and index counts
    p.indices.resize(46356);
    mesh.primitives = {p};
    m.meshes = {mesh};
    m.instances = {scene::Instance{}};
    const auto t0 = std::chrono::steady_clock::now();
    auto s = create(m);
    ASSERT_TRUE(s);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("2048^2 x 5 texture set: upload %.1f ms (staging %.1f, GPU copies %.1f, GPU mips %.1f), create %.1f "
                "ms, %.1f MB of textures on %s\n",
                s->stats().uploadMs, s->stats().stagingMs, s->stats().gpuCopyMs, s->stats().gpuMipMs, ms,
                s->stats().textureBytes / 1e6, gpu().deviceInfo().name.c_str());
    RecordProperty("upload_ms", std::to_string(s->stats().uploadMs));
    EXPECT_EQ(s->stats().textures, 3u) << "occlusion, metallic-roughness and the normal map packed";
    EXPECT_EQ(s->textureImage(4, true)->desc().mipLevels, 12u);
    EXPECT_EQ(s->textureImage(1, false), nullptr) << "the metallic-roughness image alone is not uploaded";
    EXPECT_EQ(s->textureImage(2, false), nullptr) << "the normal map alone is not uploaded";

    m.materials[0].occlusion.texCoord = 1;
    const auto t1 = std::chrono::steady_clock::now();
    auto apart = create(m);
    ASSERT_TRUE(apart);
    std::printf("the same, occlusion not packed: upload %.1f ms, create %.1f ms, %.1f MB\n", apart->stats().uploadMs,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count(),
                apart->stats().textureBytes / 1e6);
    EXPECT_EQ(apart->stats().textures, 4u);
}

}  // namespace
}  // namespace prism::gpu
