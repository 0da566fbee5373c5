// Independent ground-truth integrators for image-based lighting: the numbers the GPU IBL baker is tested against.
// Everything here is written from the mathematical definitions (no importance sampling in the brute-force
// integrators, double precision throughout, no Vulkan) so that a bug in the baker cannot be mirrored here.
//
// CONVENTIONS (the project's; the baker must follow the same ones)
// - Directions: right-handed, +Y up, unit length.
// - Equirect: u = 0.5 + atan2(d.z, d.x) / (2π), v = acos(d.y) / π; v = 0 is the image's first (top) row, so the
//   top row looks at +Y. Texel (i, j) (column i, row j) has its centre at ((i+0.5)/W, (j+0.5)/H). Inverse:
//   φ = 2π(u − 0.5), θ = πv, d = (sinθ cosφ, cosθ, sinθ sinφ). u = 0.5 is +X, u = 0.75 is +Z.
// - Solid angle of any texel of equirect row j (exact): (2π/W)·(cos θ0 − cos θ1), θ0 = jπ/H, θ1 = (j+1)π/H.
// - Cube faces in Vulkan/KTX2 layer order (+X, −X, +Y, −Y, +Z, −Z) with the Vulkan spec's "cube map face
//   selection" table: face (sc, tc, ma) = +X (−z, −y, x), −X (+z, −y, x), +Y (+x, +z, y), −Y (+x, −z, y),
//   +Z (+x, −y, z), −Z (−x, −y, z); s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2. Texel (i, j) of an N×N face has its
//   centre at s = (i+0.5)/N, t = (j+0.5)/N; row j = 0 (t small) is the face's first row. Ties in |x|,|y|,|z|
//   resolve to X, then Y, then Z (the spec leaves them open; they have measure zero).
// - Environment for the references: EquirectImage (float RGB, linear radiance). Its texels are point samples at
//   texel centres of a field reconstructed BILINEARLY (wrap in u, clamp in v) — the field a GPU sampler sees.
// - GGX: α = r² (r = perceptual roughness), D(h) = α² / (π ((n·h)²(α²−1) + 1)²).
//   Height-correlated Smith visibility V = 0.5 / (n·l·sqrt((n·v)²(1−α²)+α²) + n·v·sqrt((n·l)²(1−α²)+α²)); V already
//   contains the 1/(4 n·l n·v) of the microfacet BRDF, so f = F·D·V. Schlick F = F0 + (1−F0)(1 − v·h)^5.
//
// ACCURACY (all measured by the tests in this folder). Integrals over the sphere use a composite 2×2-point
// Gauss–Legendre rule on half-texel cells (the bilinear field is one smooth patch inside each half-texel cell, so
// no kink falls inside a cell): 16 nodes per texel with exact bilinear values, error O(δ⁴) for smooth weights
// (δ = texel angle). Where the GGX lobe is narrower than a few cells, the cells near n are subdivided further
// (see referenceLD). Measured: white furnace exact to 1e-4 or better; GGX lobe normalisation within 1.5e-5 of
// its analytic value for r in [0.02, 1] at 128×64; LD brute force vs an independent importance-sampled estimate
// within 2e-4 (65536 samples; converging to ~1e-6 with 2M samples); irradiance vs analytic skies within 1e-4
// (smooth) / 1e-3 (step or kinked skies, whose bilinear reconstruction differs from the analytic sky by O(δ²)).
// Cost (2 cores): LD or irradiance ~3 ms per direction for a 256×128 image (~12 ms at 512×256), grid set-up once
// per batch call — use the *Batch functions for many directions. Results are double; compare the GPU's float
// results with tolerances of their own.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/result.h"

namespace prism::reference {

// ---------------------------------------------------------------------------------------------------------------
// Environment image and equirect mapping
// ---------------------------------------------------------------------------------------------------------------

// A float RGB equirect image: rgb holds width*height*3 floats, row-major, row 0 at the top (+Y).
struct EquirectImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;
};

// Ok when width, height >= 1 and rgb.size() == width*height*3 and every value is finite; otherwise a one-line
// message ("equirect image: ..."). Integrators given an invalid image return NaN instead of crashing.
Status checkEquirect(const EquirectImage& env);

