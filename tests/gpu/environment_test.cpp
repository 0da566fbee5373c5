// GpuEnvironment from each source: Uniform (exact constant cubes, the real LUT), Hdr (bake, then the cache:
// byte-identical texels, a broken entry re-baked), Ibl (a prism-bake directory, --lut-only refused), missing files.
// Tiny environments (64x32) and a per-test cache directory: never the user's.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>

#include "core/log.h"
#include "gpu/environment.h"
#include "gpu_test.h"
#include "ibl/bake.h"
#include "ibl/manifest.h"
#include "image/image.h"
#include "image/ktx2.h"
#include "image/pack.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace prism::gpu {
namespace {

using test::gpu;

// Collects warnings logged during its lifetime (they still go to stderr).
class WarningCapture {
public:
    WarningCapture() {
        previous_ = log::setSink([this](log::Level level, std::string_view text) {
            std::lock_guard lock(mutex_);
            if (level == log::Level::Warn) warnings_.emplace_back(text);
            std::fprintf(stderr, "%.*s\n", int(text.size()), text.data());
        });
    }
    ~WarningCapture() { log::setSink(previous_); }
    std::vector<std::string> warnings() const {
        std::lock_guard lock(mutex_);
        return warnings_;
    }

private:
    log::Sink previous_;
    mutable std::mutex mutex_;
    std::vector<std::string> warnings_;
};

std::vector<uint16_t> readHalves(const vk::Image& image, uint32_t level) {
    const auto bytes = vk::readbackImage(gpu(), image, level, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    std::vector<uint16_t> out(bytes.size() / 2);
    std::memcpy(out.data(), bytes.data(), bytes.size());
    return out;
}

// Every texel of every level of the environment's three images, as bytes.
std::vector<std::vector<uint8_t>> allTexels(const GpuEnvironment& e) {
    std::vector<std::vector<uint8_t>> out;
    for (uint32_t l = 0; l < e.specular.desc().mipLevels; ++l)
        out.push_back(vk::readbackImage(gpu(), e.specular, l, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL));
    out.push_back(vk::readbackImage(gpu(), e.irradiance, 0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL));
    out.push_back(vk::readbackImage(gpu(), e.brdfLut, 0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL));
    return out;
}

// A small equirect with structure (a sky gradient and a bright patch), written as Radiance .hdr.
fs::path writeTinyHdr(const fs::path& dir, const std::string& name, float bright = 20.0f) {
    image::Image img(64, 32, 3);
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = 0; x < img.width; ++x) {
            const float t = float(y) / float(img.height - 1);
            img.at(x, y, 0) = 0.2f + 0.8f * (1 - t);
            img.at(x, y, 1) = 0.3f + 0.5f * (1 - t);
            img.at(x, y, 2) = 0.5f + 0.5f * t;
            if (x >= 10 && x < 14 && y >= 6 && y < 9)
                for (uint32_t c = 0; c < 3; ++c) img.at(x, y, c) = bright;
        }
    const fs::path path = dir / name;
    const Status s = image::writeHdr(path, img);
    EXPECT_TRUE(s) << s.error();
    return path;
}

EnvironmentOptions cacheIn(const fs::path& dir) {
    EnvironmentOptions o;
    o.cacheDir = dir;
    return o;
}

// Loads `env` twice with the cache in `cache`: baked, then from the cache; check(environment, warnings) each time.
template <class Check>
void bakedThenCached(const scene::Environment& env, const fs::path& cache, Check&& check) {
    for (int pass = 0; pass < 2; ++pass) {
        SCOPED_TRACE(pass ? "from the cache" : "baked");
        WarningCapture capture;
        auto e = loadEnvironment(gpu(), env, cacheIn(cache));
        ASSERT_TRUE(e) << e.error();
        EXPECT_EQ(e->fromCache, pass == 1);
        check(*e, capture.warnings());
    }
}

TEST(Environment, UniformIsExactEverywhere) {
    const fs::path dir = test::scratchDir("env-uniform");
    scene::Environment env;
    env.source = scene::EnvironmentSource::Uniform;
    env.uniform = {0.25f, 0.5f, 2.0f};
    auto e = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(e) << e.error();
    const uint16_t want[4] = {image::floatToHalf(0.25f), image::floatToHalf(0.5f), image::floatToHalf(2.0f),
                              image::floatToHalf(1.0f)};
    ASSERT_GE(e->specular.desc().mipLevels, 2u);
    EXPECT_EQ(e->roughness.size(), e->specular.desc().mipLevels);
    EXPECT_EQ(e->roughness.front(), 0.0f);
    EXPECT_EQ(e->roughness.back(), 1.0f);
    EXPECT_TRUE(e->specular.desc().cube);
    EXPECT_EQ(e->specular.desc().format, VK_FORMAT_R16G16B16A16_SFLOAT);
    for (uint32_t l = 0; l < e->specular.desc().mipLevels; ++l) {
        const auto h = readHalves(e->specular, l);
        ASSERT_EQ(h.size(), size_t(6) * e->specular.width(l) * e->specular.height(l) * 4);
        size_t bad = 0;
        for (size_t i = 0; i < h.size(); ++i) bad += h[i] != want[i % 4];
        EXPECT_EQ(bad, 0u) << "specular mip " << l;
    }
    const auto irr = readHalves(e->irradiance, 0);
    size_t bad = 0;
    for (size_t i = 0; i < irr.size(); ++i) bad += irr[i] != want[i % 4];
    EXPECT_EQ(bad, 0u) << "irradiance";
    for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(e->sh9[0][size_t(c)], env.uniform[c] / 0.282095f);
        for (int i = 1; i < 9; ++i) EXPECT_EQ(e->sh9[size_t(i)][size_t(c)], 0.0f);
    }
    // The real BRDF LUT: 128^2 RG16F; at n.v ~ 1 and roughness ~ 0, A ~ 1 and B ~ 0; A + B <= 1 everywhere.
    ASSERT_EQ(e->brdfLut.desc().format, VK_FORMAT_R16G16_SFLOAT);
    const uint32_t n = e->brdfLut.width();
    EXPECT_EQ(n, 128u);
    const auto lut = readHalves(e->brdfLut, 0);
    EXPECT_NEAR(image::halfToFloat(lut[2 * (n - 1)]), 1.0f, 0.02f);
    EXPECT_NEAR(image::halfToFloat(lut[2 * (n - 1) + 1]), 0.0f, 0.02f);
    for (size_t i = 0; i < lut.size(); i += 2)
        ASSERT_LE(image::halfToFloat(lut[i]) + image::halfToFloat(lut[i + 1]), 1.001f) << "texel " << i / 2;
    EXPECT_FALSE(e->fromCache);

