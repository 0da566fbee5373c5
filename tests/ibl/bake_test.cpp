// The IBL bake on the device against the CPU reference integrators (tests/reference): white furnace, the BRDF
// LUT, specular/irradiance/SH accuracy on real environments, seams and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "env_cases.h"
#include "cube_lookup.h"
#include "gpu_test.h"
#include "ibl/bake.h"
#include "reference/reference.h"

namespace prism::ibl {
namespace {

using test::gpu;

image::Image constantEnv(uint32_t w, uint32_t h, float value) { return image::Image(w, h, 3, value); }

TEST(BakeFurnace, ConstantEnvironmentGivesItsRadianceEverywhere) {
    const float L = 2.5f;
    BakeSettings s;
    s.specularSize = 64;
    auto r = bake(gpu(), constantEnv(256, 128, L), s);
    ASSERT_TRUE(r) << r.error();
    ASSERT_EQ(r->specular.levels.size(), specularMipCount(64));
    double worst = 0;
    for (auto& level : r->specular.levels)
        for (size_t i = 0; i < level.size(); i += 4)
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(level[i + size_t(c)] / L - 1.0));
    EXPECT_LT(worst, 1e-3) << "specular";
    worst = 0;
    for (size_t i = 0; i < r->irradiance.levels[0].size(); i += 4)
        worst = std::max(worst, std::abs(r->irradiance.levels[0][i] / L - 1.0));
    EXPECT_LT(worst, 1e-3) << "irradiance";
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(r->sh9[0][size_t(c)], L / 0.282095, 1e-3 * L / 0.282095);
        for (int i = 1; i < 9; ++i) EXPECT_NEAR(r->sh9[size_t(i)][size_t(c)], 0.0, 1e-3 * L) << "coefficient " << i;
    }
}

TEST(BakeLut, MatchesTheCpuReferenceAtEveryTexel) {
    BakeSettings s;
    s.lutOnly = true;
    auto r = bake(gpu(), {}, s);
    ASSERT_TRUE(r) << r.error();
    const int n = int(r->lutSize);
    // The reference: 16384 visible-normal samples per texel in double precision (~1e-4, cross-checked against
    // a deterministic quadrature in the reference's own tests).
    const auto expected = reference::referenceBrdfLutVisibleTable(n, 16384);
    double worstA = 0, worstB = 0;
    int worstAt = 0;
    for (int i = 0; i < n * n; ++i) {
        const double ea = std::abs(r->lut[2 * size_t(i)] - expected[size_t(i)].x);
        if (ea > worstA) worstA = ea, worstAt = i;
        worstB = std::max(worstB, std::abs(r->lut[2 * size_t(i) + 1] - expected[size_t(i)].y));
    }
    std::printf("LUT max |error|: A %.5f (at n.v %.4f, roughness %.4f), B %.5f\n", worstA, (worstAt % n + 0.5) / n,
                (worstAt / n + 0.5) / n, worstB);
    RecordProperty("max_error_A", std::to_string(worstA));
    RecordProperty("max_error_B", std::to_string(worstB));
    EXPECT_LE(worstA, 0.002);
    EXPECT_LE(worstB, 0.002);
}

// More samples than one uniform-buffer table holds are dispatched a table at a time, each adding its share.
// 2600 = two full tables and a partial one; the sum must be the whole Hammersley set's estimate. On this 32x32
// LUT that measured 5.5e-4 from the reference against 8.3e-4 for the default 1024 samples (one table), and a
// lost or doubled table would be off by far more.
TEST(BakeLut, SeveralSampleTablesAddUpToTheWholeSet) {
    BakeSettings s;
    s.lutOnly = true;
    s.lutSize = 32;
    s.lutSamples = 2600;
    auto r = bake(gpu(), {}, s);
    ASSERT_TRUE(r) << r.error();
    const auto expected = reference::referenceBrdfLutVisibleTable(32, 65536);
    double worst = 0;
    for (size_t i = 0; i < expected.size(); ++i)
        worst = std::max({worst, std::abs(r->lut[2 * i] - expected[i].x), std::abs(r->lut[2 * i + 1] - expected[i].y)});
    std::printf("LUT with 2600 samples (3 tables): max |error| %.5f\n", worst);
    EXPECT_LE(worst, 0.0008);
}

}  // namespace
}  // namespace prism::ibl

