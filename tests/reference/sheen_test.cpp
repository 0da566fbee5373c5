// Sheen reference: the Charlie distribution's normalisation, the LD brute force's lobe against a 1-D integral
// and against Charlie importance sampling, and the two routes to the sheen LUT against each other.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference/reference.h"

namespace prism::reference {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SheenReference, CharlieDistributionIsNormalised) {
    // ∫ D(h)(n·h) dh over the hemisphere = 2π ∫_0^{π/2} D(θ) cosθ sinθ dθ = 1 (projected microfacet area).
    for (double alpha : {0.07, 0.16, 0.36, 0.64, 1.0}) {
        const int steps = 1 << 18;
        double sum = 0;
        for (int i = 0; i < steps; ++i) {
            const double t = (i + 0.5) * (kPi / 2) / steps;
            sum += charlieD(std::cos(t), alpha) * std::cos(t) * std::sin(t);
        }
        EXPECT_NEAR(2 * kPi * sum * (kPi / 2) / steps, 1.0, 1e-6) << "alpha " << alpha;
    }
    EXPECT_DOUBLE_EQ(sheenAlpha(0.0), kSheenMinAlpha);
    EXPECT_DOUBLE_EQ(sheenAlpha(0.5), 0.25);
    EXPECT_DOUBLE_EQ(sheenAlpha(2.0), 1.0);
}

TEST(SheenReference, TexelSumResolvesTheLobe) {
    // The brute force's weight sum against the 1-D integral of the same lobe, at several normals of a coarse image.
    const EquirectImage env = makeEquirect(256, 128, [](const glm::dvec3&) { return glm::dvec3(1); });
    for (double r : {0.0, 0.4, 0.6, 1.0}) {
        const double want = sheenLobeIntegral(sheenAlpha(r));
        for (const glm::dvec3& n : randomUnitDirections(4, 3)) {
            const double got = referenceSheenLDWeightSum(env, n, r);
            EXPECT_NEAR(got / want, 1.0, 1e-4) << "r " << r;
        }
        const auto ld = referenceSheenLDBatch(env, randomUnitDirections(4, 5), r);
        for (const auto& v : ld) EXPECT_NEAR(v.x, 1.0, 1e-12);  // furnace
    }
}

TEST(SheenReference, BruteForceMatchesCharlieImportanceSampling) {
    // A sky with structure on the lobe's scale: gradients, a kink and a bright blob (~20 degrees wide). (Sharper
    // features need far more samples: at r = 0 only 0.35% of the Charlie half vectors give n.l > 0.)
    const EquirectImage env = makeEquirect(512, 256, [](const glm::dvec3& d) {
        const double blob = std::exp(-8 * glm::dot(d - glm::dvec3(0.6, 0.64, 0.48), d - glm::dvec3(0.6, 0.64, 0.48)));
        return glm::dvec3(0.2 + 0.5 * (d.y + 1) + 5 * blob, 0.3 + 0.3 * std::abs(d.x), 0.1 + std::max(0.0, d.z));
    });
    const auto normals = randomUnitDirections(8, 11);
    for (double r : {0.0, 0.4, 0.8}) {
        const auto brute = referenceSheenLDBatch(env, normals, r);
        for (size_t k = 0; k < normals.size(); ++k) {
            // 2^21 samples: at r = 0 only 0.35% of the Charlie half vectors give n.l > 0 (the lobe's ring).
            const glm::dvec3 mc = monteCarloSheenLD(env, normals[k], r, 1u << 21);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(brute[k][c] / mc[c], 1.0, 3e-3) << "r " << r << " normal " << k;
        }
    }
}

TEST(SheenReference, LutSamplingAgreesWithTheQuadrature) {
    double worst[2] = {0, 0};
    for (double nv : {0.02, 0.1, 0.3, 0.5, 0.8, 1.0})
        for (double r : {0.0, 0.3, 0.5, 0.7, 1.0}) {
            const glm::dvec2 q = sheenLutQuadrature(nv, r, 1024, 64), q2 = sheenLutQuadrature(nv, r, 4096, 1024);
            const glm::dvec2 s = referenceSheenLut(nv, r, 1u << 18);
            for (int c = 0; c < 2; ++c) {
                EXPECT_NEAR(q[c], q2[c], 1.5e-4) << "the tables' quadrature, nv " << nv << " r " << r;
                worst[c] = std::max(worst[c], std::abs(s[c] - q2[c]));
            }
            EXPECT_GT(q.x, 0.0);
            EXPECT_LE(q.y, 1.0) << "E is an albedo (alpha floor 0.07)";
        }
    std::printf("sheen LUT, 2^18 uniform samples vs quadrature: max |diff| DFG %.2e, E %.2e\n", worst[0], worst[1]);
    EXPECT_LE(worst[0], 1e-3);
    EXPECT_LE(worst[1], 1e-3);
    // Known value: r = 1 (alpha 1, D = 3 sin(theta_h) / 2 pi) at n.v = 1, where Ashikhmin's V is 1/4: with
    // theta_h = t/2, int D (1/4) (n.l) dl = 3 int_0^{pi/4} sin^2 u cos u (1 - 2 sin^2 u) du = s^3 - 1.2 s^5, s = sin(pi/4).
    const double s = std::sin(kPi / 4);
    EXPECT_NEAR(sheenLutQuadrature(1.0, 1.0).x, s * s * s - 1.2 * std::pow(s, 5), 1e-5);
}

}  // namespace
}  // namespace prism::reference
