#include "ibl/sheen.h"

#include <algorithm>
#include <cmath>

#include "ibl/bake.h"
#include "shared/sheen.h"

namespace prism::ibl::sheen {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence, double precision).
void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
    x.assign(size_t(n), 0);
    w.assign(size_t(n), 0);
    for (int i = 0; i < n; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = 0;
            for (int k = 1; k <= n; ++k) {
                const double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p2) / k;
            }
            dp = n * (z * p0 - p1) / (z * z - 1);
            const double step = p0 / dp;
            z -= step;
            if (std::abs(step) < 1e-15) break;
        }
        x[size_t(i)] = z;
        w[size_t(i)] = 2 / ((1 - z * z) * dp * dp);
    }
}
}  // namespace

double kernelIntegral(double k) { return 4 * kPi * std::pow(0.5, k + 1) / ((k + 1) * (k + 2)); }

double lobeWidth(double alpha) {
    // w(theta) = sin(theta/2)^(1/alpha) cos(theta) sin(theta) on [0, pi/2]: the angular profile of the lobe.
    constexpr int kSteps = 4096;
    std::vector<double> w(kSteps);
    double peak = 0;
    for (int i = 0; i < kSteps; ++i) {
        const double t = (i + 0.5) * (kPi / 2) / kSteps;
        w[size_t(i)] = std::pow(std::sin(t / 2), 1 / alpha) * std::cos(t) * std::sin(t);
        peak = std::max(peak, w[size_t(i)]);
    }
    int lo = kSteps, hi = -1;
    for (int i = 0; i < kSteps; ++i)
        if (w[size_t(i)] >= 0.5 * peak) lo = std::min(lo, i), hi = std::max(hi, i);
    return (hi - lo + 1) * (kPi / 2) / kSteps;
}

std::vector<MipPlan> planMips(uint32_t size, uint32_t mips, uint32_t* computeLevels) {
    std::vector<MipPlan> plans(mips);
    std::vector<float> levelAlpha;  // alpha of each compute level
    for (uint32_t m = 0; m < mips; ++m) {
        MipPlan& p = plans[m];
        p.roughness = mipRoughness(m, mips);
        p.alpha = sheenAlpha(p.roughness);
        const uint32_t levelSize = std::max(1u, size >> m);
        p.computeSize = std::min(levelSize, kComputeSize);
        const double wantTexel = lobeWidth(p.alpha) / kTexelsPerLobe;
        uint32_t src = kMinSourceSize;
        while (src < kMaxSourceSize && (kPi / 2) / src > wantTexel) src *= 2;
        p.sourceSize = std::min(src, size);
        if (levelSize > p.computeSize) {
            p.computeSize = kRestSize;
            auto it = std::find(levelAlpha.begin(), levelAlpha.end(), p.alpha);
            p.computeLevel = int(it - levelAlpha.begin());
            if (it == levelAlpha.end()) levelAlpha.push_back(p.alpha);
        }
    }
    if (computeLevels) *computeLevels = uint32_t(levelAlpha.size());
    return plans;
}

std::vector<gpu::vec4> lutNodes() {
    std::vector<double> x, w;
    gaussLegendre(PRISM_SHEEN_LUT_THETA, x, w);
    std::vector<gpu::vec4> nodes;
    const double dphi = kPi / PRISM_SHEEN_LUT_PHI;
    for (int i = 0; i < PRISM_SHEEN_LUT_THETA; ++i) {
        const double theta = (kPi / 4) * (x[size_t(i)] + 1);  // [-1, 1] -> [0, pi/2]
        // Solid angle sin(theta) dtheta dphi; the phi integral over [0, 2 pi] is twice the one over [0, pi].
        const double weight = (kPi / 4) * w[size_t(i)] * std::sin(theta) * dphi * 2;
        nodes.push_back({float(std::cos(theta)), float(std::sin(theta)), float(weight), 0.0f});
    }
    for (int j = 0; j < PRISM_SHEEN_LUT_PHI; ++j) {
        const double phi = (j + 0.5) * dphi;
        nodes.push_back({float(std::cos(phi)), float(std::sin(phi)), 0.0f, 0.0f});
    }
    return nodes;
}

}  // namespace prism::ibl::sheen
