// The sheen bake (BakeSettings::sheen, KHR_materials_sheen) on the device against the CPU references
// (tests/reference/sheen.cpp): white furnace, the sheen LUT, the Charlie-prefiltered cube on real environments,
// determinism, and (extended) the Khronos glTF Sample Viewer's lut_sheen_E.png and lut_charlie.png.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "env_cases.h"
#include "cube_lookup.h"
#include "gpu_test.h"
#include "ibl/bake.h"
#include "reference/reference.h"

namespace prism::ibl {
namespace {

using test::gpu;

TEST(SheenFurnace, ConstantEnvironmentGivesItsRadianceInEverySheenTexel) {
    const float L = 2.5f;
    BakeSettings s;
    s.specularSize = 64;
    s.sheen = true;
    auto r = bake(gpu(), image::Image(256, 128, 3, L), s);
    ASSERT_TRUE(r) << r.error();
    ASSERT_EQ(r->sheen.size, 64u);
    ASSERT_EQ(r->sheen.levels.size(), r->specular.levels.size());
    EXPECT_EQ(r->sheenRoughness, r->roughness) << "the specular chain's roughness per mip";
    double worst = 0;
    for (auto& level : r->sheen.levels)
        for (size_t i = 0; i < level.size(); i += 4)
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(level[i + size_t(c)] / L - 1.0));
    std::printf("sheen furnace: max relative deviation %.2e\n", worst);
    EXPECT_LT(worst, 1e-3);
}

TEST(SheenLut, MatchesTheCpuReferenceAtEveryTexel) {
    BakeSettings s;
    s.lutOnly = true;
    s.sheen = true;
    auto r = bake(gpu(), {}, s);
    ASSERT_TRUE(r) << r.error();
    ASSERT_TRUE(r->sheen.levels.empty());
    const int n = int(r->sheenLutSize);
    ASSERT_EQ(n, int(r->lutSize));
    // The reference: a 1024 x 64 midpoint product quadrature (65536 nodes per texel) in double, converged to
    // 1e-4 against 4096 x 1024 and cross-checked against uniform sampling in the reference's own tests.
    const auto expected = reference::referenceSheenLutTable(n);
    double worst[2] = {0, 0};
    int worstAt[2] = {0, 0};
    for (int i = 0; i < n * n; ++i)
        for (int c = 0; c < 2; ++c) {
            const double e = std::abs(r->sheenLut[2 * size_t(i) + size_t(c)] - expected[size_t(i)][c]);
            if (e > worst[c]) worst[c] = e, worstAt[c] = i;
        }
    for (int c = 0; c < 2; ++c)
        std::printf("sheen LUT max |error| %s %.5f (at n.v %.4f, roughness %.4f)\n", c ? "E" : "DFG", worst[c],
                    (worstAt[c] % n + 0.5) / n, (worstAt[c] / n + 0.5) / n);
    RecordProperty("max_error_dfg", std::to_string(worst[0]));
    RecordProperty("max_error_e", std::to_string(worst[1]));
    EXPECT_LE(worst[0], 0.002);
    EXPECT_LE(worst[1], 0.002);
}

// Luminance relative RMS error of every sheen mip against the brute-force Charlie LD, at the texel centres
// nearest 256 random directions.
class SheenAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(SheenAccuracy, EverySheenMipMatchesTheBruteForceReference) {
    const std::string path = GetParam();
    auto loaded = image::readImage(path);
    ASSERT_TRUE(loaded) << loaded.error();
    const image::Image& env = loaded->image;
    BakeSettings s;
    s.sheen = true;
    auto r = bake(gpu(), env, s);
    ASSERT_TRUE(r) << r.error();
    const auto ref = test::toReference(env);
    const auto dirs = reference::randomUnitDirections(256, 7);
    for (uint32_t m = 0; m < r->sheen.levels.size(); ++m) {
        const uint32_t size = r->sheen.levelSize(m);
        std::vector<glm::dvec3> centres;
        std::vector<double> baked;
        for (auto& d : dirs) {
            const auto c = reference::dirToCube(d);
            const int i = std::min(int(c.s * size), int(size) - 1), j = std::min(int(c.t * size), int(size) - 1);
            centres.push_back(reference::cubeTexelDir(c.face, i, j, int(size)));
            baked.push_back(reference::luminance(test::cubeTexel(r->sheen.levels[m], size, c.face, i, j)));
        }
        std::vector<double> expected;
        for (auto& v : reference::referenceSheenLDBatch(ref, centres, r->sheenRoughness[m]))
            expected.push_back(reference::luminance(v));
        const double err = reference::relativeRmsError(baked, expected);
        std::printf("%s sheen mip %u (%u, r=%.2f, alpha %.3f, computed at %u over %u): rel RMS %.4f\n",
                    std::filesystem::path(path).filename().c_str(), m, size, r->sheenRoughness[m], r->sheenAlphas[m],
                    r->sheenComputeSize[m], r->sheenSourceSize[m], err);
        EXPECT_LE(err, 0.01) << "mip " << m;
    }
}

std::vector<std::string> environments() {
    std::vector<std::string> out;
    for (const char* name : {"studio.exr", "city.exr", "forest.exr"})
        out.push_back(std::string(test::kBlenderWorlds) + name);
    return out;
}

INSTANTIATE_TEST_SUITE_P(Environments, SheenAccuracy, ::testing::ValuesIn(environments()), test::envCaseName);

TEST(SheenDeterminism, SameInputGivesIdenticalSheenProducts) {
    auto loaded = image::readImage("/usr/share/blender/datafiles/studiolights/world/night.exr");
    ASSERT_TRUE(loaded) << loaded.error();
    BakeSettings s;
    s.specularSize = 64;
    s.sheen = true;
    auto a = bake(gpu(), loaded->image, s), b = bake(gpu(), loaded->image, s);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->sheen.levels.size(), b->sheen.levels.size());
    for (size_t m = 0; m < a->sheen.levels.size(); ++m) EXPECT_EQ(a->sheen.levels[m], b->sheen.levels[m]);
    EXPECT_EQ(a->sheenLut, b->sheenLut);
    // Without sheen nothing of it is made, and the rest is unchanged by it.
    s.sheen = false;
    auto c = bake(gpu(), loaded->image, s);
    ASSERT_TRUE(c);
    EXPECT_TRUE(c->sheen.levels.empty() && c->sheenLut.empty());
    EXPECT_EQ(c->specular.levels, a->specular.levels);
    EXPECT_EQ(c->lut, a->lut);
}

}  // namespace
}  // namespace prism::ibl