    // The LUT is cached: the second uniform environment bakes nothing.
    env.uniform = glm::vec3(1);
    auto again = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(again) << again.error();
    EXPECT_TRUE(again->fromCache);
    EXPECT_EQ(again->bakeMs, 0.0);
    EXPECT_EQ(readHalves(again->brdfLut, 0), lut);
    std::printf("uniform: first %.1f ms (LUT bake %.1f ms), cached %.1f ms\n", e->loadMs, e->bakeMs, again->loadMs);
}

TEST(Environment, HdrIsBakedThenLoadedFromTheCache) {
    const fs::path dir = test::scratchDir("env-hdr");
    scene::Environment env;
    env.source = scene::EnvironmentSource::Hdr;
    env.file = writeTinyHdr(dir, "tiny.hdr");
    env.rotationDegrees = 90;  // not baked in: must not change the cache key
    auto first = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(first) << first.error();
    EXPECT_FALSE(first->fromCache);
    EXPECT_GT(first->bakeMs, 0.0);
    ASSERT_FALSE(first->cacheEntry.empty());
    EXPECT_TRUE(fs::exists(first->cacheEntry / ibl::kManifestFile));
    EXPECT_NE(first->description.find("tiny.hdr"), std::string::npos) << first->description;
    EXPECT_EQ(first->specular.width(), ibl::defaultSpecularSize(64));
    EXPECT_EQ(first->roughness.size(), first->specular.desc().mipLevels);

    env.rotationDegrees = 0;
    env.intensity = 3;
    auto second = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(second) << second.error();
    EXPECT_TRUE(second->fromCache);
    EXPECT_EQ(second->bakeMs, 0.0);
    EXPECT_EQ(second->cacheEntry, first->cacheEntry);
    EXPECT_EQ(second->roughness, first->roughness);
    EXPECT_EQ(second->sh9, first->sh9);
    EXPECT_EQ(allTexels(*second), allTexels(*first)) << "the cached texels differ from the baked ones";
    std::printf("tiny.hdr: bake + write %.1f ms (bake %.1f ms), cached load %.1f ms\n", first->loadMs, first->bakeMs,
                second->loadMs);

    // Another file's content: another entry.
    env.file = writeTinyHdr(dir, "other.hdr", 40.0f);
    auto other = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(other) << other.error();
    EXPECT_FALSE(other->fromCache);
    EXPECT_NE(other->cacheEntry, first->cacheEntry);
}