// Fills an image by evaluating radiance at every texel centre direction (equirectTexelDir).
EquirectImage makeEquirect(int width, int height, const std::function<glm::dvec3(const glm::dvec3&)>& radiance);

glm::dvec3 equirectTexel(const EquirectImage& env, int i, int j);  // texel (column i, row j); no bounds check
glm::dvec2 dirToEquirectUV(const glm::dvec3& d);                   // u in [0,1], v in [0,1]; d need not be unit
glm::dvec3 equirectUVToDir(const glm::dvec2& uv);                  // unit direction
glm::dvec3 equirectTexelDir(int i, int j, int width, int height);  // direction of the texel centre
double equirectTexelSolidAngle(int j, int width, int height);      // exact, any texel of row j

// Bilinear lookup between texel centres, wrapping in u and clamping in v (a texel centre returns that texel).
glm::dvec3 sampleEquirectBilinear(const EquirectImage& env, const glm::dvec3& d);
glm::dvec3 sampleEquirectBilinearUV(const EquirectImage& env, const glm::dvec2& uv);

// ---------------------------------------------------------------------------------------------------------------
// Cube maps
// ---------------------------------------------------------------------------------------------------------------

inline constexpr int kCubeFaces = 6;  // +X, −X, +Y, −Y, +Z, −Z

struct CubeCoord {
    int face = 0;   // 0..5 in the order above
    double s = 0;   // [0,1] across the face (texel column direction)
    double t = 0;   // [0,1] down the face (texel row direction)
};

glm::dvec3 cubeFaceDir(int face, double s, double t);      // unit direction through (s, t) of a face
glm::dvec3 cubeTexelDir(int face, int i, int j, int size);  // direction of texel (i, j)'s centre
CubeCoord dirToCube(const glm::dvec3& d);                   // face selection + (s, t); d need not be unit
// Exact solid angle of texel (i, j) of a size×size face (same on every face): the corner sum of the area-element
// integral A(x, y) = atan2(x·y, sqrt(x² + y² + 1)) over the texel's corners on the unit-distance face plane.
double cubeTexelSolidAngle(int i, int j, int size);

// ---------------------------------------------------------------------------------------------------------------
// Microfacet model (scalar; α = r²)
// ---------------------------------------------------------------------------------------------------------------

double ggxD(double NdotH, double alpha);
double smithVisibilityHeightCorrelated(double NdotV, double NdotL, double alpha);
double schlickFresnel(double f0, double VdotH);

// Van der Corput radical inverse in base 2 of i (bit reversal), in [0, 1).
double radicalInverse2(uint32_t i);
// Point i of a count-point Hammersley set: ((i + 0.5)/count, radicalInverse2(i)).
glm::dvec2 hammersley(uint32_t i, uint32_t count);
// GGX half vector for xi in [0,1)², tangent space (z = normal): pdf over h is D(h)·(n·h); φ = 2π·xi.x and
// cos²θ = (1 − xi.y)/(1 + (α² − 1)·xi.y) (Karis 2013's assignment).
glm::dvec3 sampleGgxHalfVector(const glm::dvec2& xi, double alpha);
// Orthonormal basis (t1, t2, n) around unit n (Duff et al. 2017, "Building an orthonormal basis, revisited").
void orthonormalBasis(const glm::dvec3& n, glm::dvec3& t1, glm::dvec3& t2);

// ---------------------------------------------------------------------------------------------------------------
// Prefiltered specular (split sum, n = v = r)
// ---------------------------------------------------------------------------------------------------------------