namespace prism::ibl {
namespace {

struct EnvCase {
    const char* file;
};

// Luminance relative RMS error against ground truth at the texel centres nearest to 256 random directions
// (the bake's job is the value at each texel; interpolating between texels is the sampler's, at render time).
struct TexelSet {
    std::vector<glm::dvec3> dirs;  // texel centre directions
    std::vector<double> baked;     // baked luminance there
};

TexelSet texelsNear(const std::vector<float>& level, uint32_t size, const std::vector<glm::dvec3>& dirs) {
    TexelSet t;
    for (auto& d : dirs) {
        const auto c = reference::dirToCube(d);
        const int i = std::min(int(c.s * size), int(size) - 1), j = std::min(int(c.t * size), int(size) - 1);
        t.dirs.push_back(reference::cubeTexelDir(c.face, i, j, int(size)));
        t.baked.push_back(reference::luminance(test::cubeTexel(level, size, c.face, i, j)));
    }
    return t;
}

std::vector<double> luminances(const std::vector<glm::dvec3>& rgb) {
    std::vector<double> out;
    for (auto& c : rgb) out.push_back(reference::luminance(c));
    return out;
}

// One case per environment (CTest runs them in parallel): every specular mip against the LD ground truth,
// the irradiance cube against brute-force E/pi, SH9 against the reference's own projection.
class BakeAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(BakeAccuracy, SpecularIrradianceAndShMatchTheReference) {
    const std::string path = GetParam();
    const std::string name = std::filesystem::path(path).filename().string();
    {
        auto loaded = image::readImage(path);
        ASSERT_TRUE(loaded) << loaded.error();
        const image::Image& env = loaded->image;
        auto r = bake(gpu(), env, BakeSettings{});
        ASSERT_TRUE(r) << r.error();
        const auto ref = test::toReference(env);
        const auto dirs = reference::randomUnitDirections(256, 7);
        for (uint32_t m = 0; m < r->specular.levels.size(); ++m) {
            const TexelSet t = texelsNear(r->specular.levels[m], r->specular.levelSize(m), dirs);
            std::vector<glm::dvec3> expected;
            if (m == 0)
                for (auto& d : t.dirs) expected.push_back(reference::sampleEquirectBilinear(ref, d));
            else
                expected = reference::referenceLDBatch(ref, t.dirs, r->roughness[m]);
            const double err = reference::relativeRmsError(t.baked, luminances(expected));
            std::printf("%s mip %u r=%.2f (%s): rel RMS %.4f\n", name.c_str(), m, r->roughness[m], methodName(r->methods[m]), err);
            EXPECT_LE(err, m == 0 ? 0.03 : 0.01) << "mip " << m;
        }
        const TexelSet t = texelsNear(r->irradiance.levels[0], r->irradiance.size, dirs);
        const auto irr = luminances(reference::referenceIrradianceBatch(ref, t.dirs));
        reference::SH9 c;
        for (int i = 0; i < 9; ++i) c[size_t(i)] = {r->sh9[size_t(i)][0], r->sh9[size_t(i)][1], r->sh9[size_t(i)][2]};
        const reference::SH9 cref = reference::referenceSH9(ref);
        std::vector<double> sh, shRef;
        for (auto& d : t.dirs) {
            sh.push_back(reference::luminance(reference::evalSH9(c, d)));
            shRef.push_back(reference::luminance(reference::evalSH9(cref, d)));
        }
        const double irrErr = reference::relativeRmsError(t.baked, irr);
        const double shErr = reference::relativeRmsError(sh, irr), shBandLimit = reference::relativeRmsError(shRef, irr);
        std::printf("%s irradiance rel RMS %.4f; SH9 %.4f (the reference's own SH9: %.4f)\n", name.c_str(), irrErr, shErr,
                    shBandLimit);
        EXPECT_LE(irrErr, 0.005);
        // SH9 cannot be closer than the band limit allows; the baked coefficients must match the reference's.
        EXPECT_LE(shErr, std::max(0.05, shBandLimit * 1.02));
        EXPECT_LE(reference::relativeRmsError(sh, shRef), 0.005);
    }
}

std::vector<std::string> environments() {
    std::vector<std::string> out;
    for (const char* name : {"studio.exr", "sunset.exr", "forest.exr", "city.exr"})
        out.push_back(std::string(test::kBlenderWorlds) + name);
#ifdef PRISM_SHARED_DIR
    for (const char* name : {"studio_small_09_1k.hdr", "venice_sunset_1k.hdr", "spiaggia_di_mondello_1k.hdr"})
        out.push_back(std::string(PRISM_SHARED_DIR) + "/assets/env/" + name);
#endif
    return out;
}

INSTANTIATE_TEST_SUITE_P(Environments, BakeAccuracy, ::testing::ValuesIn(environments()), test::envCaseName);

// Seams: the jump between the two texels that face each other across a cube edge, against the jump between
// neighbouring texels one step inside the faces, on the same mip. Mean absolute luminance differences over every
// edge texel; a seam (wrong face orientation, clamped filtering at edges) makes the first several times larger.
double meanJump(const std::vector<float>& level, uint32_t n, bool acrossEdge) {
    double sum = 0;
    int count = 0;
    for (int face = 0; face < 6; ++face)
        for (int k = 0; k < int(n); ++k)
            for (int side = 0; side < 4; ++side) {
                int i = side == 0 ? 0 : side == 1 ? int(n) - 1 : k;
                int j = side == 2 ? 0 : side == 3 ? int(n) - 1 : k;
                const int di = side == 0 ? -1 : side == 1 ? 1 : 0, dj = side == 2 ? -1 : side == 3 ? 1 : 0;
                if (!acrossEdge) {  // step one texel inward, then compare with the next one inward
                    i -= di, j -= dj;
                }
                const glm::dvec3 here = test::cubeTexel(level, n, face, i, j);
                glm::dvec3 there;
                if (acrossEdge) {
                    // One texel beyond the edge on the face's extended plane lies on the neighbouring face.
                    const auto c = reference::dirToCube(reference::cubeFaceDir(face, (i + 0.5 + di) / n, (j + 0.5 + dj) / n));
                    there = test::cubeTexel(level, n, c.face, std::min(int(c.s * n), int(n) - 1),
                                            std::min(int(c.t * n), int(n) - 1));
                } else {
                    there = test::cubeTexel(level, n, face, i - di, j - dj);
                }
                sum += std::abs(reference::luminance(here) - reference::luminance(there));
                ++count;
            }
    return sum / count;
}

TEST(BakeSeams, FaceEdgesAreNoRougherThanFaceInteriors) {
    auto loaded = image::readImage("/usr/share/blender/datafiles/studiolights/world/courtyard.exr");
    ASSERT_TRUE(loaded) << loaded.error();
    auto r = bake(gpu(), loaded->image, BakeSettings{});
    ASSERT_TRUE(r) << r.error();
    auto check = [](const std::vector<float>& level, uint32_t n, const std::string& what) {
        const double edge = meanJump(level, n, true), inside = meanJump(level, n, false);
        std::printf("%s: mean jump across edges %.5f, inside faces %.5f\n", what.c_str(), edge, inside);
        EXPECT_LE(edge, 1.5 * inside + 1e-6) << what;
    };
    for (uint32_t m = 0; m < r->specular.levels.size(); ++m)
        check(r->specular.levels[m], r->specular.levelSize(m), "specular mip " + std::to_string(m));
    check(r->irradiance.levels[0], r->irradiance.size, "irradiance");
    // The metric can fail: mirror face +Y of mip 2 (a wrong face orientation) and its edges stand out.
    std::vector<float> broken = r->specular.levels[2];
    const uint32_t n = r->specular.levelSize(2);
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n / 2; ++i)
            for (uint32_t c = 0; c < 4; ++c)
                std::swap(broken[((2 * n + j) * n + i) * 4 + c], broken[((2 * n + j) * n + (n - 1 - i)) * 4 + c]);
    EXPECT_GT(meanJump(broken, n, true), 1.5 * meanJump(broken, n, false));
}

TEST(BakeDeterminism, SameInputGivesIdenticalResults) {
    auto loaded = image::readImage("/usr/share/blender/datafiles/studiolights/world/night.exr");
    ASSERT_TRUE(loaded) << loaded.error();
    BakeSettings s;
    s.specularSize = 64;
    auto a = bake(gpu(), loaded->image, s), b = bake(gpu(), loaded->image, s);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->specular.levels.size(), b->specular.levels.size());
    for (size_t m = 0; m < a->specular.levels.size(); ++m) EXPECT_EQ(a->specular.levels[m], b->specular.levels[m]);
    EXPECT_EQ(a->irradiance.levels[0], b->irradiance.levels[0]);
    EXPECT_EQ(a->lut, b->lut);
    EXPECT_EQ(a->sh9, b->sh9);
}

}  // namespace
}  // namespace prism::ibl

