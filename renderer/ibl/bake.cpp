#include "ibl/bake.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <future>
#include <map>

#include "config.h"
#include "core/huge_pages.h"
#include "ibl/sheen.h"
#include "shader/embedded.h"
#include "shared/ibl.h"
#include "shared/sheen.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism::ibl {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Reduced modulo 360 (exactly, in double) before the float radians: those of a large angle lose the angle.
float rotationRadians(float degrees) { return float(std::fmod(double(degrees), 360.0) * kPi / 180.0); }

bool isPow2(uint32_t v) { return v && !(v & (v - 1)); }

// The passes' pipelines, created concurrently (on lavapipe each costs 20-50 ms of SPIR-V -> NIR translation;
// LLVM compiles at the first dispatch, from Mesa's disk cache when warm) while the host prepares the bake's inputs: start() launches them, finish() collects them. The destructor waits for any still
// running, so that an early return never leaves a thread using the context.
struct Pipelines {
    vk::Pipeline equirect, downsample, prefilter, convolve, sh, lut;
    vk::Pipeline sheenPrefilter, sheenUpsample, sheenLut;  // only with BakeSettings::sheen

    using Future = std::future<Result<vk::Pipeline>>;
    std::vector<std::pair<vk::Pipeline*, Future>> pending;

    void start(vk::Context& ctx, bool lutOnly, bool sheen) {
        auto make = [&](vk::Pipeline& dst, const char* name) {
            pending.emplace_back(&dst, std::async(std::launch::async, [&ctx, name] {
                return vk::createComputePipeline(ctx, shader::embedded(name), name);
            }));
        };
        make(lut, "ibl/brdf_lut.comp");
        if (sheen) make(sheenLut, "ibl/sheen_lut.comp");
        if (sheen && !lutOnly) {
            make(sheenPrefilter, "ibl/sheen_prefilter.comp");
            make(sheenUpsample, "ibl/sheen_upsample.comp");
        }
        if (!lutOnly) {
            make(equirect, "ibl/equirect_to_cube.comp");
            make(downsample, "ibl/downsample.comp");
            make(prefilter, "ibl/prefilter.comp");
            make(convolve, "ibl/convolve.comp");
            make(sh, "ibl/sh_project.comp");
        }
    }
    Status finish() {
        Status status;
        for (auto& [dst, future] : pending) {  // every future is waited for, also after an error
            auto r = future.get();
            if (!r && status) status = std::move(r).takeError();
            if (r) *dst = std::move(*r);
        }
        pending.clear();
        return status;
    }
    ~Pipelines() { (void)finish(); }
};

// Hammersley point i of n (x offset by half a cell, as in shaders/lib/sampling.glsl).
void hammersley(uint32_t i, uint32_t n, double& x, double& y) {
    x = (i + 0.5) / n;
    uint32_t bits = i;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    y = bits * 2.3283064365386963e-10;
}

// The prefilter's sample table for one mip: GGX-sampled l around n = v = (0, 0, 1) with the radiance LOD of
// filtered importance sampling. pdf(l) = D(h) (n.h) / (4 v.h) = D / 4 since v.h = n.h when v = n.
std::vector<gpu::vec4> prefilterSamples(float roughness, uint32_t count, uint32_t baseSize, uint32_t radianceLevels) {
    const double alpha = double(roughness) * roughness, a2 = alpha * alpha;
    const double texelSolidAngle = 4.0 * kPi / (6.0 * double(baseSize) * baseSize);
    std::vector<gpu::vec4> out;
    for (uint32_t i = 0; i < count; ++i) {
        double u, v;
        hammersley(i, count, u, v);
        const double cosT = std::sqrt((1.0 - v) / (1.0 + (a2 - 1.0) * v));
        const double sinT = std::sqrt(std::max(0.0, 1.0 - cosT * cosT));
        const double phi = 2.0 * kPi * u;
        const double hx = sinT * std::cos(phi), hy = sinT * std::sin(phi), hz = cosT;
        const double lx = 2.0 * hz * hx, ly = 2.0 * hz * hy, lz = 2.0 * hz * hz - 1.0;  // reflect(-n, h)
        if (lz <= 0.0) continue;
        const double d = hz * hz * (a2 - 1.0) + 1.0;
        const double D = a2 / (kPi * d * d);
        const double pdf = D / 4.0;
        const double sampleSolidAngle = 1.0 / (double(count) * pdf);
        double lod = 0.5 * std::log2(sampleSolidAngle / texelSolidAngle) + config::kFisLodBias;
        lod = std::clamp(lod, 0.0, double(radianceLevels - 1));
        out.push_back({float(lx), float(ly), float(lz), float(lod)});
    }
    return out;
}

// The BRDF LUT's sample table (see BrdfLutParams in shared/ibl.h): the texel-independent part of visible-normal
// sampling for each Hammersley point.
std::vector<gpu::vec4> brdfLutSamples(uint32_t count) {
    std::vector<gpu::vec4> out(count);
    for (uint32_t i = 0; i < count; ++i) {
        double u, w;
        hammersley(i, count, u, w);
        const double r = std::sqrt(u), phi = 2.0 * kPi * w;
        const double p1 = r * std::cos(phi);
        out[i] = {float(p1), float(r * std::sin(phi)), float(std::sqrt(std::max(0.0, 1.0 - p1 * p1))), 0.0f};
    }
    return out;
}