#ifdef PRISM_SHARED_DIR
namespace prism::ibl {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Bilinear lookup at normalised (x, y) between texel centres of channel c.
double sampleTable(const image::Image& k, double x, double y, uint32_t c) {
    const double fx = std::clamp(x * k.width - 0.5, 0.0, k.width - 1.0), fy = std::clamp(y * k.height - 0.5, 0.0, k.height - 1.0);
    const uint32_t x0 = uint32_t(fx), y0 = uint32_t(fy), x1 = std::min(x0 + 1, k.width - 1), y1 = std::min(y0 + 1, k.height - 1);
    const double tx = fx - x0, ty = fy - y0;
    return (k.at(x0, y0, c) * (1 - tx) + k.at(x1, y0, c) * tx) * (1 - ty) + (k.at(x0, y1, c) * (1 - tx) + k.at(x1, y1, c) * tx) * ty;
}

double srgbToLinear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

// Extended: the Khronos glTF Sample Viewer's lut_sheen_E.png (16-bit, 1024 samples per texel), an independent
// table of E. Found by measurement, not documented by Khronos: its values are E sRGB-ENCODED (decoded they match
// the Estevez-Kulla directional albedo to ~1e-3 over the mid range, raw they are off by up to 0.3), x = n.v, row 0 =
// roughness 0, alpha = roughness^2 with the same 0.07 floor (its rows below roughness sqrt(0.07) are identical).
TEST(SheenLut, EAgreesWithTheKhronosSampleViewerTable) {
    auto png = image::readImage(std::string(PRISM_SHARED_DIR) + "/reference/lut_sheen_E.png");
    ASSERT_TRUE(png) << png.error();
    BakeSettings s;
    s.lutOnly = true;
    s.sheen = true;
    auto r = bake(gpu(), {}, s);
    ASSERT_TRUE(r) << r.error();
    const int n = int(r->sheenLutSize);
    double worst = 0, worstAll = 0, sum = 0, worstX = 0, worstY = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double x = (i + 0.5) / n, y = (j + 0.5) / n;
            const double d = std::abs(r->sheenLut[2 * size_t(j * n + i) + 1] - srgbToLinear(sampleTable(png->image, x, y, 0)));
            if (x >= 0.1 && d > worst) worst = d, worstX = x, worstY = y;
            worstAll = std::max(worstAll, d);
            sum += d;
        }
    std::printf("E vs Khronos lut_sheen_E.png (sRGB-decoded): max |diff| for n.v >= 0.1 %.4f (at n.v %.3f, r %.3f; "
                "everywhere %.4f), mean %.5f\n", worst, worstX, worstY, worstAll, sum / (n * n));
    // The table's own 1024-sample Monte Carlo error dominates (measured: max 0.017 for n.v >= 0.1, at the
    // roughness floor where E is steepest in n.v; mean 0.0048): 5/255 and 1.5/255, a little above 8-bit steps.
    // Below n.v = 0.1 the table is off by up to 0.17, its estimator's grazing-angle failure (as for lut_ggx.png).
    EXPECT_LE(worst, 5.0 / 255);
    EXPECT_LE(sum / (n * n), 1.5 / 255);
}