namespace prism::ibl {
namespace {

// A sun of 1e5 (above the half-float range) on a dim sky: every output finite, no fireflies (no texel of any
// rough mip brighter than the sun's share can make it), the sun's energy kept in the irradiance.
TEST(BakeExtremes, SunOfOneHundredThousandStaysFiniteAndKeepsItsEnergy) {
    image::Image env(256, 128, 3, 0.5f);
    for (uint32_t y = 30; y < 32; ++y)
        for (uint32_t x = 100; x < 102; ++x)
            for (uint32_t c = 0; c < 3; ++c) env.at(x, y, c) = 1e5f;
    BakeSettings s;
    s.specularSize = 64;
    auto r = bake(gpu(), env, s);
    ASSERT_TRUE(r) << r.error();
    for (size_t m = 0; m < r->specular.levels.size(); ++m) {
        float peak = 0;
        for (float v : r->specular.levels[m]) {
            ASSERT_TRUE(std::isfinite(v)) << "mip " << m;
            ASSERT_GE(v, 0.0f) << "mip " << m;
            peak = std::max(peak, v);
        }
        if (m > 0) {
            EXPECT_LT(peak, 1e5f) << "mip " << m << ": a filtered mip cannot exceed the sun itself";
        }
    }
    for (float v : r->irradiance.levels[0]) ASSERT_TRUE(std::isfinite(v));
    // Irradiance straight at the sun against the reference (the sun dominates it: energy is not lost).
    const auto ref = test::toReference(env);
    const glm::dvec3 sunDir = reference::equirectTexelDir(101, 31, 256, 128);
    const auto c = reference::dirToCube(sunDir);
    const uint32_t n = r->irradiance.size;
    const int i = std::min(int(c.s * n), int(n) - 1), j = std::min(int(c.t * n), int(n) - 1);
    const glm::dvec3 baked = test::cubeTexel(r->irradiance.levels[0], n, c.face, i, j);
    const glm::dvec3 expected = reference::referenceIrradiance(ref, reference::cubeTexelDir(c.face, i, j, int(n)));
    EXPECT_NEAR(baked.x / expected.x, 1.0, 0.005);
}

// Specular mip 0 at a --size below the map's own (a cube texel spanning 4 source texels): a sun of one texel keeps
// its energy, wherever it falls between the texel centres. One lookup at each centre had given 6x its energy
// or none (the black-box bake of a 512x256 map at --size 32), with mip 1 and the irradiance right.
TEST(BakeExtremes, MirrorMipKeepsASmallSunsEnergyAtASmallSize) {
    for (uint32_t x : {300u, 301u, 302u, 303u}) {
        SCOPED_TRACE(x);
        image::Image env(512, 256, 3, 0.5f);
        const uint32_t y = 60;
        for (uint32_t c = 0; c < 3; ++c) env.at(x, y, c) = 1e6f;
        BakeSettings s;
        s.specularSize = 32;
        auto r = bake(gpu(), env, s);
        ASSERT_TRUE(r) << r.error();
        const double sun = (1e6 - 0.5) * reference::equirectTexelSolidAngle(int(y), 512, 256);
        const uint32_t n = r->specular.size;
        double baked = 0;
        for (uint32_t f = 0; f < 6; ++f)
            for (uint32_t j = 0; j < n; ++j)
                for (uint32_t i = 0; i < n; ++i)
                    baked += (test::cubeTexel(r->specular.levels[0], n, f, int(i), int(j)).x - 0.5) *
                             reference::cubeTexelSolidAngle(int(i), int(j), int(n));
        EXPECT_NEAR(baked / sun, 1.0, 0.2) << "mip 0 holds " << baked / sun << " of the sun";
    }
}

}  // namespace
}  // namespace prism::ibl