// LD(n, α) = ∫ L(l) D(h) (n·l) dl / ∫ D(h) (n·l) dl over n·l > 0, h = normalize(n + l), α = r².
// Brute force over the whole sphere (every texel, 16 Gauss nodes each, exact bilinear values) — no importance
// sampling. Where the lobe (angular scale 2α in l) is small against a cell, the cells near n are subdivided
// adaptively (up to 64×64 sub-cells per half-texel cell), so the sum stays a proper integral of the bilinear field.
// r = 0 (a delta lobe) is defined as the bilinear lookup at n, which is also the limit r → 0.
// Trust it for r >= referenceLDMinRoughness(env) (0.024 for 128×64, 0.017 for 256×128: where the subdivision
// would need more than its cap; measured fine down to ~0.02 at 128×64, 1e-3 off at 0.015). Below that the sum is
// still a weighted average but under-resolved. r is clamped to [0, 1].
// Note: the usual glTF-IBL-Sampler/Karis estimator (sample h from GGX, weight samples by n·l, normalise by Σ n·l)
// is a Monte Carlo ratio estimator of exactly this LD (with v = n the D and pdf cancel); monteCarloLD is that
// estimator, kept here as the independent second route the tests compare with.
glm::dvec3 referenceLD(const EquirectImage& env, const glm::dvec3& n, double roughness);
// The same for many normals, spread over threads.
std::vector<glm::dvec3> referenceLDBatch(const EquirectImage& env, std::span<const glm::dvec3> normals,
                                         double roughness);
// The denominator ∫ D(h)(n·l) dl as the brute force computes it (its analytic value depends only on α; the
// tests compare the two to show the quadrature resolves the lobe).
double referenceLDWeightSum(const EquirectImage& env, const glm::dvec3& n, double roughness);
double referenceLDMinRoughness(const EquirectImage& env);
// GGX importance-sampled estimate of the same LD: Hammersley h around n, l = reflect(−n, h), bilinear lookups,
// weights n·l. A different route (no texel geometry, no solid angles) for cross-checks.
glm::dvec3 monteCarloLD(const EquirectImage& env, const glm::dvec3& n, double roughness, uint32_t samples);

// ---------------------------------------------------------------------------------------------------------------
// Diffuse: irradiance and SH9
// ---------------------------------------------------------------------------------------------------------------

// E(n)/π = (1/π) ∫ L(l) max(0, n·l) dl, brute force over the whole sphere. Constant L gives L.
glm::dvec3 referenceIrradiance(const EquirectImage& env, const glm::dvec3& n);
std::vector<glm::dvec3> referenceIrradianceBatch(const EquirectImage& env, std::span<const glm::dvec3> normals);

using SH9 = std::array<glm::dvec3, 9>;  // RGB coefficients in the basis order below

// Real SH basis, order: Y00, Y1-1 (∝y), Y10 (∝z), Y11 (∝x), Y2-2 (∝xy), Y2-1 (∝yz), Y20 (∝3z²−1), Y21 (∝xz),
// Y22 (∝x²−y²); constants 1/(2√π) = 0.282095, √3/(2√π) = 0.488603, √15/(2√π) = 1.092548, √5/(4√π) = 0.315392,
// √15/(4√π) = 0.546274 (computed exactly). The polar axis of this set is z even though +Y is up: that is the
// project's stated convention, and the set is orthonormal either way.
std::array<double, 9> shBasis9(const glm::dvec3& d);
// Plain projection c_i = ∫ L(l) Y_i(l) dl.
SH9 projectSH9(const EquirectImage& env);
// Projection convolved with the clamped cosine (Ramamoorthi & Hanrahan 2001: Â0 = π, Â1 = 2π/3, Â2 = π/4) and
// divided by π, so that E(n)/π ≈ evalSH9(c, n). Constant L gives c0 = L / 0.282095, the rest 0.
SH9 referenceSH9(const EquirectImage& env);
glm::dvec3 evalSH9(const SH9& c, const glm::dvec3& n);

// ---------------------------------------------------------------------------------------------------------------
// Split-sum BRDF LUT
// ---------------------------------------------------------------------------------------------------------------