// How a specular mip is made. Brute-force convolution is exact up to its source level, so it is used wherever
// a source level fine enough for the lobe (texels <= lobe width / kConvolveTexelsPerLobe) fits the budget;
// the sharp mips use filtered importance sampling.
struct MipPlan {
    MipMethod method = MipMethod::Copy;
    uint32_t sourceSize = 0;  // convolve: face size of the radiance level summed over
};

MipPlan planMip(uint32_t m, uint32_t count, uint32_t baseSize) {
    if (m == 0) return {};
    const double alpha = std::pow(mipRoughness(m, count), 2.0);
    const double lobe = 2.0 * alpha;  // ~ half-width of the GGX lobe in l, radians
    const double wantTexel = lobe / config::kConvolveTexelsPerLobe;
    uint32_t src = config::kConvolveMinSourceSize;
    while (src < baseSize && (kPi / 2) / src > wantTexel) src *= 2;
    const uint32_t out = baseSize >> m;
    const double cost = 36.0 * double(out) * out * double(src) * src;
    if (src <= baseSize && cost <= config::kConvolveBudget) return {MipMethod::Convolve, src};
    return {MipMethod::FilteredImportance, 0};
}

// Integral of D(h) (n.l) dl over the upper hemisphere when v = n. With h drawn from D(h)(n.h) (the GGX
// sampler), pdf(l) = D / 4, so the integral is 4 E[max(0, n.l)] with n.l = 2 (n.h)^2 - 1: a 1-D integral of a
// bounded function of the sampler's uniform variable, done by the midpoint rule.
double ggxLobeIntegral(double alpha) {
    const double a2 = alpha * alpha;
    constexpr int kSteps = 1 << 16;
    double sum = 0;
    for (int i = 0; i < kSteps; ++i) {
        const double xi = (i + 0.5) / kSteps;
        const double cos2 = (1.0 - xi) / (1.0 + (a2 - 1.0) * xi);
        sum += std::max(0.0, 2.0 * cos2 - 1.0);
    }
    return 4.0 * sum / kSteps;
}

// Splits the environment into its brightest texels (at most config::kMaxBrightTexels, each above
// config::kBrightFactor x the mean luminance), merged into clusters, and the rest: in `rgba` (the RGBA32F copy
// of the environment that the GPU reads) those texels get alpha 0. `rgba` is only written, never read, because
// it may be write-combined staging memory.
std::vector<gpu::BrightTexel> splitBright(const image::Image& env, float* rgba, float rotationRad) {
    const uint32_t w = env.width, h = env.height, nc = env.channels;
    const float* px = env.pixels.data();
    auto lum = [&](size_t i) { return 0.2126f * px[nc * i] + 0.7152f * px[nc * i + 1] + 0.0722f * px[nc * i + 2]; };
    auto rowSolidAngle = [&](uint32_t j) {
        return (2.0 * kPi / w) * (std::cos(kPi * j / h) - std::cos(kPi * (j + 1) / h));
    };
    double mean = 0;
    for (uint32_t j = 0; j < h; ++j) {
        double row = 0;
        for (uint32_t i = 0; i < w; ++i) row += lum(size_t(j) * w + i);
        mean += row * rowSolidAngle(j);
    }
    mean /= 4.0 * kPi;
    const float threshold = float(mean * config::kBrightFactor);
    std::vector<uint32_t> candidates;
    for (uint32_t k = 0; k < w * h; ++k)
        if (lum(k) > threshold) candidates.push_back(k);
    // Brightest first; ties by index so that the choice is deterministic.
    std::sort(candidates.begin(), candidates.end(), [&](uint32_t a, uint32_t b) {
        return lum(a) != lum(b) ? lum(a) > lum(b) : a < b;
    });
    if (candidates.size() > config::kMaxBrightTexels) candidates.resize(config::kMaxBrightTexels);
    std::vector<gpu::BrightTexel> out;
    const double c = std::cos(rotationRad), s = std::sin(rotationRad);
    // Texels are merged into clusters on a cube grid of config::kBrightClusterGrid cells per face edge: a
    // cluster keeps the total L dOmega per channel, the total solid angle and the luminance-weighted mean
    // direction, which is exact to second order in the cell size (1.4 degrees at 64; the sharpest lobe, r = 0.2,
    // is ~4.6 degrees wide).
    struct Cluster {
        double lo[3] = {0, 0, 0}, dir[3] = {0, 0, 0};
        double omega = 0, energy = 0;
        std::vector<uint32_t> texels;
    };
    std::map<uint32_t, Cluster> clusters;
    const uint32_t grid = config::kBrightClusterGrid;
    for (uint32_t k : candidates) {
        const uint32_t i = k % w, j = k / w;
        // Texel centre direction by the equirect convention, then into world space: the passes look up the
        // environment at R d, so a texel at e is seen from d = R^T e.
        const double u = (i + 0.5) / w, v = (j + 0.5) / h;
        const double phi = (u - 0.5) * 2.0 * kPi, theta = v * kPi;
        const double ex = std::sin(theta) * std::cos(phi), ey = std::cos(theta), ez = std::sin(theta) * std::sin(phi);
        const double d[3] = {c * ex - s * ez, ey, s * ex + c * ez};
        const double ax = std::abs(d[0]), ay = std::abs(d[1]), az = std::abs(d[2]);
        const int axis = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
        const double ma = std::max({ax, ay, az});
        const double a = d[(axis + 1) % 3] / ma, b = d[(axis + 2) % 3] / ma;
        const uint32_t face = uint32_t(axis * 2 + (d[axis] < 0));
        const uint32_t ci = std::min(grid - 1, uint32_t((a + 1) * 0.5 * grid));
        const uint32_t cj = std::min(grid - 1, uint32_t((b + 1) * 0.5 * grid));
        Cluster& cl = clusters[(face * grid + cj) * grid + ci];
        const double omega = rowSolidAngle(j), l = lum(k);
        for (int ch = 0; ch < 3; ++ch) {
            cl.lo[ch] += px[nc * size_t(k) + size_t(ch)] * omega;
            cl.dir[ch] += d[ch] * l * omega;
        }
        rgba[4 * size_t(k) + 3] = 0.0f;
        cl.omega += omega;
        cl.energy += l * omega;
        cl.texels.push_back(k);
    }
    // Too many clusters (a bright sky rather than a few lamps): the weakest go back into the environment.
    std::vector<Cluster*> order;
    for (auto& [key, cl] : clusters) order.push_back(&cl);
    std::stable_sort(order.begin(), order.end(), [](const Cluster* a, const Cluster* b) { return a->energy > b->energy; });
    for (size_t i = config::kMaxBrightClusters; i < order.size(); ++i) {
        for (uint32_t k : order[i]->texels)
            rgba[4 * size_t(k) + 3] = 1.0f;
        order[i]->omega = 0;
    }
    for (auto& [key, cl] : clusters) {
        if (cl.omega == 0) continue;
        const double len = std::sqrt(cl.dir[0] * cl.dir[0] + cl.dir[1] * cl.dir[1] + cl.dir[2] * cl.dir[2]);
        gpu::BrightTexel b;
        b.direction = {float(cl.dir[0] / len), float(cl.dir[1] / len), float(cl.dir[2] / len), float(cl.omega)};
        b.radiance = {float(cl.lo[0] / cl.omega), float(cl.lo[1] / cl.omega), float(cl.lo[2] / cl.omega), 0.0f};
        out.push_back(b);
    }
    return out;
}