#ifdef PRISM_SHARED_DIR
namespace prism::ibl {
namespace {

// Extended: the Khronos glTF Sample Viewer's GGX LUT (../shared/reference/lut_ggx.png, 8-bit, 1024 samples per
// texel), an independent table, sampled bilinearly at our texel centres.
TEST(BakeLut, AgreesWithTheKhronosSampleViewerTable) {
    auto png = image::readImage(std::string(PRISM_SHARED_DIR) + "/reference/lut_ggx.png");
    ASSERT_TRUE(png) << png.error();
    const image::Image& k = png->image;
    BakeSettings s;
    s.lutOnly = true;
    auto r = bake(gpu(), {}, s);
    ASSERT_TRUE(r) << r.error();
    const int n = int(r->lutSize);
    auto sample = [&](double x, double y, uint32_t c) {  // bilinear at normalised (x, y), texel centres
        const double fx = std::clamp(x * k.width - 0.5, 0.0, k.width - 1.0), fy = std::clamp(y * k.height - 0.5, 0.0, k.height - 1.0);
        const uint32_t x0 = uint32_t(fx), y0 = uint32_t(fy), x1 = std::min(x0 + 1, k.width - 1), y1 = std::min(y0 + 1, k.height - 1);
        const double tx = fx - x0, ty = fy - y0;
        return (k.at(x0, y0, c) * (1 - tx) + k.at(x1, y0, c) * tx) * (1 - ty) + (k.at(x0, y1, c) * (1 - tx) + k.at(x1, y1, c) * tx) * ty;
    };
    // Max over n.v >= 0.1 only: below, the table's own estimator (GGX-D sampling, 1024 samples) is off by up to
    // 0.01-0.02, as our reference tests measure for that estimator; the means cover every texel.
    double worst[2] = {0, 0}, sum[2] = {0, 0}, worstAll = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            for (uint32_t c = 0; c < 2; ++c) {
                const double d = std::abs(r->lut[2 * size_t(j * n + i) + c] - sample((i + 0.5) / n, (j + 0.5) / n, c));
                if ((i + 0.5) / n >= 0.1) worst[c] = std::max(worst[c], d);
                worstAll = std::max(worstAll, d);
                sum[c] += d;
            }
    std::printf("vs Khronos lut_ggx.png: max |diff| for n.v >= 0.1: A %.4f B %.4f (everywhere %.4f), mean A %.5f B %.5f\n",
                worst[0], worst[1], worstAll, sum[0] / (n * n), sum[1] / (n * n));
    // 8-bit quantisation (0.5/255) plus the table's own 1024-sample noise.
    EXPECT_LE(worst[0], 3.0 / 255);
    EXPECT_LE(worst[1], 3.0 / 255);
    EXPECT_LE(sum[0] / (n * n), 1.0 / 255);
    EXPECT_LE(sum[1] / (n * n), 1.0 / 255);
}

}  // namespace
}  // namespace prism::ibl
#endif