// (A, B) with ∫ f(l)(n·l) dl = F0·A + B for f = F·D·V, n = (0,0,1), v = (sqrt(1−NdotV²), 0, NdotV):
// A = ∫ (1 − Fc) D V (n·l) dl, B = ∫ Fc D V (n·l) dl, Fc = (1 − v·h)^5. GGX importance sampling of h
// (pdf of l = D(h)(n·h)/(4 v·h)) over a Hammersley set; the per-sample weight is V·(n·l)·4(v·h)/(n·h).
// NdotV is clamped to [1e-4, 1] and r to [0, 1]; r = 0 is exact (A + B = 1). Accuracy (measured against
// brdfLutQuadrature): max |error| in A or B over NdotV >= 0.1 is 4.5e-4 at 65536 samples, ~1.2e-3 at 16384 (the
// D-only importance sampling leaves high weights V·(n·l)·4(v·h)/(n·h) in the tails at grazing v); a few ms.
glm::dvec2 referenceBrdfLut(double NdotV, double roughness, uint32_t samples = 65536);
// The cross-check: a deterministic product quadrature directly over l (no sampling, no h Jacobian): spherical
// coordinates (ψ, φ) about the mirror direction, ψ = 2·atan(β·tan(πs/2)) with s on a midpoint grid so nodes crowd
// into the lobe (β = clamp(2α, 1e-3, 1)), integrand D·V·(n·l) evaluated from the definitions. Converged to ~1e-5
// at the default steps for r >= 0.02 and NdotV >= 0.05 (8× the steps moves it < 1e-5); about twice the
// sampler's time. Not below NdotV 0.05 at low roughness: there the lobe in l stretches along the horizon, far
// wider than β, and the grid misses it. Against referenceBrdfLutVisible with 2^18 samples, B came out 0.47 low
// at NdotV 0.004, r 0.027; 0.011 at NdotV 0.02, r 0.027; 0.03 at NdotV 0.004, r 0.1; < 1e-4 everywhere at
// r 0.3. Prefer it where a test needs the most accurate LUT value inside that range.
glm::dvec2 brdfLutQuadrature(double NdotV, double roughness, int psiSteps = 1024, int phiSteps = 256);
// size×size table at texel centres: element [j*size + i] is (A, B) for NdotV = (i+0.5)/size (x) and
// r = (j+0.5)/size (row j; the first row is the smallest roughness). Rows spread over threads.
// The same integrals by visible-normal importance sampling (Heitz 2018): bounded weights, so ~1e-4 with 16k
// samples everywhere, grazing n.v included, where sampling D alone needs far more. Cross-checked against
// brdfLutQuadrature in brdf_lut_test.cpp.
glm::dvec2 referenceBrdfLutVisible(double NdotV, double roughness, uint32_t samples = 16384);
std::vector<glm::dvec2> referenceBrdfLutVisibleTable(int size, uint32_t samples = 16384);
std::vector<glm::dvec2> referenceBrdfLutTable(int size, uint32_t samples = 65536);

// ---------------------------------------------------------------------------------------------------------------
// Sheen (KHR_materials_sheen; Estevez & Kulla 2017, "Production Friendly Microfacet Sheen BRDF")
// ---------------------------------------------------------------------------------------------------------------
// Project convention: sheen roughness r, α = max(r², kSheenMinAlpha) (the Enterprise PBR model's floor: below it
// the Λ fit is out of range and the directional albedo exceeds 1). Charlie D(h) = (2 + 1/α) sin^(1/α)θh / (2π)
// (normalised: ∫ D (n·h) dh = 1). Two visibilities, both containing the 1/(4 n·l n·v), f = D·V:
// Ashikhmin/Neubelt V = 1 / (4 (n·l + n·v − n·l n·v)); Estevez–Kulla V = 1 / ((1 + Λ(v) + Λ(l)) 4 n·l n·v), Λ from
// the published 5-parameter fit interpolated in (1 − α)², not clamped.

inline constexpr double kSheenMinAlpha = 0.07;
double sheenAlpha(double roughness);  // max(clamp(r, 0, 1)², kSheenMinAlpha)
double charlieD(double NdotH, double alpha);
double sheenVisibilityAshikhmin(double NdotV, double NdotL);
double sheenLambda(double cosTheta, double alpha);
double sheenVisibilityCharlie(double NdotV, double NdotL, double alpha);
// ∫ D(h)(n·l) dl over n·l > 0 with v = n (a 1-D integral about n, fine midpoint rule).
double sheenLobeIntegral(double alpha);