uint32_t ceilDiv(uint32_t n, uint32_t d) { return (n + d - 1) / d; }
uint32_t groups(uint32_t n) { return ceilDiv(n, PRISM_IBL_GROUP); }
// Groups of the convolve pass over a cube of n x n faces: 1-D, each invocation computing
// PRISM_IBL_CONVOLVE_BLOCK consecutive texels. (The sheen prefilter keeps 8x8 tiles of one texel each: its
// lobe's pow is skipped by a branch only while a group's texels are close together, and blocked it took 2.3x
// as long.)
uint32_t blockGroups(uint32_t n) {
    return ceilDiv(6 * n * n, PRISM_IBL_GROUP * PRISM_IBL_GROUP * PRISM_IBL_CONVOLVE_BLOCK);
}

// Barrier helpers for the pass chain (all in one command buffer).
void toGeneral(VkCommandBuffer cmd, const vk::Image& img) {
    vk::imageBarrier(cmd, img, {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE,
                                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT});
}
// Compute writes before later compute reads, and before later writes to the same texels (the LUT's slices).
void writesToReads(VkCommandBuffer cmd) {
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT |
                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

}  // namespace

float CubeMips::largestFinite() const {
    float m = 0.0f;
    for (const auto& level : levels)
        for (float v : level)
            if (std::isfinite(v)) m = std::max(m, v);
    return m;
}

const char* methodName(MipMethod method) {
    switch (method) {
        case MipMethod::Copy: return "environment";
        case MipMethod::FilteredImportance: return "filtered importance sampling";
        case MipMethod::Convolve: return "convolution";
    }
    return "?";
}

uint32_t defaultSpecularSize(uint32_t equirectWidth) {
    const double quarter = std::max(1.0, equirectWidth / 4.0);
    const uint32_t p = 1u << uint32_t(std::lround(std::log2(quarter)));
    return std::clamp(p, config::kSpecularMinSize, 2048u);
}

uint32_t specularMipCount(uint32_t size) {
    uint32_t count = 1;
    while ((size >> count) >= config::kSpecularMinSize) ++count;
    return count;
}

float mipRoughness(uint32_t m, uint32_t count) { return count > 1 ? float(m) / float(count - 1) : 0.0f; }

float sheenAlpha(float roughness) {
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    return std::max(r * r, kSheenMinAlpha);
}

std::string equirectShapeWarning(const std::string& name, uint32_t width, uint32_t height) {
    if (width == 2 * height) return {};
    return name + ": " + std::to_string(width) + "x" + std::to_string(height) +
           " is not a 2:1 equirect; baking it stretched to 2:1";
}