// One texel of 1e12 in a sky of 0.2-1: dividing the cubes by the power of two that fits 1e12 into a half float
// (2^25) had turned the whole sky into zeros. The scale stops where the sky's median texel stays a normal half;
// the hot texels saturate, and a warning says so, from a fresh bake and from the cache alike.
TEST(Environment, OneHotTexelDoesNotDivideTheSkyToZero) {
    const fs::path dir = test::scratchDir("env-hot");
    scene::Environment env;
    env.source = scene::EnvironmentSource::Hdr;
    env.file = writeTinyHdr(dir, "hot.hdr", 1e12f);
    bakedThenCached(env, dir / "cache", [](const GpuEnvironment& e, const std::vector<std::string>& warnings) {
        // The sky's median is ~0.5: the largest scale that keeps it normal is 2^12 or 2^13.
        EXPECT_GE(e.radianceScale, 1024.0f);
        EXPECT_LE(e.radianceScale, 0.5f / image::kHalfMinNormal);
        const auto h = readHalves(e.specular, 0);
        size_t black = 0, texels = h.size() / 4;
        for (size_t i = 0; i < h.size(); i += 4) black += h[i] == 0 && h[i + 1] == 0 && h[i + 2] == 0;
        EXPECT_LT(black, texels / 100) << black << " of " << texels << " texels are black";
        bool said = false;
        for (const std::string& w : warnings) said |= w.find("hot.hdr") != std::string::npos &&
                                                     w.find("saturate") != std::string::npos;
        EXPECT_TRUE(said) << "no warning about the saturated texels";
    });
}

// The source's bad pixels (NaN, Inf, negative: clamped) are said on a cache hit as on the bake that made the
// entry (the manifest keeps their count; a hit had said nothing of them).
TEST(Environment, BadPixelsAreSaidOnACacheHitToo) {
    const fs::path dir = test::scratchDir("env-bad");
    image::Image img(64, 32, 3, 0.5f);
    for (uint32_t x = 0; x < 7; ++x) img.at(x, 3, 0) = std::nanf("");
    img.at(9, 9, 1) = -1.0f;
    scene::Environment env;
    env.source = scene::EnvironmentSource::Hdr;
    env.file = dir / "bad.exr";
    ASSERT_TRUE(image::writeExr(env.file, img));
    bakedThenCached(env, dir / "cache", [](const GpuEnvironment&, const std::vector<std::string>& warnings) {
        size_t said = 0;
        for (const std::string& w : warnings) said += w.find("bad.exr: 8 bad pixels") != std::string::npos;
        EXPECT_EQ(said, 1u) << "the bad pixels are not said once";
    });
}

TEST(Environment, BrokenCacheEntryIsAWarningAndARebake) {
    const fs::path dir = test::scratchDir("env-corrupt");
    scene::Environment env;
    env.source = scene::EnvironmentSource::Hdr;
    env.file = writeTinyHdr(dir, "tiny.hdr");
    auto first = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(first) << first.error();
    ASSERT_FALSE(first->fromCache);
    const auto texels = allTexels(*first);

    const fs::path entry = first->cacheEntry;
    const auto truncate = [&](const char* file) {  // an interrupted copy, a full disk
        return [&entry, file] { fs::resize_file(entry / file, fs::file_size(entry / file) / 2); };
    };
    const std::pair<const char*, std::function<void()>> damages[] = {
        {"specular.ktx2 truncated", truncate(ibl::kSpecularFile)},
        {"ibl.json truncated", truncate(ibl::kManifestFile)},
        // A NaN half in level 0's first texel: read as it was, it had shaded as a 65504 blotch.
        {"a NaN texel",
         [&entry] {
             auto t = image::readKtx2(entry / ibl::kSpecularFile);
             ASSERT_TRUE(t) << t.error();
             const uint16_t nan = 0x7e00;
             std::memcpy(t->levels[0].data(), &nan, 2);
             ASSERT_TRUE(image::writeKtx2(entry / ibl::kSpecularFile, *t));
         }},
        // Without its manifest, or a file in its place: it had never been replaced (prism-bake's writer refused
        // "a directory that is not a bake"), so every load baked again and warned.
        {"ibl.json gone", [&entry] { fs::remove(entry / ibl::kManifestFile); }},
        {"a file in its place",
         [&entry] {
             fs::remove_all(entry);
             std::ofstream(entry) << "x";
         }},
    };
    for (const auto& [file, damage] : damages) {
        damage();
        WarningCapture capture;
        auto again = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
        ASSERT_TRUE(again) << again.error();
        EXPECT_FALSE(again->fromCache) << file;
        const auto warnings = capture.warnings();
        ASSERT_EQ(warnings.size(), 1u) << file;
        EXPECT_NE(warnings[0].find("tiny.hdr"), std::string::npos) << warnings[0];
        EXPECT_NE(warnings[0].find("broken IBL cache entry"), std::string::npos) << warnings[0];
        EXPECT_NE(warnings[0].find("baking again"), std::string::npos) << warnings[0];
        EXPECT_EQ(allTexels(*again), texels);
        // Re-baked and rewritten: the next load is from the cache again.
        auto third = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
        ASSERT_TRUE(third) << third.error();
        EXPECT_TRUE(third->fromCache) << file;
    }
}