// The glTF-IBL-Sampler's Charlie LUT estimator as it made lut_charlie.png's blue channel: h from the Charlie
// sampler with alpha = r^2, 1024 Hammersley points (i / N, radical inverse), and the sum 8 pi mean(V_Ashikhmin D
// n.l v.h), clamped to [0, 1] by the 8-bit PNG. Not divided by the sample pdf, so it is NOT the integral of
// D V n.l (Prism's DFG channel): at roughness 1 it is 0.055 above it at n.v = 0.1, and it saturates at 1 below
// roughness ~0.4 at grazing n.v.
double khronosCharlieLut(double nv, double roughness) {
    const double alpha = std::max(roughness * roughness, 1e-6);
    const glm::dvec3 v(std::sqrt(1 - nv * nv), 0, nv);
    const uint32_t count = 1024;
    double sum = 0;
    for (uint32_t i = 0; i < count; ++i) {
        const double sinT = std::pow(reference::radicalInverse2(i), alpha / (2 * alpha + 1));
        const double cosT = std::sqrt(std::max(0.0, 1 - sinT * sinT)), phi = 2 * kPi * i / count;
        const glm::dvec3 h(sinT * std::cos(phi), sinT * std::sin(phi), cosT);
        const double vh = std::clamp(glm::dot(v, h), 0.0, 1.0);
        const double nl = std::clamp((2 * glm::dot(v, h) * h - v).z, 0.0, 1.0);
        if (nl <= 0) continue;
        const double D = (2 + 1 / alpha) * std::pow(std::max(0.0, 1 - cosT * cosT), 0.5 / alpha) / (2 * kPi);
        sum += std::clamp(1 / (4 * (nl + nv - nl * nv)), 0.0, 1.0) * D * nl * vh;
    }
    return std::clamp(8 * kPi * sum / count, 0.0, 1.0);
}

// Extended: lut_charlie.png. Its blue channel follows the mapping above (checked here on a grid of its texels),
// which differs from Prism's DFG by design: the test pins the documented mapping and reports the difference.
TEST(SheenLut, KhronosCharlieTableIsTheSamplerEstimatorNotTheDfgIntegral) {
    auto png = image::readImage(std::string(PRISM_SHARED_DIR) + "/reference/lut_charlie.png");
    ASSERT_TRUE(png) << png.error();
    const image::Image& k = png->image;
    double worstMapping = 0;
    for (uint32_t j = 8; j < k.height; j += 64)
        for (uint32_t i = 8; i < k.width; i += 64) {
            const double want = khronosCharlieLut((i + 0.5) / k.width, (j + 0.5) / k.height);
            worstMapping = std::max(worstMapping, std::abs(k.at(i, j, 2) - want));
        }
    BakeSettings s;
    s.lutOnly = true;
    s.sheen = true;
    auto r = bake(gpu(), {}, s);
    ASSERT_TRUE(r) << r.error();
    const int n = int(r->sheenLutSize);
    double worstDfg = 0;
    for (int j = n / 2; j < n; ++j)
        for (int i = 0; i < n; ++i)
            worstDfg = std::max(worstDfg, std::abs(r->sheenLut[2 * size_t(j * n + i)] - sampleTable(k, (i + 0.5) / n, (j + 0.5) / n, 2)));
    std::printf("lut_charlie.png vs the sampler estimator: max |diff| %.4f; vs Prism's DFG for roughness >= 0.5: %.4f\n",
                worstMapping, worstDfg);
    EXPECT_LE(worstMapping, 2.0 / 255) << "the table is the glTF-IBL-Sampler estimator (8-bit)";
    EXPECT_GT(worstDfg, 0.02) << "if this fails the table became the DFG integral: compare it with Prism's directly";
}

}  // namespace
}  // namespace prism::ibl
#endif
