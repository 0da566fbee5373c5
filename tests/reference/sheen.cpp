// KHR_materials_sheen ground truth: the Charlie distribution and both visibility terms from their definitions,
// the Charlie-prefiltered radiance by brute force over every texel of the environment, the same LD by Charlie
// importance sampling (the cross-check), and the sheen LUT by cosine-weighted sampling and by a quadrature.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "internal.h"

namespace prism::reference {

namespace {
constexpr double kPi = std::numbers::pi;
const glm::dvec3 kNaN3(std::numeric_limits<double>::quiet_NaN());

// D(h)(n.l) for v = n, up to D's constant factor: sin^2(theta_h) = (1 - n.l)/2 when h = normalize(n + l).
double sheenLobe(double c, double exponent) { return c > 0 ? c * std::pow(std::max(0.0, 0.5 * (1 - c)), exponent) : 0.0; }
double lobeConstant(double alpha) { return (2 + 1 / alpha) / (2 * kPi); }

double lambdaFit(double x, double alpha) {
    const double t = (1 - alpha) * (1 - alpha);
    auto mix = [t](double a1, double a0) { return a1 + (a0 - a1) * t; };  // alpha = 1 row, alpha = 0 row
    const double a = mix(21.5473, 25.3245), b = mix(3.82987, 3.32435), c = mix(0.19823, 0.16801);
    const double d = mix(-1.97760, -1.27393), e = mix(-4.32054, -4.85967);
    return a / (1 + b * std::pow(x, c)) + d * x + e;
}

// f(l)(n.l) for both visibility terms at one l (tangent frame, n = z): (D V_Ashikhmin n.l, D V_Charlie n.l).
[[maybe_unused]] glm::dvec2 sheenIntegrands(const glm::dvec3& v, const glm::dvec3& l, double alpha) {
    const double nl = l.z, nv = v.z;
    if (nl <= 0 || nv <= 0) return {0, 0};
    const glm::dvec3 h = glm::normalize(v + l);
    const double D = charlieD(h.z, alpha);
    return {D * sheenVisibilityAshikhmin(nv, nl) * nl, D * sheenVisibilityCharlie(nv, nl, alpha) * nl};
}
}  // namespace

double sheenAlpha(double roughness) {
    const double r = std::clamp(roughness, 0.0, 1.0);
    return std::max(r * r, kSheenMinAlpha);
}

double charlieD(double NdotH, double alpha) {
    const double sin2 = std::max(0.0, 1 - NdotH * NdotH);
    return lobeConstant(alpha) * std::pow(sin2, 0.5 / alpha);
}

double sheenVisibilityAshikhmin(double NdotV, double NdotL) { return 1 / (4 * (NdotL + NdotV - NdotL * NdotV)); }

double sheenLambda(double cosTheta, double alpha) {
    return cosTheta < 0.5 ? std::exp(lambdaFit(cosTheta, alpha))
                          : std::exp(2 * lambdaFit(0.5, alpha) - lambdaFit(1 - cosTheta, alpha));
}

double sheenVisibilityCharlie(double NdotV, double NdotL, double alpha) {
    return 1 / ((1 + sheenLambda(NdotV, alpha) + sheenLambda(NdotL, alpha)) * (4 * NdotV * NdotL));
}

double sheenLobeIntegral(double alpha) {
    // With v = n: l at angle t from n has h at t/2, and the integral is 2 pi int_0^(pi/2) D(t/2) cos(t) sin(t) dt.
    constexpr int kSteps = 1 << 16;
    double sum = 0;
    for (int i = 0; i < kSteps; ++i) {
        const double t = (i + 0.5) * (kPi / 2) / kSteps;
        sum += charlieD(std::cos(t / 2), alpha) * std::cos(t) * std::sin(t);
    }
    return 2 * kPi * sum * (kPi / 2) / kSteps;
}

std::vector<glm::dvec3> referenceSheenLDBatch(const EquirectImage& env, std::span<const glm::dvec3> normals,
                                              double roughness) {
    std::vector<glm::dvec3> out(normals.size(), kNaN3);
    if (!checkEquirect(env)) return out;
    const double exponent = 0.5 / sheenAlpha(roughness);
    // Texel centre directions and solid angles once (rows share theta).
    const int w = env.width, h = env.height;
    std::vector<glm::dvec3> dirs(size_t(w) * h);
    std::vector<double> omega(static_cast<size_t>(h));
    for (int j = 0; j < h; ++j) {
        omega[size_t(j)] = equirectTexelSolidAngle(j, w, h);
        for (int i = 0; i < w; ++i) dirs[size_t(j) * w + i] = equirectTexelDir(i, j, w, h);
    }
    parallelFor(normals.size(), [&](size_t k) {
        const glm::dvec3 n = glm::normalize(normals[k]);
        glm::dvec3 num(0);
        double den = 0;
        for (int j = 0; j < h; ++j) {
            for (int i = 0; i < w; ++i) {
                const size_t t = size_t(j) * w + i;
                const double c = glm::dot(n, dirs[t]);
                if (c <= 0) continue;
                const double weight = sheenLobe(c, exponent) * omega[size_t(j)];
                num += weight * glm::dvec3(env.rgb[3 * t], env.rgb[3 * t + 1], env.rgb[3 * t + 2]);
                den += weight;
            }
        }
        out[k] = den > 0 ? num / den : kNaN3;
    });
    return out;
}

double referenceSheenLDWeightSum(const EquirectImage& env, const glm::dvec3& n, double roughness) {
    if (!checkEquirect(env)) return std::numeric_limits<double>::quiet_NaN();
    const double alpha = sheenAlpha(roughness), exponent = 0.5 / alpha;
    const glm::dvec3 nn = glm::normalize(n);
    double den = 0;
    for (int j = 0; j < env.height; ++j) {
        const double omega = equirectTexelSolidAngle(j, env.width, env.height);
        for (int i = 0; i < env.width; ++i)
            den += sheenLobe(glm::dot(nn, equirectTexelDir(i, j, env.width, env.height)), exponent) * omega;
    }
    return den * lobeConstant(alpha);
}

glm::dvec3 monteCarloSheenLD(const EquirectImage& env, const glm::dvec3& n, double roughness, uint32_t samples) {
    if (!checkEquirect(env) || samples == 0) return kNaN3;
    const double alpha = sheenAlpha(roughness);
    const glm::dvec3 nn = glm::normalize(n);
    glm::dvec3 t1, t2;
    orthonormalBasis(nn, t1, t2);
    glm::dvec3 num(0);
    double den = 0;
    for (uint32_t i = 0; i < samples; ++i) {
        // h from D(h)(n.h): the CDF in sin(theta_h) is sin^(1/alpha + 2), so sin = xi^(alpha / (2 alpha + 1)).
        const glm::dvec2 xi = hammersley(i, samples);
        const double s = std::pow(xi.y, alpha / (2 * alpha + 1)), c = std::sqrt(std::max(0.0, 1 - s * s));
        const double phi = 2 * kPi * xi.x;
        const glm::dvec3 h = s * std::cos(phi) * t1 + s * std::sin(phi) * t2 + c * nn;
        const glm::dvec3 l = 2 * glm::dot(nn, h) * h - nn;
        const double nl = glm::dot(nn, l);
        if (nl <= 0) continue;
        // pdf(l) = D (n.h) / (4 v.h) = D / 4 with v = n: the ratio estimator needs only n.l.
        num += nl * detail::bilinearUnchecked(env, dirToEquirectUV(l));
        den += nl;
    }
    return den > 0 ? num / den : kNaN3;
}

glm::dvec2 referenceSheenLut(double NdotV, double roughness, uint32_t samples) {
    NdotV = std::clamp(NdotV, 1e-4, 1.0);
    const double alpha = sheenAlpha(roughness);
    if (samples == 0) samples = 1;
    const glm::dvec3 v(std::sqrt(1 - NdotV * NdotV), 0, NdotV);
    glm::dvec2 sum(0);
    for (uint32_t i = 0; i < samples; ++i) {
        // Uniform l on the hemisphere (n.l = xi.y uniform): pdf = 1 / (2 pi). The integrands are bounded and
        // largest near grazing l, where a cosine-weighted sampler would put the fewest samples.
        const glm::dvec2 xi = hammersley(i, samples);
        const double u = xi.y, s = std::sqrt(std::max(0.0, 1 - u * u)), phi = 2 * kPi * xi.x;
        sum += sheenIntegrands(v, {s * std::cos(phi), s * std::sin(phi), u}, alpha);
    }
    return sum * (2 * kPi / double(samples));
}

glm::dvec2 sheenLutQuadrature(double NdotV, double roughness, int thetaSteps, int phiSteps) {
    NdotV = std::clamp(NdotV, 1e-4, 1.0);
    const double alpha = sheenAlpha(roughness);
    thetaSteps = std::max(thetaSteps, 1);
    phiSteps = std::max(phiSteps, 1);
    const glm::dvec3 v(std::sqrt(1 - NdotV * NdotV), 0, NdotV);
    // Midpoint rule in (cos theta_l, phi_l): dOmega = d(cos) dphi; phi over [0, pi] twice (even in phi).
    // The visibilities depend on n.l only: once per row; D once per node.
    std::vector<double> cosPhi(static_cast<size_t>(phiSteps)), sinPhi(static_cast<size_t>(phiSteps));
    const double du = 1.0 / thetaSteps, dphi = kPi / phiSteps;
    for (int b = 0; b < phiSteps; ++b) {
        cosPhi[size_t(b)] = std::cos((b + 0.5) * dphi);
        sinPhi[size_t(b)] = std::sin((b + 0.5) * dphi);
    }
    glm::dvec2 sum(0);
    for (int a = 0; a < thetaSteps; ++a) {
        const double u = (a + 0.5) * du, s = std::sqrt(1 - u * u);
        double ring = 0;
        for (int b = 0; b < phiSteps; ++b)
            ring += charlieD(glm::normalize(v + glm::dvec3(s * cosPhi[size_t(b)], s * sinPhi[size_t(b)], u)).z, alpha);
        ring *= u;
        sum += ring * glm::dvec2(sheenVisibilityAshikhmin(NdotV, u), sheenVisibilityCharlie(NdotV, u, alpha));
    }
    return sum * (2 * du * dphi);
}

std::vector<glm::dvec2> referenceSheenLutTable(int size, int thetaSteps, int phiSteps) {
    std::vector<glm::dvec2> out(size_t(std::max(size, 0)) * size_t(std::max(size, 0)));
    parallelFor(size_t(std::max(size, 0)), [&](size_t j) {
        for (int i = 0; i < size; ++i)
            out[j * size_t(size) + size_t(i)] =
                sheenLutQuadrature((i + 0.5) / size, (double(j) + 0.5) / size, thetaSteps, phiSteps);
    });
    return out;
}

}  // namespace prism::reference