Status validateSettings(const BakeSettings& s) {
    if (s.specularSize && (!isPow2(s.specularSize) || s.specularSize < config::kSpecularMinSize ||
                           s.specularSize > config::kSpecularMaxSize))
        return fail("--size %u: must be a power of two from %u to %u", s.specularSize, config::kSpecularMinSize,
                    config::kSpecularMaxSize);
    if (s.irradianceSize && (!isPow2(s.irradianceSize) || s.irradianceSize > 512))
        return fail("irradiance size %u: must be a power of two up to 512", s.irradianceSize);
    if (s.lutSize && (s.lutSize < 2 || s.lutSize > 4096))
        return fail("LUT size %u: must be from 2 to 4096", s.lutSize);
    if (s.lutSamples > (1u << 20)) return fail("LUT samples %u: at most %u", s.lutSamples, 1u << 20);
    if (!std::isfinite(s.rotationDegrees)) return fail("rotation: not a finite number");
    return {};
}

Result<BakeResult> bake(vk::Context& ctx, const image::Image& env, const BakeSettings& s) {
    PRISM_TRY(validateSettings(s));
    auto report = [&](const char* stage, float done) {
        if (s.progress) s.progress(stage, done);
    };
    BakeResult out;
    out.lutSize = s.lutSize ? s.lutSize : config::kBrdfLutSize;
    const uint32_t lutSamples = s.lutSamples ? s.lutSamples : config::kBrdfLutSamples;

    if (!s.lutOnly) {
        if (env.empty() || env.width < 2 || env.height < 1)
            return fail("environment of %ux%u pixels is too small to bake", env.width, env.height);
        if (env.channels < 3) return fail("environment must have RGB channels (has %u)", env.channels);
    }
    report("pipelines", 0);
    Pipelines P;
    P.start(ctx, s.lutOnly, s.sheen);

    vk::GpuTimer timer(ctx);
    const VkImageUsageFlags storageRead = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

    // --- Resources ---
    const uint32_t size = s.specularSize ? s.specularSize : defaultSpecularSize(env.width);
    const uint32_t specMips = specularMipCount(size);
    const uint32_t radianceLevels = vk::fullMipCount(size, size);
    const uint32_t irrSize = s.irradianceSize ? s.irradianceSize : config::kIrradianceSize;
    const uint32_t irrSrc = std::min(size, config::kIrradianceSourceSize);
    const uint32_t shSrc = std::min(size, config::kShSourceSize);
    const uint32_t shTexels = 6 * shSrc * shSrc;
    const uint32_t shGroups = ceilDiv(shTexels + config::kMaxBrightClusters, PRISM_IBL_SH_GROUP);

    vk::Image source, radiance, specular, irradiance;
    vk::Buffer sourceStaging, bright;  // the equirect, written in place, copied in the submission
    vk::Sampler cubeSampler;
    vk::Buffer sampleBuffers, shPartials;
    std::vector<uint32_t> sampleOffsets;
    if (!s.lutOnly) {
        // The equirect as RGBA32F, written straight into the staging buffer (on a CPU device every fresh page
        // costs a fault, so no intermediate copies), alpha 0 marking the bright texels.
        const size_t texels = size_t(env.width) * env.height;
        sourceStaging = vk::Buffer(ctx, {texels * 4 * sizeof(float), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                         vk::MemoryUsage::Upload, "ibl equirect staging"});
        float* const rgba = static_cast<float*>(sourceStaging.mapped());
        for (size_t i = 0; i < texels; ++i) {
            const float* p = &env.pixels[i * env.channels];
            for (uint32_t c = 0; c < 3; ++c) rgba[i * 4 + c] = p[c];
            rgba[i * 4 + 3] = 1.0f;
        }

        const auto brightTexels = splitBright(env, rgba, rotationRadians(s.rotationDegrees));
        out.brightTexels = uint32_t(brightTexels.size());
        source = vk::Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, env.width, env.height, 1, 1, false,
                                 VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                 "ibl equirect"});
        bright = vk::Buffer(ctx, {std::max<size_t>(1, brightTexels.size()) * sizeof(gpu::BrightTexel),
                                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::Upload, "ibl bright texels"});
        if (!brightTexels.empty())
            std::memcpy(bright.mapped(), brightTexels.data(), brightTexels.size() * sizeof(gpu::BrightTexel));

        radiance = vk::Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, size, size, radianceLevels, 6, true,
                                   VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                   "ibl radiance pyramid"});
        specular = vk::Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, size, size, specMips, 6, true,
                                   VK_SAMPLE_COUNT_1_BIT, storageRead, "ibl specular"});
        irradiance = vk::Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, irrSize, irrSize, 1, 6, true,
                                     VK_SAMPLE_COUNT_1_BIT, storageRead, "ibl irradiance"});
        cubeSampler = vk::Sampler(ctx, {VK_FILTER_LINEAR, VK_SAMPLER_MIPMAP_MODE_LINEAR,
                                        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, 1.0f, VK_LOD_CLAMP_NONE, "ibl cube"});

        // One UBO slice of samples per specular mip >= 1 (offsets aligned for dynamic binding ranges).
        const VkDeviceSize align = ctx.properties().limits.minUniformBufferOffsetAlignment;
        const VkDeviceSize slice = ((sizeof(gpu::vec4) * PRISM_IBL_MAX_SAMPLES + align - 1) / align) * align;
        std::vector<uint8_t> table(slice * std::max(1u, specMips), 0);
        out.samplesPerMip.assign(specMips, 0);
        sampleOffsets.assign(specMips, 0);
        out.methods.assign(specMips, MipMethod::Copy);
        out.convolveSourceSize.assign(specMips, 0);
        for (uint32_t m = 1; m < specMips; ++m) {
            const MipPlan plan = planMip(m, specMips, size);
            out.methods[m] = plan.method;
            out.convolveSourceSize[m] = plan.sourceSize;
            if (plan.method != MipMethod::FilteredImportance) continue;
            const uint32_t n = std::min(config::kPrefilterMaxSamples, config::kPrefilterBaseSamples << (m - 1));
            auto samples = prefilterSamples(mipRoughness(m, specMips), n, size, radianceLevels);
            out.samplesPerMip[m] = uint32_t(samples.size());
            out.prefilterSamples += uint32_t(samples.size());
            sampleOffsets[m] = uint32_t(slice * m);
            std::memcpy(table.data() + slice * m, samples.data(), samples.size() * sizeof(gpu::vec4));
        }
        sampleBuffers = vk::Buffer(ctx, {table.size(), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUsage::Upload,
                                         "ibl prefilter samples"});
        std::memcpy(sampleBuffers.mapped(), table.data(), table.size());
        shPartials = vk::Buffer(ctx, {VkDeviceSize(shGroups) * 9 * sizeof(gpu::vec4),
                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::Readback, "ibl sh partials"});
    }
    vk::Image lut(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, out.lutSize, out.lutSize, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                        storageRead, "ibl brdf lut"});
    // The LUT's samples go in uniform buffer slices of PRISM_IBL_MAX_SAMPLES (a uniform index into a UBO is the
    // cheapest load on lavapipe: a storage buffer made the pass 40% slower), one dispatch per slice.
    auto lutTable = brdfLutSamples(lutSamples);
    const uint32_t lutSlices = ceilDiv(lutSamples, PRISM_IBL_MAX_SAMPLES);
    lutTable.resize(size_t(lutSlices) * PRISM_IBL_MAX_SAMPLES);  // every slice binds a whole table
    vk::Buffer lutSampleBuffer(ctx, {lutTable.size() * sizeof(gpu::vec4), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                     vk::MemoryUsage::Upload, "ibl brdf lut samples"});
    std::memcpy(lutSampleBuffer.mapped(), lutTable.data(), lutTable.size() * sizeof(gpu::vec4));

    // Sheen: the cube (same size and mips as specular), its compute levels, the LUT and its quadrature nodes.
    vk::Image sheenCube, sheenLut;
    std::vector<vk::Image> sheenLevels, sheenBrightLevels;  // per compute level: rest and bright parts
    std::vector<sheen::MipPlan> sheenPlans;
    vk::Buffer sheenNodes;
    if (s.sheen) {
        sheenLut = vk::Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, out.lutSize, out.lutSize, 1, 1, false,
                                   VK_SAMPLE_COUNT_1_BIT, storageRead, "ibl sheen lut"});
        const auto nodes = sheen::lutNodes();
        sheenNodes = vk::Buffer(ctx, {nodes.size() * sizeof(gpu::vec4), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                      vk::MemoryUsage::Upload, "ibl sheen lut nodes"});
        std::memcpy(sheenNodes.mapped(), nodes.data(), nodes.size() * sizeof(gpu::vec4));
        if (!s.lutOnly) {
            uint32_t levels = 0;
            sheenPlans = sheen::planMips(size, specMips, &levels);
            sheenCube = vk::Image(ctx, {VK_FORMAT_R32G32B32A32_SFLOAT, size, size, specMips, 6, true,
                                        VK_SAMPLE_COUNT_1_BIT, storageRead, "ibl sheen"});
            const uint32_t brightSize = std::min(size, sheen::kBrightSize);
            for (uint32_t i = 0; i < levels; ++i) {
                sheenLevels.emplace_back(ctx, vk::ImageDesc{VK_FORMAT_R32G32B32A32_SFLOAT, sheen::kRestSize,
                                                            sheen::kRestSize, 1, 6, true, VK_SAMPLE_COUNT_1_BIT,
                                                            VK_IMAGE_USAGE_STORAGE_BIT, "ibl sheen rest level"});
                sheenBrightLevels.emplace_back(ctx, vk::ImageDesc{VK_FORMAT_R32G32B32A32_SFLOAT, brightSize,
                                                                  brightSize, 1, 6, true, VK_SAMPLE_COUNT_1_BIT,
                                                                  VK_IMAGE_USAGE_STORAGE_BIT, "ibl sheen bright level"});
            }
        }
    }

    // Every result goes back in the same submission, into one buffer: (image, level) -> offset.
    struct Readback {
        const vk::Image* image;
        uint32_t level;
        VkDeviceSize offset;
    };
    std::vector<Readback> readbacks;
    VkDeviceSize readbackBytes = 0;
    auto addReadback = [&](const vk::Image& img, uint32_t level) {
        readbacks.push_back({&img, level, readbackBytes});
        readbackBytes += vk::imageLevelBytes(img, level);
    };
    addReadback(lut, 0);
    if (s.sheen) {
        addReadback(sheenLut, 0);
        if (!s.lutOnly)
            for (uint32_t m = 0; m < specMips; ++m) addReadback(sheenCube, m);
    }
    if (!s.lutOnly) {
        for (uint32_t m = 0; m < specMips; ++m) addReadback(specular, m);
        addReadback(irradiance, 0);
    }
    vk::Buffer results;  // made once the equirect is freed (below)
    auto texels = [&](const vk::Image& img, uint32_t level) {
        const auto r = std::find_if(readbacks.begin(), readbacks.end(),
                                    [&](const Readback& x) { return x.image == &img && x.level == level; });
        const auto* f = reinterpret_cast<const float*>(static_cast<const uint8_t*>(results.mapped()) + r->offset);
        return std::span<const float>(f, vk::imageLevelBytes(img, level) / sizeof(float));
    };
    auto copyOf = [](std::span<const float> t) { return core::hugePageCopy(t); };  // 8 MB at 1k: ~20 ms of faults else

    PRISM_TRY(P.finish());

    // --- Passes: the equirect's upload and resampling into the cube, then the rest ---
    // Two submissions, so that the equirect's staging buffer and GPU image (RGBA32F: 2 x 537 MB for an 8192x4096
    // map) are freed before the results' readback buffer is made: the bake's peak memory is that much lower (on
    // lavapipe device memory is host memory).
    report("baking", 0.1f);
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        toGeneral(cmd, lut);
        if (!s.lutOnly) {
            timer.begin(cmd, "upload");
            vk::recordImageUpload(cmd, sourceStaging, 0, source, 1, VK_IMAGE_LAYOUT_GENERAL,
                                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
            timer.end(cmd);
            toGeneral(cmd, radiance);
            toGeneral(cmd, specular);
            toGeneral(cmd, irradiance);

            timer.begin(cmd, "equirect to cube");
            P.equirect.bind(cmd);
            vk::Descriptors(P.equirect)
                .image(0, source.view(), VK_IMAGE_LAYOUT_GENERAL)
                .image(1, radiance.levelView(0), VK_IMAGE_LAYOUT_GENERAL)
                .image(2, specular.levelView(0), VK_IMAGE_LAYOUT_GENERAL)
                .push(cmd);
            const uint32_t perTexel = (env.width + 4 * size - 1) / (4 * size);  // source texels per cube texel
            const uint32_t k = std::clamp(config::kRadianceSupersample * perTexel, 1u, 16u);
            P.equirect.pushConstants(cmd, gpu::EquirectToCubeParams{size, k, rotationRadians(s.rotationDegrees),
                                                                    std::clamp(perTexel, 1u, 16u)});
            vkCmdDispatch(cmd, groups(size), groups(size), 6);
            timer.end(cmd);
        }
    });
    source = vk::Image();
    sourceStaging = vk::Buffer();
    results = vk::Buffer(ctx, {readbackBytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback,
                               "ibl results readback"});
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        writesToReads(cmd);  // the first submission's cube levels 0
        if (!s.lutOnly) {
            timer.begin(cmd, "radiance mips");
            P.downsample.bind(cmd);
            for (uint32_t m = 1; m < radianceLevels; ++m) {
                writesToReads(cmd);
                vk::Descriptors(P.downsample)
                    .image(0, radiance.levelView(m - 1), VK_IMAGE_LAYOUT_GENERAL)
                    .image(1, radiance.levelView(m), VK_IMAGE_LAYOUT_GENERAL)
                    .push(cmd);
                const uint32_t dst = std::max(1u, size >> m);
                P.downsample.pushConstants(cmd, gpu::DownsampleParams{dst, 0, 0, 0});
                vkCmdDispatch(cmd, groups(dst), groups(dst), 6);
            }
            timer.end(cmd);
            writesToReads(cmd);

            timer.begin(cmd, "specular fis");
            P.prefilter.bind(cmd);
            for (uint32_t m = 1; m < specMips; ++m) {
                if (out.methods[m] != MipMethod::FilteredImportance) continue;
                const uint32_t n = size >> m;
                vk::Descriptors(P.prefilter)
                    .image(0, radiance.view(), VK_IMAGE_LAYOUT_GENERAL, cubeSampler.handle())
                    .image(1, specular.levelView(m), VK_IMAGE_LAYOUT_GENERAL)
                    .buffer(2, sampleBuffers, sampleOffsets[m], sizeof(gpu::vec4) * PRISM_IBL_MAX_SAMPLES)
                    .buffer(3, bright)
                    .push(cmd);
                const float r = mipRoughness(m, specMips);
                P.prefilter.pushConstants(cmd, gpu::PrefilterParams{n, out.samplesPerMip[m], out.brightTexels, r * r,
                                                                    float(ggxLobeIntegral(double(r) * r)), 0, 0, 0});
                vkCmdDispatch(cmd, groups(ceilDiv(n, PRISM_IBL_PREFILTER_BLOCK)), groups(n), 6);
            }
            timer.end(cmd);

            auto convolve = [&](const vk::Image& dst, uint32_t level, uint32_t outSize, uint32_t srcSize, float alpha) {
                vk::Descriptors(P.convolve)
                    .image(0, radiance.levelView(uint32_t(std::countr_zero(size / srcSize))), VK_IMAGE_LAYOUT_GENERAL)
                    .image(1, dst.levelView(level), VK_IMAGE_LAYOUT_GENERAL)
                    .buffer(2, bright)
                    .push(cmd);
                P.convolve.pushConstants(cmd, gpu::ConvolveParams{outSize, srcSize, alpha, out.brightTexels, 0, 0, 0, 0});
                vkCmdDispatch(cmd, blockGroups(outSize), 1, 1);
            };
            timer.begin(cmd, "specular convolve");
            P.convolve.bind(cmd);
            for (uint32_t m = 1; m < specMips; ++m) {
                if (out.methods[m] != MipMethod::Convolve) continue;
                const float r = mipRoughness(m, specMips);
                convolve(specular, m, size >> m, out.convolveSourceSize[m], r * r);
            }
            timer.end(cmd);

            timer.begin(cmd, "irradiance");
            convolve(irradiance, 0, irrSize, irrSrc, -1.0f);
            timer.end(cmd);

            timer.begin(cmd, "sh9");
            P.sh.bind(cmd);
            vk::Descriptors(P.sh)
                .image(0, radiance.levelView(uint32_t(std::countr_zero(size / shSrc))), VK_IMAGE_LAYOUT_GENERAL)
                .buffer(1, shPartials)
                .buffer(2, bright)
                .push(cmd);
            P.sh.pushConstants(cmd, gpu::ShParams{shSrc, shTexels, out.brightTexels, 0});
            vkCmdDispatch(cmd, shGroups, 1, 1);
            timer.end(cmd);
        }
        if (s.sheen && !s.lutOnly) {
            timer.begin(cmd, "sheen prefilter");
            for (auto& level : sheenLevels) toGeneral(cmd, level);
            for (auto& level : sheenBrightLevels) toGeneral(cmd, level);
            toGeneral(cmd, sheenCube);
            P.sheenPrefilter.bind(cmd);
            // Compute levels first (one per distinct alpha of the upsampled mips), then the mips made directly.
            std::vector<bool> done(sheenLevels.size(), false);
            for (uint32_t m = 0; m < specMips; ++m) {
                const sheen::MipPlan& plan = sheenPlans[m];
                const bool upsampled = plan.computeLevel >= 0;
                if (upsampled && done[size_t(plan.computeLevel)]) continue;
                const vk::Image& dst = upsampled ? sheenLevels[size_t(plan.computeLevel)] : sheenCube;
                vk::Descriptors(P.sheenPrefilter)
                    .image(0, radiance.levelView(uint32_t(std::countr_zero(size / plan.sourceSize))),
                           VK_IMAGE_LAYOUT_GENERAL)
                    .image(1, dst.levelView(upsampled ? 0 : m), VK_IMAGE_LAYOUT_GENERAL)
                    .buffer(2, bright)
                    .push(cmd);
                // An upsampled mip: a rest level without the bright texels, and a finer level of them alone.
                const float k = 0.5f / plan.alpha, inv = float(1.0 / sheen::kernelIntegral(double(k)));
                P.sheenPrefilter.pushConstants(
                    cmd, gpu::SheenPrefilterParams{plan.computeSize, plan.sourceSize, k,
                                                   upsampled ? 0u : out.brightTexels, inv, 0, 0, 0});
                vkCmdDispatch(cmd, groups(plan.computeSize), groups(plan.computeSize), 6);
                if (upsampled) {
                    const vk::Image& b = sheenBrightLevels[size_t(plan.computeLevel)];
                    const uint32_t bn = b.width();
                    vk::Descriptors(P.sheenPrefilter)
                        .image(0, radiance.levelView(0), VK_IMAGE_LAYOUT_GENERAL)  // unused: srcSize 0
                        .image(1, b.levelView(0), VK_IMAGE_LAYOUT_GENERAL)
                        .buffer(2, bright)
                        .push(cmd);
                    P.sheenPrefilter.pushConstants(
                        cmd, gpu::SheenPrefilterParams{bn, 0, k, out.brightTexels, inv, 0, 0, 0});
                    vkCmdDispatch(cmd, groups(bn), groups(bn), 6);
                }
                if (upsampled) done[size_t(plan.computeLevel)] = true;
            }
            if (!sheenLevels.empty()) {
                writesToReads(cmd);
                P.sheenUpsample.bind(cmd);
                for (uint32_t m = 0; m < specMips; ++m) {
                    const sheen::MipPlan& plan = sheenPlans[m];
                    if (plan.computeLevel < 0) continue;
                    const uint32_t n = std::max(1u, size >> m);
                    const vk::Image& b = sheenBrightLevels[size_t(plan.computeLevel)];
                    vk::Descriptors(P.sheenUpsample)
                        .image(0, sheenLevels[size_t(plan.computeLevel)].levelView(0), VK_IMAGE_LAYOUT_GENERAL)
                        .image(1, sheenCube.levelView(m), VK_IMAGE_LAYOUT_GENERAL)
                        .image(2, b.levelView(0), VK_IMAGE_LAYOUT_GENERAL)
                        .push(cmd);
                    P.sheenUpsample.pushConstants(cmd, gpu::SheenUpsampleParams{n, plan.computeSize, b.width(), 0});
                    vkCmdDispatch(cmd, groups(n), groups(n), 6);
                }
            }
            timer.end(cmd);
        }
        if (s.sheen) {
            timer.begin(cmd, "sheen lut");
            toGeneral(cmd, sheenLut);
            P.sheenLut.bind(cmd);
            vk::Descriptors(P.sheenLut)
                .image(0, sheenLut.view(), VK_IMAGE_LAYOUT_GENERAL)
                .buffer(1, sheenNodes)
                .push(cmd);
            P.sheenLut.pushConstants(cmd, gpu::SheenLutParams{out.lutSize, kSheenMinAlpha, 0, 0});
            vkCmdDispatch(cmd, groups(out.lutSize), groups(out.lutSize), 1);
            timer.end(cmd);
        }
        timer.begin(cmd, "brdf lut");
        P.lut.bind(cmd);
        for (uint32_t slice = 0; slice < lutSlices; ++slice) {
            constexpr VkDeviceSize kSliceBytes = sizeof(gpu::vec4) * PRISM_IBL_MAX_SAMPLES;
            if (slice > 0) writesToReads(cmd);  // each slice adds to the texels the last one wrote
            vk::Descriptors(P.lut)
                .image(0, lut.view(), VK_IMAGE_LAYOUT_GENERAL)
                .buffer(1, lutSampleBuffer, slice * kSliceBytes, kSliceBytes)
                .push(cmd);
            const uint32_t count = std::min<uint32_t>(lutSamples - slice * PRISM_IBL_MAX_SAMPLES, PRISM_IBL_MAX_SAMPLES);
            P.lut.pushConstants(cmd, gpu::BrdfLutParams{out.lutSize, count, lutSamples, slice});
            vkCmdDispatch(cmd, groups(ceilDiv(out.lutSize, PRISM_IBL_LUT_BLOCK)), groups(out.lutSize), 1);
        }
        timer.end(cmd);
        vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                          VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_HOST_READ_BIT);
        for (size_t i = 0; i < readbacks.size(); ++i)  // each image once (its levels are listed together)
            if (i == 0 || readbacks[i].image != readbacks[i - 1].image)
                vk::imageBarrier(cmd, *readbacks[i].image,
                                 {VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                                  VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
        timer.begin(cmd, "readback");
        for (const Readback& r : readbacks)
            vk::recordImageReadback(cmd, *r.image, r.level, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, results, r.offset);
        timer.end(cmd);
        vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    });
    out.gpuTimes = timer.results();

    // --- Read back ---
    report("reading back", 0.9f);
    {
        const auto lutTexels = texels(lut, 0);
        out.lut.resize(size_t(out.lutSize) * out.lutSize * 2);
        for (size_t i = 0; i < out.lut.size() / 2; ++i) {
            out.lut[2 * i] = lutTexels[4 * i];
            out.lut[2 * i + 1] = lutTexels[4 * i + 1];
        }
    }
    if (s.sheen) {
        const auto sheenTexels = texels(sheenLut, 0);
        out.sheenLutSize = out.lutSize;
        out.sheenLut.resize(size_t(out.lutSize) * out.lutSize * 2);
        for (size_t i = 0; i < out.sheenLut.size() / 2; ++i) {
            out.sheenLut[2 * i] = sheenTexels[4 * i];
            out.sheenLut[2 * i + 1] = sheenTexels[4 * i + 1];
        }
        if (!s.lutOnly) {
            out.sheen.size = size;
            for (uint32_t m = 0; m < specMips; ++m) {
                out.sheen.levels.push_back(copyOf(texels(sheenCube, m)));
                out.sheenRoughness.push_back(sheenPlans[m].roughness);
                out.sheenAlphas.push_back(sheenPlans[m].alpha);
                out.sheenComputeSize.push_back(sheenPlans[m].computeSize);
                out.sheenSourceSize.push_back(sheenPlans[m].sourceSize);
            }
        }
    }
    if (!s.lutOnly) {
        out.specular.size = size;
        for (uint32_t m = 0; m < specMips; ++m) {
            out.specular.levels.push_back(copyOf(texels(specular, m)));
            out.roughness.push_back(mipRoughness(m, specMips));
        }
        out.irradiance.size = irrSize;
        out.irradiance.levels.push_back(copyOf(texels(irradiance, 0)));

        // Sum the per-group partials in double, then apply the clamped-cosine convolution (Ramamoorthi &
        // Hanrahan 2001: A0 = pi, A1 = 2pi/3, A2 = pi/4) and the 1/pi of E/pi.
        const auto* partials = static_cast<const gpu::vec4*>(shPartials.mapped());
        const double band[9] = {1.0, 2.0 / 3, 2.0 / 3, 2.0 / 3, 0.25, 0.25, 0.25, 0.25, 0.25};
        for (uint32_t i = 0; i < 9; ++i) {
            double sum[3] = {0, 0, 0};
            for (uint32_t g = 0; g < shGroups; ++g)
                for (int c = 0; c < 3; ++c) sum[c] += partials[g * 9 + i][c];
            for (int c = 0; c < 3; ++c) out.sh9[i][size_t(c)] = float(sum[c] * band[i]);
        }
    }
    report("done", 1.0f);
    return out;
}

}  // namespace prism::ibl