TEST(Environment, NoCacheBakesEveryTimeAndWritesNothing) {
    const fs::path dir = test::scratchDir("env-nocache");
    scene::Environment env;
    env.source = scene::EnvironmentSource::Hdr;
    env.file = writeTinyHdr(dir, "tiny.hdr");
    EnvironmentOptions o = cacheIn(dir / "cache");
    o.useCache = false;
    auto e = loadEnvironment(gpu(), env, o);
    ASSERT_TRUE(e) << e.error();
    EXPECT_FALSE(e->fromCache);
    EXPECT_TRUE(e->cacheEntry.empty());
    EXPECT_FALSE(fs::exists(dir / "cache"));
}

TEST(Environment, IblDirectoryFromPrismBake) {
    const fs::path dir = test::scratchDir("env-ibl");
    const fs::path hdr = writeTinyHdr(dir, "tiny.hdr");
    auto img = image::readImage(hdr);
    ASSERT_TRUE(img) << img.error();
    auto baked = ibl::bake(gpu(), img->image, {});
    ASSERT_TRUE(baked) << baked.error();
    ibl::BakeOutputInfo info;
    info.sourceFile = "tiny.hdr";
    info.sourceHash = "0";
    info.sourceWidth = 64;
    info.sourceHeight = 32;
    info.sourceKind = "equirect";
    info.specularSize = baked->specular.size;
    info.irradianceSize = baked->irradiance.size;
    info.lutSize = baked->lutSize;
    info.lutSamples = 1024;
    auto written = ibl::writeBakeOutput(dir / "bake", *baked, info);
    ASSERT_TRUE(written) << written.error();

    scene::Environment env;
    env.source = scene::EnvironmentSource::Ibl;
    for (const fs::path& given : {dir / "bake", dir / "bake" / "ibl.json"}) {
        env.file = given;
        auto e = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
        ASSERT_TRUE(e) << e.error();
        EXPECT_EQ(e->roughness, baked->roughness);
        EXPECT_EQ(e->sh9, baked->sh9);
        ASSERT_EQ(e->specular.desc().mipLevels, baked->specular.levels.size());
        for (uint32_t l = 0; l < e->specular.desc().mipLevels; ++l) {
            const auto h = readHalves(e->specular, l);
            ASSERT_EQ(h.size(), baked->specular.levels[l].size());
            size_t bad = 0;
            for (size_t i = 0; i < h.size(); ++i) bad += h[i] != image::floatToHalf(baked->specular.levels[l][i]);
            EXPECT_EQ(bad, 0u) << "specular mip " << l;
        }
        const auto lut = readHalves(e->brdfLut, 0);
        ASSERT_EQ(lut.size(), baked->lut.size());
        size_t bad = 0;
        for (size_t i = 0; i < lut.size(); ++i) bad += lut[i] != image::floatToHalf(baked->lut[i]);
        EXPECT_EQ(bad, 0u) << "LUT";
    }
    EXPECT_FALSE(fs::exists(dir / "cache"));  // an Ibl source needs no cache

    // A NaN or Inf texel in a user's bake is an error naming the file, level and face (it had shaded as a 65504
    // blotch); a copy, so the bake above stays whole.
    fs::copy(dir / "bake", dir / "damaged");
    auto t = image::readKtx2(dir / "damaged" / ibl::kSpecularFile);
    ASSERT_TRUE(t) << t.error();
    const uint16_t inf = 0x7c00;
    std::memcpy(t->levels[0].data() + 3 * t->imageBytes(0) + 8, &inf, 2);  // face 3, the second texel's red
    ASSERT_TRUE(image::writeKtx2(dir / "damaged" / ibl::kSpecularFile, *t));
    env.file = dir / "damaged";
    auto damaged = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_FALSE(damaged);
    EXPECT_EQ(damaged.error(), (dir / "damaged" / ibl::kSpecularFile).string() +
                                   ": its bytes do not match the hash in the manifest (a damaged file)");
    // A manifest that records no hashes (an older bake's): the texels' own check names the level and face.
    nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "damaged" / ibl::kManifestFile));
    for (const char* product : {"specular", "irradiance", "brdfLut"}) m[product].erase("hash");
    std::ofstream(dir / "damaged" / ibl::kManifestFile) << m.dump(2);
    damaged = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_FALSE(damaged);
    EXPECT_EQ(damaged.error(), (dir / "damaged" / ibl::kSpecularFile).string() +
                                   ": level 0 face 3 holds 1 NaN or Inf samples (a damaged file)");

    // A --lut-only bake has no cubes.
    ibl::BakeSettings lutOnly;
    lutOnly.lutOnly = true;
    auto lut = ibl::bake(gpu(), {}, lutOnly);
    ASSERT_TRUE(lut) << lut.error();
    ibl::BakeOutputInfo lutInfo;
    lutInfo.lutOnly = true;
    lutInfo.lutSize = lut->lutSize;
    lutInfo.lutSamples = 1024;
    ASSERT_TRUE(ibl::writeBakeOutput(dir / "lut", *lut, lutInfo));
    env.file = dir / "lut";
    auto e = loadEnvironment(gpu(), env);
    ASSERT_FALSE(e);
    EXPECT_NE(e.error().find("has no specular/irradiance (a --lut-only bake)"), std::string::npos) << e.error();
    EXPECT_NE(e.error().find((dir / "lut").string()), std::string::npos) << e.error();
}

