#include "gpu/environment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <system_error>

#include "config.h"
#include "core/log.h"
#include "ibl/bake.h"
#include "ibl/manifest.h"
#include "image/image.h"
#include "image/ktx2.h"
#include "image/pack.h"
#include "scene/procedural.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline_cache.h"

namespace prism::gpu {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Bump when the cache entry's meaning changes in a way the key below does not capture (e.g. a bake algorithm
// change without a config change): old entries are then simply never looked up again.
constexpr uint32_t kCacheVersion = 5;  // 2: the equirect is filtered by hand (one source image); 3: LUT from a
                                       // host sample table (its last bits differ); 4: float radiance pyramid;
                                       // 5: float cubes where the bake exceeds half floats (was clipped)
constexpr VkFormat kCubeFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

// What a bake's output depends on besides the source pixels: the manifest version, the resolved settings and
// the bake's tunables. Hashed into the cache key, so that changing any of them bakes again.
std::string bakeSignature(uint32_t specularSize) {
    char s[512];
    std::snprintf(s, sizeof s,
                  "prism-ibl-cache %u manifest %d spec %u irr %u lut %u/%u min %u irrsrc %u sh %u fis %u-%u bias %g "
                  "conv %g/%u/%g super %u bright %g/%u/%u/%u",
                  kCacheVersion, ibl::kManifestVersion, specularSize, config::kIrradianceSize, config::kBrdfLutSize,
                  config::kBrdfLutSamples, config::kSpecularMinSize, config::kIrradianceSourceSize,
                  config::kShSourceSize, config::kPrefilterBaseSamples, config::kPrefilterMaxSamples,
                  double(config::kFisLodBias), config::kConvolveTexelsPerLobe, config::kConvolveMinSourceSize,
                  config::kConvolveBudget, config::kRadianceSupersample, double(config::kBrightFactor),
                  config::kMaxBrightTexels, config::kBrightClusterGrid, config::kMaxBrightClusters);
    return s;
}

std::string cacheKey(uint64_t contentHash, const std::string& signature) {
    const uint64_t h = hash64(std::span(reinterpret_cast<const uint8_t*>(signature.data()), signature.size()),
                              contentHash);
    return hex64(h);
}

// "~/.cache/..." for messages when the path is under $HOME (shorter logs, same meaning).
std::string displayPath(const fs::path& p) {
    const char* home = std::getenv("HOME");
    const std::string s = p.string();
    if (home && *home) {
        const std::string h = home;
        if (s.size() > h.size() && s.compare(0, h.size(), h) == 0 && s[h.size()] == '/') return "~" + s.substr(h.size());
    }
    return s;
}

// A bake directory read for upload: the manifest and the KTX2 textures as stored (no float round trip when they
// are already half floats, the default).
struct BakeDir {
    ibl::Manifest manifest;
    image::Ktx2Texture specular, irradiance, lut;
};


Result<BakeDir> readBakeDir(const fs::path& manifestPath, bool cubes) {
    auto manifest = ibl::readManifest(manifestPath);
    if (!manifest) return std::move(manifest).takeError();
    BakeDir out;
    out.manifest = std::move(*manifest);
    const ibl::Manifest& m = out.manifest;
    if (cubes) {
        if (m.lutOnly || !m.specular || !m.irradiance)
            return fail("%s: has no specular/irradiance (a --lut-only bake)", manifestPath.c_str());
        auto spec = ibl::readManifestTexture(m.specular->file, m.specular->format, 6, m.specular->size,
                                             m.specular->mipCount, m.specular->hash);
        if (!spec) return std::move(spec).takeError();
        out.specular = std::move(*spec);
        if (m.specular->roughness.size() != m.specular->mipCount)
            return fail("%s: %zu roughness values for %u specular mips", manifestPath.c_str(),
                        m.specular->roughness.size(), m.specular->mipCount);
        auto irr = ibl::readManifestTexture(m.irradiance->file, m.irradiance->format, 6, m.irradiance->size, 1,
                                            m.irradiance->hash);
        if (!irr) return std::move(irr).takeError();
        out.irradiance = std::move(*irr);
    }
    auto lut = ibl::readManifestTexture(m.brdfLut.file, m.brdfLut.format, 1, m.brdfLut.size, 1, m.brdfLut.hash);
    if (!lut) return std::move(lut).takeError();
    out.lut = std::move(*lut);
    return out;
}

using image::kHalfMax;

// Saturated at kHalfMax (brighter texels, a sun, would turn to Inf, and Inf x 0 to NaN), after dividing by
// `scale` (radianceScale: a power of two, so exact).
uint16_t saturatedHalf(float v, float scale = 1.0f) { return image::floatToHalf(std::min(v / scale, kHalfMax)); }

std::vector<uint8_t> toHalfBytes(std::span<const float> values, float scale = 1.0f) {
    std::vector<uint8_t> out(values.size() * 2);
    if (scale == 1.0f) {
        image::floatsToHalvesSaturated(values.data(), values.size(), out.data());
        return out;
    }
    std::vector<float> scaled(values.begin(), values.end());
    for (float& v : scaled) v /= scale;
    image::floatsToHalvesSaturated(scaled.data(), scaled.size(), out.data());
    return out;
}

// The median of the brightest channel of a cube level's lit texels (RGBA floats): what most of the sky is.
float typicalRadiance(std::span<const float> rgba) {
    std::vector<float> lit;
    lit.reserve(rgba.size() / 4);
    for (size_t i = 0; i + 3 < rgba.size(); i += 4) {
        const float m = std::max({rgba[i], rgba[i + 1], rgba[i + 2]});
        if (m > 0.0f && std::isfinite(m)) lit.push_back(m);
    }
    if (lit.empty()) return 0.0f;
    std::nth_element(lit.begin(), lit.begin() + ptrdiff_t(lit.size() / 2), lit.end());
    return lit[lit.size() / 2];
}

// The power of two the cubes are divided by so that their largest finite value fits a half float: 1 unless the
// environment is brighter (an unclipped sun of 1e5-1e9). The shaders multiply it back with the intensity
// (frame.env.x), so that such a sun keeps its energy; the price is the precision of texels below 6e-5 x scale,
// which become subnormal halves. So the scale stops where the environment's typical (median) texel would fall
// below half float's smallest normal value: a single texel of 1e12 in a sky of 0.5 had divided that sky down to
// zeros (a black environment but for one texel). Brighter texels than 65504 x scale then saturate, said in a
// warning: the sky keeps its precision, the hot texel loses energy.
float radianceScale(float largest, float typical, const std::string& name) {
    if (!(largest > kHalfMax) || !std::isfinite(largest)) return 1.0f;
    const float needed = std::exp2(std::ceil(std::log2(largest / kHalfMax)));
    if (!(typical > 0.0f)) return needed;  // nothing but the bright texels: they keep their energy
    const float allowed = std::max(1.0f, std::exp2(std::floor(std::log2(typical / image::kHalfMinNormal))));
    if (needed <= allowed) return needed;
    PRISM_WARN("%s: its brightest texels (up to %.3g) are %.3g times its median (%.3g); above %.3g they saturate "
               "in the half-float cubes, so that the rest keeps its precision",
               name.c_str(), double(largest), double(largest / typical), double(typical),
               double(kHalfMax * allowed));
    return allowed;
}

// Level l of a stored cube as RGBA floats in KTX2 order (face, rows).
std::vector<float> floatLevel(const image::Ktx2Texture& t, uint32_t l) {
    std::vector<float> level;
    for (uint32_t f = 0; f < t.faces; ++f) {
        const image::Image rgba = image::convertChannels(image::textureImage(t, l, 0, f), 4);
        level.insert(level.end(), rgba.pixels.begin(), rgba.pixels.end());
    }
    return level;
}

float largestFinite(const image::Ktx2Texture& t) {
    if (t.format == kCubeFormat) return kHalfMax;  // stored as half floats: nothing above it
    ibl::CubeMips cube;
    float m = 0.0f;
    for (uint32_t l = 0; l < t.levelCount(); ++l) {
        cube.levels = {floatLevel(t, l)};
        m = std::max(m, cube.largestFinite());
    }
    return m;
}

// Levels of a stored cube as RGBA16F bytes in KTX2 order (level, face, rows), divided by `scale`: as stored when
// already RGBA16F (scale 1), else decoded and re-packed (rgba32f, rgb9e5 and b10g11r11 bakes).
std::vector<std::vector<uint8_t>> cubeLevels(image::Ktx2Texture& t, float scale) {
    if (t.format == kCubeFormat && scale == 1.0f) return std::move(t.levels);
    std::vector<std::vector<uint8_t>> out;
    for (uint32_t l = 0; l < t.levelCount(); ++l) out.push_back(toHalfBytes(floatLevel(t, l), scale));
    return out;
}

std::vector<std::vector<uint8_t>> cubeLevels(const ibl::CubeMips& cube, float scale) {
    std::vector<std::vector<uint8_t>> out;
    for (const auto& level : cube.levels) out.push_back(toHalfBytes(level, scale));
    return out;
}

constexpr VkImageUsageFlags kSampledUpload =
    VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

vk::Image uploadCube(vk::Context& ctx, uint32_t size, std::span<const std::vector<uint8_t>> levels, const char* name) {
    vk::ImageDesc desc;
    desc.format = kCubeFormat;
    desc.width = desc.height = size;
    desc.mipLevels = uint32_t(levels.size());
    desc.layers = 6;
    desc.cube = true;
    desc.usage = kSampledUpload;
    desc.name = name;
    vk::Image image(ctx, desc);
    vk::uploadImage(ctx, image, levels, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return image;
}

vk::Image uploadLut(vk::Context& ctx, uint32_t size, std::vector<uint8_t> bytes) {
    vk::ImageDesc desc;
    desc.format = ibl::kBrdfLutFormat;
    desc.width = desc.height = size;
    desc.usage = kSampledUpload;
    desc.name = "brdf lut";
    vk::Image image(ctx, desc);
    const std::vector<std::vector<uint8_t>> levels{std::move(bytes)};
    vk::uploadImage(ctx, image, levels, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return image;
}

void makeSamplers(vk::Context& ctx, GpuEnvironment& out) {
    vk::SamplerDesc cube;  // trilinear, clamp (seamless cube filtering is always on in Vulkan)
    cube.name = "environment cube";
    out.cubeSampler = vk::Sampler(ctx, cube);
    vk::SamplerDesc lut;
    lut.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    lut.maxLod = 0.0f;
    lut.name = "brdf lut";
    out.lutSampler = vk::Sampler(ctx, lut);
}

void uploadDir(vk::Context& ctx, BakeDir& d, GpuEnvironment& out, const std::string& name) {
    const float largest = std::max(largestFinite(d.specular), largestFinite(d.irradiance));
    out.radianceScale =
        radianceScale(largest, largest > kHalfMax ? typicalRadiance(floatLevel(d.specular, 0)) : 0.0f, name);
    const auto spec = cubeLevels(d.specular, out.radianceScale);
    out.specular = uploadCube(ctx, d.specular.width, spec, "environment specular");
    const auto irr = cubeLevels(d.irradiance, out.radianceScale);
    out.irradiance = uploadCube(ctx, d.irradiance.width, irr, "environment irradiance");
    out.brdfLut = uploadLut(ctx, d.lut.width, std::move(d.lut.levels[0]));
    out.roughness = d.manifest.specular->roughness;
    out.sh9 = d.manifest.irradiance->sh9;
}

void uploadBake(vk::Context& ctx, const ibl::BakeResult& r, GpuEnvironment& out, const std::string& name) {
    const float largest = std::max(r.specular.largestFinite(), r.irradiance.largestFinite());
    out.radianceScale =
        radianceScale(largest, largest > kHalfMax ? typicalRadiance(r.specular.levels.at(0)) : 0.0f, name);
    const auto spec = cubeLevels(r.specular, out.radianceScale);
    out.specular = uploadCube(ctx, r.specular.size, spec, "environment specular");
    const auto irr = cubeLevels(r.irradiance, out.radianceScale);
    out.irradiance = uploadCube(ctx, r.irradiance.size, irr, "environment irradiance");
    out.brdfLut = uploadLut(ctx, r.lutSize, toHalfBytes(r.lut));
    out.roughness = r.roughness;
    out.sh9 = r.sh9;
}

// Why a cache entry that exists has no manifest to read ("" when it has one or does not exist): a directory
// whose ibl.json was lost, or a file in its place. The cache replaces such an entry as it does a broken one;
// left there, prism-bake's writer refused to replace it ("exists and is not a bake directory"), so every render
// baked again and warned in prism-bake's words.
std::string entryWithoutManifest(const fs::path& entry) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(entry, ec);
    if (ec || !fs::exists(st) || fs::exists(entry / ibl::kManifestFile, ec)) return "";
    return entry.string() + (fs::is_directory(st) ? std::string(": has no ") + ibl::kManifestFile
                                                  : std::string(": is not a directory"));
}

// An entry this user may not read (another user's, a chmod 000): warned of, and then baked without the cache
// (its manifest had been called missing, and the write that followed refused the entry in prism-bake's words).
bool unreadableEntry(const fs::path& entry, const std::string& name) {
    std::error_code ec;
    if (fs::exists(entry / ibl::kManifestFile, ec) || !ec || ec == std::errc::no_such_file_or_directory ||
        ec == std::errc::not_a_directory || ec == std::errc::too_many_symbolic_link_levels)
        return false;  // readable, or damaged in a way the entry's rewrite mends
    PRISM_WARN("%s: cannot read the IBL cache entry %s: %s; baking without the cache", name.c_str(), entry.c_str(),
               ec.message().c_str());
    return true;
}

// Creates the cache's root for a write. A file system that refuses it (a cache directory of another user's, a
// read-only mount) is the reason to give, returned: left to the writer, the warning had said that the root "does
// not exist". Other failures (a file in the way) are left to the writer, whose checks name them.
std::string cannotCreateCacheRoot(const fs::path& root) {
    std::error_code ec;
    fs::create_directories(root, ec);
    if (ec == std::errc::permission_denied || ec == std::errc::operation_not_permitted ||
        ec == std::errc::read_only_file_system)
        return root.string() + ": cannot create the directory: " + ec.message();
    return "";
}

ibl::BakeSettings bakeSettings(const EnvironmentOptions& o) {
    ibl::BakeSettings s;  // defaults: the sizes the cache signature names
    s.progress = o.progress;
    return s;
}

// An equirect (from a file or generated) baked, or loaded from the cache entry keyed by `contentHash`.
// `name` is the source for messages, `info` the manifest's source fields.
// The equirect is only decoded (`produce`) when there is something to bake: a cache hit reads no source pixels.
Result<GpuEnvironment> bakeOrLoad(vk::Context& ctx, const std::function<Result<image::Image>(uint64_t& badPixels)>& produce,
                                  uint64_t contentHash, const std::string& name, ibl::BakeOutputInfo info,
                                  const EnvironmentOptions& options, const Clock::time_point start) {
    // As prism-bake says it; from the cache entry's record of the source too, so every run says it.
    const auto warnShape = [&](uint32_t w, uint32_t h) {
        if (std::string warning = ibl::equirectShapeWarning(name, w, h); !warning.empty())
            PRISM_WARN("%s", warning.c_str());
    };
    GpuEnvironment out;
    const fs::path cacheRoot = options.useCache ? environmentCacheDir(options) : fs::path();
    fs::path entry;
    if (!cacheRoot.empty()) {
        // The default specular size follows from the source's width, which its content hash already covers.
        entry = cacheRoot / cacheKey(contentHash, bakeSignature(0));
        // What killed bakes of any entry left (a hit writes nothing, so its own entry's sweep never comes).
        removeStaleTemporariesIn(cacheRoot, {".tmp-", ".old-"});
        std::error_code ec;
        if (unreadableEntry(entry, name)) entry.clear();
        std::string broken = entry.empty() ? "" : entryWithoutManifest(entry);
        if (!entry.empty() && fs::exists(entry / ibl::kManifestFile, ec)) {
            auto cached = readBakeDir(entry / ibl::kManifestFile, true);
            if (cached) {
                if (const auto& src = cached->manifest.source) {
                    warnShape(src->width, src->height);
                    if (src->badPixels)  // as decoding the source said it
                        PRISM_WARN("%s: %u bad pixels (%s)", name.c_str(), src->badPixels, image::kBadPixelRule);
                }
                uploadDir(ctx, *cached, out, name);
                out.fromCache = true;
                out.cacheEntry = entry;
                out.description = name + " (from the cache " + displayPath(entry) + ")";
                makeSamplers(ctx, out);
                out.loadMs = msSince(start);
                return out;
            }
            broken = cached.error();
        }
        if (!broken.empty()) {
            PRISM_WARN("%s: broken IBL cache entry (%s): baking again", name.c_str(), broken.c_str());
            fs::remove_all(entry, ec);  // the cache's own entry: rewritten whole below, whatever it held
        }
    }

    uint64_t badPixels = 0;
    auto equirect = produce(badPixels);
    if (!equirect) return std::move(equirect).takeError();
    info.sourceWidth = equirect->width;
    info.sourceBadPixels = badPixels;
    info.sourceHeight = equirect->height;
    warnShape(equirect->width, equirect->height);
    const auto bakeStart = Clock::now();
    auto baked = ibl::bake(ctx, *equirect, bakeSettings(options));
    if (!baked) return fail("%s: %s", name.c_str(), baked.error().c_str());
    out.bakeMs = msSince(bakeStart);
    char what[64];
    std::snprintf(what, sizeof what, "baked in %.0f ms", out.bakeMs);
    out.description = name + " (" + what + ")";
    if (const std::string why = entry.empty() ? "" : cannotCreateCacheRoot(cacheRoot); !why.empty()) {
        PRISM_WARN("%s: cannot write the IBL cache: %s", name.c_str(), why.c_str());
    } else if (!entry.empty()) {
        info.generator = "prism environment cache";
        info.specularSize = baked->specular.size;
        info.irradianceSize = baked->irradiance.size;
        info.lutSize = baked->lutSize;
        info.lutSamples = config::kBrdfLutSamples;
        // Half floats unless the bake holds more (a sun past 65504): the entry keeps what the upload keeps.
        info.format = baked->specular.largestFinite() > kHalfMax || baked->irradiance.largestFinite() > kHalfMax
                          ? ibl::CubeFormat::Rgba32f
                          : ibl::CubeFormat::Rgba16f;
        // The cache only saves time: failing to write it is a warning, never an error.
        if (auto written = ibl::writeBakeOutput(entry, *baked, info); !written) {
            PRISM_WARN("%s: cannot write the IBL cache: %s", name.c_str(), written.error().c_str());
        } else {
            out.cacheEntry = entry;
            out.description = name + " (" + what + ", cached in " + displayPath(entry) + ")";
        }
    }
    uploadBake(ctx, *baked, out, name);
    makeSamplers(ctx, out);
    out.loadMs = msSince(start);
    return out;
}

// The real BRDF LUT for environments that need no bake (Uniform): baked once with lutOnly and cached.
Result<vk::Image> brdfLut(vk::Context& ctx, const EnvironmentOptions& options, double& bakeMs, bool& fromCache) {
    const fs::path cacheRoot = options.useCache ? environmentCacheDir(options) : fs::path();
    fs::path entry;
    if (!cacheRoot.empty()) {
        entry = cacheRoot / ("brdf-lut-" + cacheKey(0, bakeSignature(0)));
        std::error_code ec;
        if (unreadableEntry(entry, "the BRDF LUT")) entry.clear();
        std::string broken = entry.empty() ? "" : entryWithoutManifest(entry);
        if (!entry.empty() && fs::exists(entry / ibl::kManifestFile, ec)) {
            auto cached = readBakeDir(entry / ibl::kManifestFile, false);
            if (cached && cached->manifest.lutOnly) {
                fromCache = true;
                return uploadLut(ctx, cached->lut.width, std::move(cached->lut.levels[0]));
            }
            broken = cached ? "not a --lut-only bake" : cached.error();
        }
        if (!broken.empty()) {
            PRISM_WARN("%s: broken BRDF LUT cache entry (%s): baking again", entry.c_str(), broken.c_str());
            fs::remove_all(entry, ec);  // the cache's own entry: rewritten whole below
        }
    }
    ibl::BakeSettings s = bakeSettings(options);
    s.lutOnly = true;
    const auto bakeStart = Clock::now();
    auto baked = ibl::bake(ctx, image::Image{}, s);
    if (!baked) return fail("BRDF LUT: %s", baked.error().c_str());
    bakeMs = msSince(bakeStart);
    if (const std::string why = entry.empty() ? "" : cannotCreateCacheRoot(cacheRoot); !why.empty()) {
        PRISM_WARN("cannot write the BRDF LUT cache: %s", why.c_str());
    } else if (!entry.empty()) {
        ibl::BakeOutputInfo info;
        info.generator = "prism environment cache";
        info.lutOnly = true;
        info.lutSize = baked->lutSize;
        info.lutSamples = config::kBrdfLutSamples;
        if (auto written = ibl::writeBakeOutput(entry, *baked, info); !written)
            PRISM_WARN("cannot write the BRDF LUT cache: %s", written.error().c_str());
    }
    return uploadLut(ctx, baked->lutSize, toHalfBytes(baked->lut));
}

Result<GpuEnvironment> loadUniform(vk::Context& ctx, const glm::vec3& radiance, const EnvironmentOptions& options,
                                   Clock::time_point start) {
    if (!std::isfinite(radiance.r + radiance.g + radiance.b) || glm::any(glm::lessThan(radiance, glm::vec3(0))))
        return fail("uniform environment: radiance (%g, %g, %g) must be finite and not negative", radiance.r,
                    radiance.g, radiance.b);
    GpuEnvironment out;
    // Constant radiance: every prefiltered texel and E/pi are the constant itself (both integrals are normalised
    // averages of L), so the cubes are filled directly: exact, and no bake. The smallest sizes the shaders handle.
    const uint32_t specSize = config::kUniformSpecularSize;
    const uint32_t mips = ibl::specularMipCount(specSize);
    const uint32_t irrSize = config::kUniformIrradianceSize;
    out.radianceScale = radianceScale(std::max({radiance.r, radiance.g, radiance.b}), 0.0f, "uniform environment");
    const float scale = out.radianceScale;
    const uint16_t texel[4] = {saturatedHalf(radiance.r, scale), saturatedHalf(radiance.g, scale),
                               saturatedHalf(radiance.b, scale), saturatedHalf(1.0f)};
    auto fill = [&](uint32_t n) {
        std::vector<uint8_t> bytes(size_t(6) * n * n * sizeof texel);
        for (size_t i = 0; i < bytes.size(); i += sizeof texel) std::memcpy(bytes.data() + i, texel, sizeof texel);
        return bytes;
    };
    std::vector<std::vector<uint8_t>> spec;
    for (uint32_t m = 0; m < mips; ++m) {
        spec.push_back(fill(std::max(1u, specSize >> m)));
        out.roughness.push_back(ibl::mipRoughness(m, mips));
    }
    out.specular = uploadCube(ctx, specSize, spec, "environment specular");
    const std::vector<std::vector<uint8_t>> irr{fill(irrSize)};
    out.irradiance = uploadCube(ctx, irrSize, irr, "environment irradiance");
    // E/pi = L = c0 * Y00 with Y00 = 0.282095; the other bands vanish.
    out.sh9 = {};
    for (int c = 0; c < 3; ++c) out.sh9[0][size_t(c)] = radiance[c] / 0.282095f;
    auto lut = brdfLut(ctx, options, out.bakeMs, out.fromCache);
    if (!lut) return std::move(lut).takeError();
    out.brdfLut = std::move(*lut);
    char d[96];
    std::snprintf(d, sizeof d, "uniform (%g, %g, %g)", radiance.r, radiance.g, radiance.b);
    out.description = d;
    makeSamplers(ctx, out);
    out.loadMs = msSince(start);
    return out;
}

}  // namespace

fs::path environmentCacheDir(const EnvironmentOptions& options) {
    if (!options.cacheDir.empty()) return options.cacheDir;
    const fs::path root = vk::resolveCacheDir({});
    return root.empty() ? fs::path() : root / "ibl";
}

Result<GpuEnvironment> loadEnvironment(vk::Context& ctx, const scene::Environment& env,
                                       const EnvironmentOptions& options) {
    const auto start = Clock::now();
    switch (env.source) {
        case scene::EnvironmentSource::Uniform: return loadUniform(ctx, env.uniform, options, start);

        case scene::EnvironmentSource::Ibl: {
            // The ibl.json file or its directory.
            std::error_code ec;
            if (!fs::exists(env.file, ec)) return fail("%s: no such file or directory", env.file.c_str());
            const fs::path manifest = fs::is_directory(env.file, ec) ? env.file / ibl::kManifestFile : env.file;
            auto d = readBakeDir(manifest, true);
            if (!d) return std::move(d).takeError();
            GpuEnvironment out;
            uploadDir(ctx, *d, out, env.file.string());
            out.description = env.file.string() + " (prism-bake output)";
            makeSamplers(ctx, out);
            out.loadMs = msSince(start);
            return out;
        }

        case scene::EnvironmentSource::Hdr: {
            auto bytes = readFile(env.file);
            if (!bytes) return std::move(bytes).takeError();
            const uint64_t hash = hash64(*bytes);
            const std::string name = env.file.string();
            auto decode = [&](uint64_t& badPixels) -> Result<image::Image> {
                auto loaded = image::decodeImage(*bytes, name);
                if (!loaded) return std::move(loaded).takeError();
                badPixels = loaded->badPixels;
                // The same input rules as prism-bake (tools/bake/environment.h), except that cube maps are its job.
                if (loaded->format == image::FileFormat::Png || loaded->format == image::FileFormat::Jpeg)
                    return fail("%s: a %s is display-referred, not radiance: give an .hdr or .exr equirect",
                                name.c_str(), image::formatName(loaded->format));
                if (loaded->format == image::FileFormat::Ktx2)
                    return fail("%s: a KTX2 environment: bake it with prism-bake and use the output as an \"ibl\" "
                                "environment", name.c_str());
                if (loaded->image.width < 8 || loaded->image.height < 4)
                    return fail("%s: %ux%u is too small for an environment (at least 8x4)", name.c_str(),
                                loaded->image.width, loaded->image.height);
                if (loaded->image.channels < 3) return image::convertChannels(loaded->image, 3);
                return std::move(loaded->image);
            };
            ibl::BakeOutputInfo info;
            info.sourceFile = env.file.filename().string();
            info.sourceHash = hex64(hash);
            info.sourceKind = "equirect";
            return bakeOrLoad(ctx, decode, hash, name, info, options, start);
        }

        case scene::EnvironmentSource::Procedural: {
            // Generated each time (a few ms for 512x256) and keyed by its pixels: a change of the studio's design
            // is a new cache entry, never a stale one.
            const image::Image img = scene::studioEnvironment();
            const uint64_t hash =
                hash64(std::span(reinterpret_cast<const uint8_t*>(img.pixels.data()), img.pixels.size() * sizeof(float)),
                       uint64_t(img.width) << 32 | img.height);
            ibl::BakeOutputInfo info;
            info.sourceFile = "procedural studio";
            info.sourceHash = hex64(hash);
            info.sourceKind = "equirect";
            return bakeOrLoad(ctx, [&](uint64_t&) -> Result<image::Image> { return img; }, hash, "procedural studio", info,
                              options, start);
        }
    }
    return fail("environment: unknown source %u", uint32_t(env.source));
}

}  // namespace prism::gpu