// Charlie-prefiltered radiance (split sum, n = v = r): LD(n) = ∫ L(l) D(h)(n·l) dl / ∫ D(h)(n·l) dl,
// h = normalize(n + l). Brute force over every texel of the image, each at its centre direction with its exact
// solid angle (no sampling). The lobe is ≥ 15° wide for every α ≥ 0.07 (a ring 60–90° from n at the floor), so
// texel-centre sums are exact to O(δ²) of the texel angle δ (sheen_test.cpp: its weight sum matches
// sheenLobeIntegral within 1e-4 at 256×128). ~15 ms per direction for a 1024×512 image.
std::vector<glm::dvec3> referenceSheenLDBatch(const EquirectImage& env, std::span<const glm::dvec3> normals,
                                              double roughness);
// Its denominator with D's constant: ≈ sheenLobeIntegral(α).
double referenceSheenLDWeightSum(const EquirectImage& env, const glm::dvec3& n, double roughness);
// The same LD by Charlie importance sampling (h from D(h)(n·h): sinθh = ξ^(α/(2α+1)), the glTF-IBL-Sampler's
// sampler), l = reflect(−n, h), bilinear lookups, weights n·l: a different route for cross-checks.
glm::dvec3 monteCarloSheenLD(const EquirectImage& env, const glm::dvec3& n, double roughness, uint32_t samples);

// The sheen LUT at (NdotV, r), n = (0,0,1), v = (sqrt(1 − NdotV²), 0, NdotV):
//   x = DFG = ∫ D V_Ashikhmin (n·l) dl (the split-sum scale of the Charlie-prefiltered radiance: no Fresnel),
//   y = E   = ∫ D V_Charlie (n·l) dl (the directional albedo used for albedo scaling of the base layer).
// A deterministic midpoint product rule in (cos θl, φl) with the definitions evaluated directly (V once per
// row). Measured against 4096×1024 steps: ≤ 1.0e-4 at 1024×64 (65536 nodes), 3.8e-4 at 512×32, worst at grazing
// n·v where the integrands crowd toward grazing l.
glm::dvec2 sheenLutQuadrature(double NdotV, double roughness, int thetaSteps = 2048, int phiSteps = 512);
// The cross-check, a different route: uniform-hemisphere Hammersley samples of l in double (weights 2π D V n·l,
// bounded for α ≥ 0.07); ~5e-3 at 16384 samples for grazing n·v, ~1e-4 elsewhere.
glm::dvec2 referenceSheenLut(double NdotV, double roughness, uint32_t samples = 65536);
// size×size table at texel centres like referenceBrdfLutVisibleTable ([j*size + i]: NdotV (i+0.5)/size,
// r (j+0.5)/size), by sheenLutQuadrature. Rows spread over threads. ~4 s for 128² at the defaults on 2 cores.
std::vector<glm::dvec2> referenceSheenLutTable(int size, int thetaSteps = 1024, int phiSteps = 64);

// ---------------------------------------------------------------------------------------------------------------
// Helpers for the GPU tests
// ---------------------------------------------------------------------------------------------------------------

double luminance(const glm::dvec3& rgb);  // Rec. 709: 0.2126 R + 0.7152 G + 0.0722 B
// sqrt(Σ (actual − expected)²) / sqrt(Σ expected²): one relative error for a whole set, robust to values near 0.
// NaN when the sizes differ or the sets are empty; 0 / +inf when all expected values are 0 (actual equal / not).
double relativeRmsError(std::span<const double> actual, std::span<const double> expected);
double relativeRmsError(std::span<const glm::dvec3> actual, std::span<const glm::dvec3> expected);  // per channel
// count uniformly distributed unit directions from a seed (own splitmix64, identical on every platform).
std::vector<glm::dvec3> randomUnitDirections(std::size_t count, uint64_t seed);
// body(0) .. body(count−1) on up to hardware_concurrency threads (dynamic scheduling). body must not throw.
void parallelFor(std::size_t count, const std::function<void(std::size_t)>& body);

}  // namespace prism::reference