TEST(Environment, MissingFilesAreOneLineErrorsNamingThem) {
    const fs::path dir = test::scratchDir("env-missing");
    scene::Environment env;
    for (auto source : {scene::EnvironmentSource::Hdr, scene::EnvironmentSource::Ibl}) {
        env.source = source;
        env.file = dir / "nothing-here.hdr";
        auto e = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
        ASSERT_FALSE(e);
        EXPECT_NE(e.error().find("nothing-here.hdr"), std::string::npos) << e.error();
        EXPECT_EQ(e.error().find('\n'), std::string::npos) << e.error();
    }
    // Not an image at all.
    const fs::path junk = dir / "junk.hdr";
    std::ofstream(junk) << "not an image";
    env.source = scene::EnvironmentSource::Hdr;
    env.file = junk;
    auto e = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_FALSE(e);
    EXPECT_NE(e.error().find("junk.hdr"), std::string::npos) << e.error();
}

TEST(Environment, ProceduralIsBakedAndCached) {
    const fs::path dir = test::scratchDir("env-procedural");
    scene::Environment env;  // Procedural is the default
    auto first = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(first) << first.error();
    auto second = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(second) << second.error();
    EXPECT_TRUE(second->fromCache);
    EXPECT_EQ(second->sh9, first->sh9);
    EXPECT_GT(first->sh9[0][0], 0.0f);
    std::printf("procedural: bake %.1f ms, cached load %.1f ms (%u^2 specular, %u mips)\n", first->bakeMs,
                second->loadMs, second->specular.width(), second->specular.desc().mipLevels);
}

// Opt-in figure (PRISM_GPU_BENCH=1): a real 1k environment baked at the default settings, then loaded from the
// cache, which is what every render after the first does.
TEST(Environment, CachedLoadOfARealEnvironment) {
    const fs::path studio = "/usr/share/blender/datafiles/studiolights/world/studio.exr";
    if (!std::getenv("PRISM_GPU_BENCH") || !fs::exists(studio)) GTEST_SKIP() << "set PRISM_GPU_BENCH=1 (needs " << studio << ")";
    const fs::path dir = test::scratchDir("env-bench");
    scene::Environment env;
    env.source = scene::EnvironmentSource::Hdr;
    env.file = studio;
    auto first = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
    ASSERT_TRUE(first) << first.error();
    for (int i = 0; i < 3; ++i) {
        auto again = loadEnvironment(gpu(), env, cacheIn(dir / "cache"));
        ASSERT_TRUE(again) << again.error();
        EXPECT_TRUE(again->fromCache);
        std::printf("%s: bake %.0f ms; cached load %.1f ms (%u^2 specular, %u mips)\n", studio.c_str(),
                    first->bakeMs, again->loadMs, again->specular.width(), again->specular.desc().mipLevels);
    }
}

}  // namespace
}  // namespace prism::gpu
