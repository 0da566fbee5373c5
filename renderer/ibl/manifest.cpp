#include "ibl/manifest.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>

#include "core/files.h"
#include "core/json_duplicate_keys.h"
#include "core/json_errors.h"
#include "core/log.h"
#include "core/temp_paths.h"
#include "ibl/preview.h"
#include "image/image.h"
#include "image/ktx2.h"
#include "image/pack.h"
#include "shared/sheen.h"

namespace prism::ibl {

using Json = nlohmann::ordered_json;  // insertion order: the file reads top-down like the schema

const char* cubeFormatName(CubeFormat f) {
    switch (f) {
        case CubeFormat::Rgba16f: return "rgba16f";
        case CubeFormat::Rgba32f: return "rgba32f";
        case CubeFormat::Rgb9e5: return "rgb9e5";
        case CubeFormat::B10g11r11: return "b10g11r11";
    }
    return "?";
}

std::optional<CubeFormat> parseCubeFormat(std::string_view name) {
    for (CubeFormat f : {CubeFormat::Rgba16f, CubeFormat::Rgba32f, CubeFormat::Rgb9e5, CubeFormat::B10g11r11})
        if (name == cubeFormatName(f)) return f;
    return std::nullopt;
}

float cubeFormatMax(CubeFormat f) {
    switch (f) {
        case CubeFormat::Rgba16f: return image::kHalfMax;
        case CubeFormat::Rgba32f: return std::numeric_limits<float>::max();
        case CubeFormat::Rgb9e5: return image::kRgb9e5Max;
        case CubeFormat::B10g11r11: return image::kUf10Max;  // blue's; red and green hold up to kUf11Max
    }
    return 0.0f;
}

VkFormat vkFormat(CubeFormat f) {
    switch (f) {
        case CubeFormat::Rgba16f: return VK_FORMAT_R16G16B16A16_SFLOAT;
        case CubeFormat::Rgba32f: return VK_FORMAT_R32G32B32A32_SFLOAT;
        case CubeFormat::Rgb9e5: return VK_FORMAT_E5B9G9R9_UFLOAT_PACK32;
        case CubeFormat::B10g11r11: return VK_FORMAT_B10G11R11_UFLOAT_PACK32;
    }
    return VK_FORMAT_UNDEFINED;
}

namespace {

// The shortest decimal that reads back as the same float: ibl.json shows 0.2, not 0.20000000298023224, and
// float(parsed) == the baked value exactly.
double shortest(float v) {
    if (!std::isfinite(v)) return 0.0;
    char buf[32];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    *end = 0;
    return std::strtod(buf, nullptr);
}

// "+X -X +Y -Y +Z -Z" face order, with the Vulkan spec's table (sc, tc, ma) per face.
Json conventions() {
    Json c;
    c["coordinates"] = "right-handed, +Y up";
    c["equirect"] = "direction d -> u = 0.5 + atan2(d.z, d.x) / (2 pi), v = acos(d.y) / pi; v = 0 is the first "
                    "(top) row, u = 0 the first column";
    c["rotation"] = "cube(d) = equirect(Ry(settings.rotationDegrees) d), Ry(t): x' = cos(t) x + sin(t) z, "
                    "z' = -sin(t) x + cos(t) z";
    c["cubeFaces"] = "layers +X, -X, +Y, -Y, +Z, -Z (KTX2 and Vulkan order); texel (s, t) of a face, s to the "
                     "right, t down, row 0 at the top, maps to the direction of the Vulkan spec's cube map table "
                     "(sc, tc, ma): +X (-z, -y, +x), -X (+z, -y, -x), +Y (+x, +z, +y), -Y (+x, -z, -y), "
                     "+Z (+x, -y, +z), -Z (-x, -y, -z), s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2";
    c["specular"] = "GGX-prefiltered radiance, split sum with n = v = r; mip m is for perceptual roughness "
                    "specular.roughness[m] (alpha = roughness^2); mip 0 is the environment (roughness 0)";
    c["irradiance"] = "texels hold E(n) / pi, the cosine-weighted mean radiance about n (Lambertian albedo 1)";
    c["brdfLut"] = "x = n.v, y = roughness, both at texel centres (i + 0.5) / size; row 0 is the first "
                   "roughness; R = A (scale on F0), G = B (bias): specular = F0 * A + B (times F90 = 1); glTF 2.0 "
                   "BRDF: GGX D, height-correlated Smith V, Schlick F, alpha = roughness^2; A + B is the "
                   "directional albedo";
    c["sh9"] = "real SH basis in the order Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), Y2-1 (yz), "
               "Y20 (3z^2 - 1), Y21 (xz), Y22 (x^2 - y^2), constants 0.282095, 0.488603, 1.092548, 0.315392, "
               "0.546274; the coefficients include the clamped-cosine convolution and 1/pi, so that "
               "E(n) / pi = sum_i c_i Y_i(n); [[r, g, b] x 9]";
    return c;
}

Json floats(const std::vector<float>& v) {
    Json a = Json::array();
    for (float f : v) a.push_back(shortest(f));
    return a;
}

// Pretty-printed like dump(2), except that arrays of plain values stay on one line: the roughness list and
// each SH9 triple read as rows, not as a column of numbers.
void pretty(std::string& out, const Json& j, int indent) {
    const std::string pad(size_t(indent) + 2, ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        bool first = true;
        for (auto it = j.begin(); it != j.end(); ++it) {
            out += first ? "" : ",\n";
            first = false;
            out += pad + Json(it.key()).dump() + ": ";
            pretty(out, it.value(), indent + 2);
        }
        out += "\n" + std::string(size_t(indent), ' ') + "}";
    } else if (j.is_array() && !j.empty()) {
        const bool flat = std::all_of(j.begin(), j.end(), [](const Json& e) { return e.is_primitive(); });
        out += flat ? "[" : "[\n";
        for (size_t i = 0; i < j.size(); ++i) {
            if (i) out += flat ? ", " : ",\n";
            if (!flat) out += pad;
            pretty(out, j[i], indent + 2);
        }
        out += flat ? "]" : "\n" + std::string(size_t(indent), ' ') + "]";
    } else {
        out += j.dump();
    }
}

// Added to "conventions" only in a sheen bake (other manifests keep their bytes).
void sheenConventions(Json& c, bool cube) {
    if (cube)
        c["sheen"] = "Charlie-prefiltered radiance for KHR_materials_sheen, split sum with n = v = r: LD(n) = "
                     "integral of L(l) D(h) (n.l) dl / integral of D(h) (n.l) dl, Charlie D(h) = (2 + 1/alpha) "
                     "sin(theta_h)^(1/alpha) / (2 pi); mip m is for sheen roughness sheen.roughness[m] (the "
                     "specular chain's mapping), alpha = sheen.alpha[m] = max(roughness^2, 0.07); every mip is "
                     "filtered (the Charlie lobe is never a delta)";
    c["sheenLut"] = "x = n.v, y = sheen roughness, both at texel centres (i + 0.5) / size; row 0 is the first "
                    "roughness; alpha = max(roughness^2, 0.07); R = integral of D V (n.l) dl with Ashikhmin's V = "
                    "1 / (4 (n.l + n.v - n.l n.v)): sheen = sheenColor * sheen cube * R; G = E, the same integral "
                    "with the Estevez-Kulla V = 1 / ((1 + Lambda(v) + Lambda(l)) 4 n.l n.v): the directional "
                    "albedo, base layer scaled by 1 - max3(sheenColor) * E(n.v)";
}

// `hashes`: hex64(hash64) of each written texture, by file name (readManifestTexture checks them).
Json manifestJson(const BakeResult& r, const BakeOutputInfo& info, bool exrWritten, double writeMs,
                  const std::map<std::string, std::string>& hashes) {
    auto hashOf = [&](const char* file) { return hashes.at(file); };
    const char* formatName = image::formatName(vkFormat(info.format));
    Json j;
    j["version"] = kManifestVersion;
    j["generator"] = info.generator;
    if (info.lutOnly) {
        j["source"] = nullptr;
    } else {
        j["source"] = {{"file", info.sourceFile},
                       {"hash", info.sourceHash},
                       {"width", info.sourceWidth},
                       {"height", info.sourceHeight},
                       {"kind", info.sourceKind}};
        // Only when there were any, so that the manifest of a clean input is as before. The environment cache
        // reads it back to give the warning a fresh bake gave (a cache hit had said nothing of them).
        if (info.sourceBadPixels) j["source"]["badPixels"] = info.sourceBadPixels;
    }
    j["conventions"] = conventions();
    if (info.sheen) sheenConventions(j["conventions"], !info.lutOnly);
    if (!info.lutOnly) {
        Json samples = Json::array();
        for (uint32_t n : r.samplesPerMip) samples.push_back(n);
        j["specular"] = {{"file", kSpecularFile},
                         {"hash", hashOf(kSpecularFile)},
                         {"format", formatName},
                         {"size", r.specular.size},
                         {"mipCount", r.specular.levels.size()},
                         {"roughness", floats(r.roughness)},
                         {"samplesPerMip", samples}};
        if (r.methods.size() == r.specular.levels.size()) {
            Json methods = Json::array();
            for (MipMethod m : r.methods) methods.push_back(methodName(m));
            j["specular"]["methods"] = methods;  // informative: how each mip was made
        }
        Json sh = Json::array();
        for (const auto& c : r.sh9) sh.push_back({shortest(c[0]), shortest(c[1]), shortest(c[2])});
        j["irradiance"] = {{"file", kIrradianceFile},
                           {"hash", hashOf(kIrradianceFile)},
                           {"format", formatName},
                           {"size", r.irradiance.size},
                           {"sh9", sh}};
    }
    j["brdfLut"] = {{"file", kBrdfLutFile},
                    {"hash", hashOf(kBrdfLutFile)},
                    {"format", image::formatName(kBrdfLutFormat)},
                    {"size", r.lutSize},
                    {"samples", info.lutSamples}};
    if (info.sheen) {
        if (!info.lutOnly) {
            Json compute = Json::array(), source = Json::array();
            for (uint32_t n : r.sheenComputeSize) compute.push_back(n);
            for (uint32_t n : r.sheenSourceSize) source.push_back(n);
            j["sheen"] = {{"file", kSheenFile},
                          {"hash", hashOf(kSheenFile)},
                          {"format", formatName},
                          {"size", r.sheen.size},
                          {"mipCount", r.sheen.levels.size()},
                          {"roughness", floats(r.sheenRoughness)},
                          {"alpha", floats(r.sheenAlphas)},
                          {"computeSize", compute},   // informative: < size means upsampled from that face size
                          {"sourceSize", source}};    // informative: radiance level convolved
        }
        j["sheenLut"] = {{"file", kSheenLutFile},
                         {"hash", hashOf(kSheenLutFile)},
                         {"format", image::formatName(kSheenLutFormat)},
                         {"size", r.sheenLutSize},
                         {"quadrature", std::to_string(PRISM_SHEEN_LUT_THETA) + " Gauss-Legendre x " +
                                            std::to_string(PRISM_SHEEN_LUT_PHI) + " midpoint nodes"}};
    }
    if (exrWritten) {
        Json e = {{"brdfLut", "exr/brdf_lut.exr"}};
        if (!info.lutOnly) {
            e["specular"] = "exr/specular_m{mip}_f{face}.exr";
            e["irradiance"] = "exr/irradiance_f{face}.exr";
        }
        if (info.sheen) {
            if (!info.lutOnly) e["sheen"] = "exr/sheen_m{mip}_f{face}.exr";
            e["sheenLut"] = "exr/sheen_lut.exr";
        }
        j["exr"] = e;
    }
    j["settings"] = {{"specularSize", info.specularSize},
                     {"irradianceSize", info.irradianceSize},
                     {"lutSize", info.lutSize},
                     {"lutSamples", info.lutSamples},
                     {"rotationDegrees", shortest(info.rotationDegrees)},
                     {"format", cubeFormatName(info.format)},
                     {"lutOnly", info.lutOnly},
                     {"prefilterSamples", r.prefilterSamples}};
    if (info.sheen) j["settings"]["sheen"] = true;
    // Last, so that dropping it leaves a deterministic document.
    Json gpu = Json::object();
    for (const vk::PassTime& t : r.gpuTimes) gpu[t.name] = t.ms;
    j["timings"] = {{"gpuMs", gpu}, {"wallMs", info.wallMs}, {"writeMs", writeMs}};
    return j;
}

// Face f of level m as an RGBA image.
image::Image faceImage(const CubeMips& cube, uint32_t m, uint32_t face) {
    const uint32_t n = cube.levelSize(m);
    image::Image img(n, n, 4);
    const size_t texels = size_t(n) * n;
    std::memcpy(img.pixels.data(), cube.levels[m].data() + texels * 4 * face, texels * 4 * sizeof(float));
    return img;
}

Status checkCube(const CubeMips& cube, const char* what) {
    if (cube.size == 0 || cube.levels.empty()) return fail("%s: the bake result has no %s cube", what, what);
    for (uint32_t m = 0; m < cube.levels.size(); ++m) {
        const size_t n = cube.levelSize(m);
        if (cube.levels[m].size() != 6 * n * n * 4)
            return fail("%s: level %u holds %zu floats, expected %zu", what, m, cube.levels[m].size(), 6 * n * n * 4);
    }
    return {};
}

Status writeCube(const fs::path& path, const CubeMips& cube, VkFormat format, const std::string& writer) {
    auto texture = image::buildTexture(format, 0, 6, cube.size, cube.size, 4, cube.levels, path.string());
    if (!texture) return std::move(texture).takeError();
    texture->keyValues = {{"KTXwriter", writer}};
    return image::writeKtx2(path, *texture);
}

image::Image pairImage(uint32_t size, const std::vector<float>& pairs, uint32_t channels) {
    image::Image img(size, size, channels);
    for (size_t i = 0; i < size_t(size) * size; ++i) {
        img.pixels[i * channels] = pairs[2 * i];
        img.pixels[i * channels + 1] = pairs[2 * i + 1];
    }
    return img;
}
image::Image lutImage(const BakeResult& r, uint32_t channels) { return pairImage(r.lutSize, r.lut, channels); }

Status writeExrs(const fs::path& dir, const BakeResult& r, bool lutOnly, bool sheen) {
    std::error_code ec;
    fs::create_directory(dir, ec);
    if (ec) return fail("%s: cannot create directory: %s", dir.c_str(), ec.message().c_str());
    const image::ExrOptions opt{.half = false};
    auto rgb = [](const image::Image& rgba) { return image::convertChannels(rgba, 3); };
    if (!lutOnly) {
        for (uint32_t m = 0; m < r.specular.levels.size(); ++m)
            for (uint32_t f = 0; f < 6; ++f)
                PRISM_TRY(image::writeExr(dir / ("specular_m" + std::to_string(m) + "_f" + std::to_string(f) + ".exr"),
                                          rgb(faceImage(r.specular, m, f)), opt));
        for (uint32_t f = 0; f < 6; ++f)
            PRISM_TRY(image::writeExr(dir / ("irradiance_f" + std::to_string(f) + ".exr"),
                                      rgb(faceImage(r.irradiance, 0, f)), opt));
    }
    if (sheen) {
        if (!lutOnly)
            for (uint32_t m = 0; m < r.sheen.levels.size(); ++m)
                for (uint32_t f = 0; f < 6; ++f)
                    PRISM_TRY(image::writeExr(dir / ("sheen_m" + std::to_string(m) + "_f" + std::to_string(f) + ".exr"),
                                              rgb(faceImage(r.sheen, m, f)), opt));
        PRISM_TRY(image::writeExr(dir / "sheen_lut.exr", pairImage(r.sheenLutSize, r.sheenLut, 3), opt));
    }
    // RGB with B = 0: a two-channel EXR would read as luminance + alpha in viewers.
    return image::writeExr(dir / "brdf_lut.exr", lutImage(r, 3), opt);
}

fs::path withoutTrailingSlash(const fs::path& dir) {
    fs::path d = dir.lexically_normal();
    if (d.filename().empty() && d.has_parent_path()) d = d.parent_path();
    return d;
}

// Swaps two directories in one step where the file system can (Linux renameat2 RENAME_EXCHANGE), so that a
// reader of `b` sees the old directory or the new one and never neither; false where it cannot.
bool exchange(const fs::path& a, const fs::path& b) {
    return renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
}

// Whether `manifest` reads as a manifest this project writes (prism-bake's or the renderer's cache): a JSON
// object with a numeric "version" and a "generator" that names prism. Only such a directory is replaced whole.
bool isPrismManifest(const fs::path& manifest) {
    auto bytes = readFile(manifest);
    if (!bytes) return false;
    const Json j = Json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (!j.is_object()) return false;
    const auto v = j.find("version"), g = j.find("generator");
    return v != j.end() && v->is_number_integer() && g != j.end() && g->is_string() &&
           g->get<std::string>().find("prism") != std::string::npos;
}

// The first entry of an earlier bake directory that no bake writes (a user's notes.txt, a sub-folder), or empty:
// replacing the directory whole would delete it. A bake writes the manifest, the KTX2 products, exr/ with its
// EXRs and a preview PNG of any name.
std::string foreignEntry(const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        const bool file = e.is_regular_file(ec) && !e.is_symlink(ec);
        if (file && (name == kManifestFile || name == kSpecularFile || name == kIrradianceFile ||
                     name == kBrdfLutFile || name == kSheenFile || name == kSheenLutFile || e.path().extension() == ".png"))
            continue;
        if (name == "exr" && e.is_directory(ec) && !e.is_symlink(ec)) {
            for (const auto& x : fs::directory_iterator(e.path(), ec))
                if (!x.is_regular_file(ec) || x.is_symlink(ec) || x.path().extension() != ".exr")
                    return "exr/" + x.path().filename().string() + (x.is_symlink(ec) ? " (a symbolic link)" : "");
            continue;
        }
        // A bake's own name as a link is not what a bake wrote either (its target would go with DIR's links).
        return e.is_symlink(ec) ? name + " (a symbolic link)" : name;
    }
    return {};
}

enum class PreviewPlace { None, InDir, BelowDir, Elsewhere };

// Where a preview lies as the file system sees it: through a link to a file in DIR or a linked path to DIR too
// (written into the old DIR, such a preview had gone with it).
PreviewPlace previewPlace(const fs::path& dir, const fs::path& preview) {
    if (preview.empty()) return PreviewPlace::None;
    std::error_code ec;
    const auto real = [&ec](const fs::path& p) {
        return fs::weakly_canonical(fs::absolute(p.empty() ? fs::path(".") : p, ec), ec);
    };
    const fs::path rel = real(followLinks(preview).parent_path()).lexically_relative(real(dir));
    if (rel == ".") return PreviewPlace::InDir;
    return rel.empty() || *rel.begin() == ".." ? PreviewPlace::Elsewhere : PreviewPlace::BelowDir;
}

}  // namespace

Status checkPreviewPath(const fs::path& out, const fs::path& preview) {
    // DIR's sub-folders are the bake's own (exr/), replaced with it: a preview there had been written into the
    // old DIR, removed with it, and listed as written.
    if (previewPlace(withoutTrailingSlash(out), preview) == PreviewPlace::BelowDir)
        return fail("%s: a preview inside %s goes directly into it (%s/NAME.png), not into a sub-folder",
                    preview.c_str(), out.c_str(), withoutTrailingSlash(out).c_str());
    return {};
}

Status checkOutputDirectory(const fs::path& out, const fs::path& input) {
    const fs::path dir = withoutTrailingSlash(out);
    const std::string name = dir.filename().string();
    if (name.empty() || name == "." || name == "..")
        return fail("%s: not a directory name that can be replaced (give a new or bake directory)", out.c_str());
    const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
    std::error_code ec;
    const auto parentStatus = fs::status(parent, ec);
    if (!fs::exists(parentStatus)) {
        // A file where a directory of the path should be (PRISM_CACHE_DIR naming a file) is the cause to name,
        // not the missing directory below it.
        for (fs::path up = parent.parent_path(); !up.empty(); up = up.parent_path()) {
            const auto upStatus = fs::status(up, ec);
            if (fs::exists(upStatus)) {
                if (!fs::is_directory(upStatus))
                    return fail("%s: %s is a file, not a directory", out.c_str(), up.c_str());
                break;
            }
            if (up == up.parent_path()) break;
        }
        return fail("%s: parent directory %s does not exist", out.c_str(), parent.c_str());
    }
    // The temporaries' names fit where DIR's does (core/files.h siblingPath); the last rename needs DIR's own.
    if (!nameFits(parent, name))
        return fail("%s: cannot create the output directory in %s: %s", out.c_str(), parent.c_str(),
                    std::strerror(ENAMETOOLONG));
    if (!fs::is_directory(parentStatus))
        return fail("%s: %s is not a directory", out.c_str(), parent.c_str());
    const auto dirStatus = fs::symlink_status(dir, ec);
    if (fs::is_symlink(dirStatus))
        return fail("%s: is a symbolic link (give the directory it points to)", out.c_str());
    if (fs::exists(dirStatus) && !fs::is_directory(dirStatus))
        return fail("%s: exists and is not a directory", out.c_str());
    // DIR is replaced whole: only an empty directory or an earlier bake (it has an ibl.json), and never one that
    // holds the input (`--out .` next to the HDR, or a home directory, had been wiped).
    if (fs::is_directory(dirStatus) && !fs::is_empty(dir, ec)) {
        if (!fs::exists(dir / kManifestFile, ec))
            return fail("%s: exists and is not a bake directory (no %s; give a new directory or an earlier bake's)",
                        out.c_str(), kManifestFile);
        if (!isPrismManifest(dir / kManifestFile))
            return fail("%s: exists and is not a bake directory (its %s is not a prism manifest; give a new directory "
                        "or an earlier bake's)", out.c_str(), kManifestFile);
        if (!input.empty()) {
            const fs::path in = fs::weakly_canonical(fs::absolute(input, ec), ec);
            const fs::path d = fs::weakly_canonical(fs::absolute(dir, ec), ec);
            const auto [end, at] = std::mismatch(d.begin(), d.end(), in.begin(), in.end());
            if (!d.empty() && end == d.end())
                return fail("%s: holds the input %s, which replacing it would delete", out.c_str(), input.c_str());
        }
        if (const std::string other = foreignEntry(dir); !other.empty())
            return fail("%s: holds %s, which no bake writes and replacing the directory would delete (remove it, or "
                        "give a new directory)", out.c_str(), other.c_str());
    }
    // An existing DIR is replaced as a file would be (core/files.h AtomicFile): only by a user who may write it,
    // and in a sticky directory (/tmp) only by its owner, as the kernel's rename requires; checked now, not
    // after the bake (root may either way).
    if (fs::is_directory(dirStatus)) {
        if (::access(dir.c_str(), W_OK) != 0)
            return fail("%s: cannot replace the existing directory: %s", out.c_str(), osError().c_str());
        struct stat d {}, p {};
        if (::geteuid() != 0 && ::stat(dir.c_str(), &d) == 0 && ::stat(parent.c_str(), &p) == 0 &&
            (p.st_mode & S_ISVTX) && d.st_uid != ::geteuid() && p.st_uid != ::geteuid())
            return fail("%s: cannot replace the existing directory: %s (another user's, in a sticky directory)",
                        out.c_str(), std::strerror(EPERM));
    }
    // access(W_OK) says yes to root everywhere: try what the writer will do.
    const TempPath probe(siblingPath(dir, ".tmp-"));
    fs::remove_all(probe.path(), ec);
    if (!fs::create_directory(probe.path(), ec) || ec)
        return fail("%s: cannot create the output directory in %s: %s", out.c_str(), parent.c_str(),
                    (ec ? ec.message() : std::string("already exists")).c_str());
    return {};
}

namespace {
// A write into the temporary directory that fails names the file where the user will look for it, DIR/NAME
// (the temporary DIR.tmp-PID is gone by the time the message is read: "/out/ibl/specular.ktx2: write
// failed: No space left on device").
Status inOutputDir(Status s, const fs::path& tmp, const fs::path& dir) {
    if (s) return s;
    std::string m = s.error();
    const std::string from = tmp.string(), to = dir.string();
    for (size_t at = m.find(from); at != std::string::npos; at = m.find(from, at + to.size())) m.replace(at, from.size(), to);
    return Error{m};
}
}  // namespace

Result<std::vector<std::string>> writeBakeOutput(const fs::path& out, const BakeResult& r, const BakeOutputInfo& info) {
    const auto start = std::chrono::steady_clock::now();
    PRISM_TRY(checkOutputDirectory(out));
    if (!info.lutOnly) {
        PRISM_TRY(checkCube(r.specular, "specular"));
        PRISM_TRY(checkCube(r.irradiance, "irradiance"));
        if (r.roughness.size() != r.specular.levels.size())
            return fail("%s: %zu roughness values for %zu specular mips", out.c_str(), r.roughness.size(),
                        r.specular.levels.size());
    }
    if (r.lutSize == 0 || r.lut.size() != size_t(r.lutSize) * r.lutSize * 2)
        return fail("%s: the bake result has no BRDF LUT", out.c_str());
    if (info.sheen) {
        if (r.sheenLutSize == 0 || r.sheenLut.size() != size_t(r.sheenLutSize) * r.sheenLutSize * 2)
            return fail("%s: the bake result has no sheen LUT", out.c_str());
        if (!info.lutOnly) {
            PRISM_TRY(checkCube(r.sheen, "sheen"));
            if (r.sheenRoughness.size() != r.sheen.levels.size() || r.sheenAlphas.size() != r.sheen.levels.size())
                return fail("%s: %zu sheen roughness values for %zu sheen mips", out.c_str(), r.sheenRoughness.size(),
                            r.sheen.levels.size());
        }
    }

    const fs::path dir = withoutTrailingSlash(out);
    // Removed on every way out but the last rename, Ctrl+C included (core/temp_paths.h); a killed bake's is
    // removed here.
    removeStaleTemporaries(dir, ".tmp-");
    TempPath cleanup(siblingPath(dir, ".tmp-"));
    const fs::path& tmp = cleanup.path();
    std::error_code ec;
    fs::remove_all(tmp, ec);
    if (!fs::create_directory(tmp, ec) || ec)
        return fail("%s: cannot create %s: %s", out.c_str(), tmp.c_str(), ec.message().c_str());
    // The new DIR takes the old one's permissions, as a replaced file does (a private 0700 bake stays private).
    if (const fs::file_status old = fs::status(dir, ec); !ec && fs::is_directory(old))
        fs::permissions(tmp, old.permissions(), ec);
    ec.clear();

    std::vector<std::string> files;
    if (!info.lutOnly) {
        PRISM_TRY(inOutputDir(writeCube(tmp / kSpecularFile, r.specular, vkFormat(info.format), info.generator), tmp, dir));
        PRISM_TRY(inOutputDir(writeCube(tmp / kIrradianceFile, r.irradiance, vkFormat(info.format), info.generator), tmp, dir));
        files.insert(files.end(), {kSpecularFile, kIrradianceFile});
    }
    {
        auto texture = image::buildTexture(kBrdfLutFormat, 0, 1, {{lutImage(r, 2)}}, kBrdfLutFile);
        if (!texture) return std::move(texture).takeError();
        texture->keyValues = {{"KTXwriter", info.generator}};
        PRISM_TRY(inOutputDir(image::writeKtx2(tmp / kBrdfLutFile, *texture), tmp, dir));
        files.push_back(kBrdfLutFile);
    }
    if (info.sheen) {
        if (!info.lutOnly) {
            PRISM_TRY(inOutputDir(writeCube(tmp / kSheenFile, r.sheen, vkFormat(info.format), info.generator), tmp, dir));
            files.push_back(kSheenFile);
        }
        auto texture = image::buildTexture(kSheenLutFormat, 0, 1, {{pairImage(r.sheenLutSize, r.sheenLut, 2)}},
                                           kSheenLutFile);
        if (!texture) return std::move(texture).takeError();
        texture->keyValues = {{"KTXwriter", info.generator}};
        PRISM_TRY(inOutputDir(image::writeKtx2(tmp / kSheenLutFile, *texture), tmp, dir));
        files.push_back(kSheenLutFile);
    }
    if (info.exr) {
        PRISM_TRY(inOutputDir(writeExrs(tmp / "exr", r, info.lutOnly, info.sheen), tmp, dir));
        for (const auto& e : fs::directory_iterator(tmp / "exr")) files.push_back("exr/" + e.path().filename().string());
    }
    // A preview inside DIR goes into the new directory with the rest; one elsewhere is written beside it.
    PRISM_TRY(checkPreviewPath(out, info.preview));
    const fs::path previewFile = info.preview.empty() ? fs::path() : followLinks(info.preview);
    const bool previewInside = previewPlace(dir, info.preview) == PreviewPlace::InDir;
    if (previewInside) {
        PRISM_TRY(inOutputDir(writePreview(tmp / previewFile.filename(), r), tmp, dir));
        files.push_back(previewFile.filename().string());
    }
    const double writeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::string text;
    std::map<std::string, std::string> hashes;
    for (const std::string& f : files) {
        if (f.size() < 5 || f.compare(f.size() - 5, 5, ".ktx2") != 0) continue;
        auto bytes = readFile(tmp / f);
        if (!bytes) return std::move(bytes).takeError();
        hashes[f] = hex64(hash64(*bytes));
    }
    pretty(text, manifestJson(r, info, info.exr, writeMs, hashes), 0);
    text += "\n";
    PRISM_TRY(inOutputDir(
        writeFileAtomic(tmp / kManifestFile, std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size())), tmp,
        dir));
    files.push_back(kManifestFile);
    std::sort(files.begin(), files.end());

    // A preview outside DIR is written beside it now but renamed into place only once the new DIR is: a signal
    // or an error before that removes it and leaves the old preview with the old bake (it had been renamed in
    // first, so that a SIGTERM during the swap left the old bake beside the new bake's preview).
    std::optional<AtomicFile> previewOutside;
    if (!info.preview.empty() && !previewInside) {
        auto png = encodePreview(info.preview, r);
        if (!png) return std::move(png).takeError();
        previewOutside.emplace(info.preview);
        PRISM_TRY(writeStaged(*previewOutside, *png));
    }

    // The new DIR and its files keep the old DIR's owner, as a replaced file does (root re-baking a user's DIR
    // had made it root's, which the user could then not bake into again).
    if (struct stat old {}; ::stat(dir.c_str(), &old) == 0 && S_ISDIR(old.st_mode)) {
        giveOwner(tmp, old.st_uid, old.st_gid);
        for (auto it = fs::recursive_directory_iterator(tmp, ec); !ec && it != fs::recursive_directory_iterator();
             it.increment(ec))
            giveOwner(it->path(), old.st_uid, old.st_gid);
        ec.clear();
    }

    // Swap the new directory in. An existing one is exchanged with it in one step where the file system can;
    // the temporary then holds the old files and goes with `cleanup`. Elsewhere the old directory is moved
    // aside first and removed once the new one is in place (between the two renames DIR is missing).
    const bool hadOld = fs::is_directory(fs::symlink_status(dir, ec));
    // The new bake is in place either way; old files that cannot be removed (no write permission in them) are
    // said so, not left behind unmentioned.
    auto oldLeft = [&](const fs::path& old) {
        if (fs::exists(fs::symlink_status(old, ec)))
            PRISM_WARN("%s: the previous bake, moved to %s, could not be removed", out.c_str(), old.c_str());
    };
    if (hadOld && exchange(tmp, dir)) {
        const fs::path old = tmp;  // `tmp` names the guard's path, which reset() clears
        cleanup.reset();
        oldLeft(old);
    } else {
        // Not watched by the signal handler: a Ctrl+C between the two renames leaves the old files as DIR.old-PID.
        const fs::path old = siblingPath(dir, ".old-");
        if (hadOld) {
            fs::remove_all(old, ec);
            fs::rename(dir, old, ec);
            if (ec)
                return fail("%s: cannot replace the existing directory: %s", out.c_str(), ec.message().c_str());
        }
        fs::rename(tmp, dir, ec);
        if (ec) {
            const std::string why = ec.message();
            if (hadOld) fs::rename(old, dir, ec);
            return fail("%s: cannot move the new output into place: %s", out.c_str(), why.c_str());
        }
        cleanup.release();
        if (hadOld) {
            fs::remove_all(old, ec);
            oldLeft(old);
        }
    }
    // A bake killed between its two renames left the old files as DIR.old-PID; removed once a new DIR is in.
    removeStaleTemporaries(dir, ".old-");
    if (previewOutside) {
        PRISM_TRY(previewOutside->commit());
        files.push_back(info.preview.string());
    }
    return files;
}

// --- Reading ---

namespace {

// Validation of one JSON document; every error is "FILE: /pointer: problem".
class Checker {
public:
    explicit Checker(std::string file) : file_(std::move(file)) {}

    Error error(const std::string& pointer, const std::string& what) const {
        return fail("%s: %s: %s", file_.c_str(), pointer.empty() ? "/" : pointer.c_str(), what.c_str());
    }

    Result<const Json*> member(const Json& object, const std::string& pointer, const char* key) const {
        auto it = object.find(key);
        if (it == object.end()) return error(pointer + "/" + key, "missing");
        return &*it;
    }
    Result<const Json*> object(const Json& parent, const std::string& pointer, const char* key) const {
        auto m = member(parent, pointer, key);
        if (m && !(*m)->is_object()) return error(pointer + "/" + key, "expected an object");
        return m;
    }
    Result<std::string> string(const Json& parent, const std::string& pointer, const char* key) const {
        auto m = member(parent, pointer, key);
        if (!m) return std::move(m).takeError();
        if (!(*m)->is_string()) return error(pointer + "/" + key, "expected a string");
        return (*m)->get<std::string>();
    }
    Result<uint32_t> count(const Json& parent, const std::string& pointer, const char* key) const {
        auto m = member(parent, pointer, key);
        if (!m) return std::move(m).takeError();
        if (!(*m)->is_number_unsigned() || (*m)->get<uint64_t>() > UINT32_MAX)
            return error(pointer + "/" + key, "expected a non-negative integer");
        return (*m)->get<uint32_t>();
    }
    // Numbers that fit a float (a larger one would become infinity).
    Result<std::vector<float>> numbers(const Json& parent, const std::string& pointer, const char* key) const {
        auto m = member(parent, pointer, key);
        if (!m) return std::move(m).takeError();
        if (!(*m)->is_array() || !std::all_of((*m)->begin(), (*m)->end(), [](const Json& v) { return v.is_number(); }))
            return error(pointer + "/" + key, "expected an array of numbers");
        std::vector<float> v;
        for (const Json& e : **m) {
            if (!fitsFloat(e)) return error(pointer + "/" + key, e.dump() + " is outside the float range");
            v.push_back(e.get<float>());
        }
        return v;
    }
    // Roughness per mip, which the renderer reads as a piecewise-linear map from roughness to LOD: in [0, 1] and
    // never falling.
    Result<std::vector<float>> roughness(const Json& parent, const std::string& pointer, const char* key) const {
        auto v = numbers(parent, pointer, key);
        if (!v) return v;
        for (size_t i = 0; i < v->size(); ++i)
            if (!((*v)[i] >= 0.0f && (*v)[i] <= 1.0f) || (i > 0 && (*v)[i] < (*v)[i - 1]))
                return error(pointer + "/" + key, "expected values from 0 to 1 in rising order, got " +
                                                      nlohmann::json((*v)[i]).dump() + " at " + std::to_string(i));
        return v;
    }
    static bool fitsFloat(const Json& v) {
        return v.is_number() && std::abs(v.get<double>()) <= double(std::numeric_limits<float>::max());
    }
    Result<std::vector<uint32_t>> counts(const Json& parent, const std::string& pointer, const char* key) const {
        auto m = member(parent, pointer, key);
        if (!m) return std::move(m).takeError();
        if (!(*m)->is_array() ||
            !std::all_of((*m)->begin(), (*m)->end(), [](const Json& v) { return v.is_number_unsigned(); }))
            return error(pointer + "/" + key, "expected an array of non-negative integers");
        std::vector<uint32_t> v;
        for (const Json& e : **m) v.push_back(e.get<uint32_t>());
        return v;
    }
    Result<VkFormat> format(const Json& parent, const std::string& pointer, const char* key) const {
        auto s = string(parent, pointer, key);
        if (!s) return std::move(s).takeError();
        auto f = image::parseFormat(*s);
        if (!f) return error(pointer + "/" + key, "unknown format '" + *s + "'");
        return *f;
    }
    // The optional "hash" of a product's file: 16 lowercase hex digits (core/files.h hex64), "" when absent.
    Result<std::string> fileHash(const Json& parent, const std::string& pointer) const {
        const auto it = parent.find("hash");
        if (it == parent.end()) return std::string();
        const bool ok = it->is_string() && it->get_ref<const std::string&>().size() == 16 &&
                        it->get_ref<const std::string&>().find_first_not_of("0123456789abcdef") == std::string::npos;
        if (!ok) return error(pointer + "/hash", "expected 16 lowercase hex digits");
        return it->get<std::string>();
    }
    // A file name inside the bake directory that exists there.
    Result<fs::path> file(const Json& parent, const std::string& pointer, const char* key, const fs::path& dir) const {
        auto s = string(parent, pointer, key);
        if (!s) return std::move(s).takeError();
        const fs::path name(*s);
        // (A NUL would end the name for the system: "a.ktx2\u0000x" had read a.ktx2.)
        if (name.empty() || name.is_absolute() || s->find('\0') != std::string::npos ||
            std::any_of(name.begin(), name.end(), [](const fs::path& part) { return part == ".."; }))
            return error(pointer + "/" + key,
                         "expected a file name inside the bake directory, got '" + log::printable(*s) + "'");
        const fs::path full = dir / name;
        std::error_code ec;
        const auto status = fs::status(full, ec);
        if (fs::is_directory(status)) return error(pointer + "/" + key, full.string() + " is a directory, not a file");
        if (fs::exists(status) && !fs::is_regular_file(status))
            return error(pointer + "/" + key, full.string() + " is not a regular file");
        if (!fs::is_regular_file(status)) return error(pointer + "/" + key, full.string() + " does not exist");
        return full;
    }

private:
    std::string file_;
};

#define PRISM_GET(var, expr)                                    \
    auto var##_r = (expr);                                      \
    if (!var##_r) return std::move(var##_r).takeError();        \
    auto var = std::move(*var##_r)

Result<Manifest> parseManifest(const Json& j, const Checker& c, const fs::path& dir) {
    if (!j.is_object()) return c.error("", "expected an object");
    Manifest m;
    {
        auto v = c.member(j, "", "version");
        if (!v) return std::move(v).takeError();
        if (!(*v)->is_number_integer()) return c.error("/version", "expected an integer");
        m.version = (*v)->get<int>();
        if (m.version != kManifestVersion)
            return c.error("/version", "unsupported version " + std::to_string(m.version) + " (this Prism reads " +
                                           std::to_string(kManifestVersion) + ")");
    }
    PRISM_GET(generator, c.string(j, "", "generator"));
    m.generator = generator;
    PRISM_GET(settings, c.object(j, "", "settings"));
    if (auto it = settings->find("lutOnly"); it != settings->end()) {
        if (!it->is_boolean()) return c.error("/settings/lutOnly", "expected true or false");
        m.lutOnly = it->get<bool>();
    }
    if (!m.lutOnly) {
        PRISM_GET(src, c.object(j, "", "source"));
        Manifest::Source s;
        PRISM_GET(file, c.string(*src, "/source", "file"));
        PRISM_GET(hash, c.string(*src, "/source", "hash"));
        PRISM_GET(width, c.count(*src, "/source", "width"));
        PRISM_GET(height, c.count(*src, "/source", "height"));
        s.file = file, s.hash = hash, s.width = width, s.height = height;
        if (const auto bad = src->find("badPixels"); bad != src->end()) {
            if (!bad->is_number_unsigned()) return c.error("/source/badPixels", "expected a non-negative integer");
            s.badPixels = uint32_t(std::min<uint64_t>(bad->get<uint64_t>(), UINT32_MAX));
        }
        m.source = s;

        PRISM_GET(spec, c.object(j, "", "specular"));
        Manifest::Specular sp;
        PRISM_GET(specFile, c.file(*spec, "/specular", "file", dir));
        PRISM_GET(specFormat, c.format(*spec, "/specular", "format"));
        PRISM_GET(specSize, c.count(*spec, "/specular", "size"));
        PRISM_GET(mipCount, c.count(*spec, "/specular", "mipCount"));
        PRISM_GET(roughness, c.roughness(*spec, "/specular", "roughness"));
        PRISM_GET(samples, c.counts(*spec, "/specular", "samplesPerMip"));
        if (specSize == 0) return c.error("/specular/size", "must be positive");
        if (mipCount == 0 || mipCount > 32 || (specSize >> (mipCount - 1)) == 0)
            return c.error("/specular/mipCount", std::to_string(mipCount) + " mips do not fit size " +
                                                     std::to_string(specSize));
        if (roughness.size() != mipCount)
            return c.error("/specular/roughness", "has " + std::to_string(roughness.size()) + " values for " +
                                                      std::to_string(mipCount) + " mips");
        if (samples.size() != mipCount)
            return c.error("/specular/samplesPerMip", "has " + std::to_string(samples.size()) + " values for " +
                                                          std::to_string(mipCount) + " mips");
        PRISM_GET(specHash, c.fileHash(*spec, "/specular"));
        sp.file = specFile, sp.hash = specHash, sp.format = specFormat, sp.size = specSize, sp.mipCount = mipCount;
        sp.roughness = roughness, sp.samplesPerMip = samples;
        m.specular = sp;

        PRISM_GET(irr, c.object(j, "", "irradiance"));
        Manifest::Irradiance ir;
        PRISM_GET(irrFile, c.file(*irr, "/irradiance", "file", dir));
        PRISM_GET(irrFormat, c.format(*irr, "/irradiance", "format"));
        PRISM_GET(irrSize, c.count(*irr, "/irradiance", "size"));
        if (irrSize == 0) return c.error("/irradiance/size", "must be positive");
        PRISM_GET(sh, c.member(*irr, "/irradiance", "sh9"));
        auto triple = [](const Json& t) {
            return t.is_array() && t.size() == 3 && std::all_of(t.begin(), t.end(), Checker::fitsFloat);
        };
        if (!sh->is_array() || sh->size() != 9 || !std::all_of(sh->begin(), sh->end(), triple))
            return c.error("/irradiance/sh9", "expected 9 [r, g, b] arrays of numbers (each within the float range)");
        for (size_t i = 0; i < 9; ++i)
            for (size_t k = 0; k < 3; ++k) ir.sh9[i][k] = (*sh)[i][k].get<float>();
        PRISM_GET(irrHash, c.fileHash(*irr, "/irradiance"));
        ir.file = irrFile, ir.hash = irrHash, ir.format = irrFormat, ir.size = irrSize;
        m.irradiance = ir;
    }
    PRISM_GET(lut, c.object(j, "", "brdfLut"));
    PRISM_GET(lutFile, c.file(*lut, "/brdfLut", "file", dir));
    PRISM_GET(lutFormat, c.format(*lut, "/brdfLut", "format"));
    PRISM_GET(lutSize, c.count(*lut, "/brdfLut", "size"));
    PRISM_GET(lutSamples, c.count(*lut, "/brdfLut", "samples"));
    if (lutFormat != kBrdfLutFormat) return c.error("/brdfLut/format", "expected R16G16_SFLOAT");
    if (lutSize == 0) return c.error("/brdfLut/size", "must be positive");
    PRISM_GET(lutHash, c.fileHash(*lut, "/brdfLut"));
    m.brdfLut = {lutFile, lutHash, lutFormat, lutSize, lutSamples};

    // Optional sheen products (--sheen).
    if (j.contains("sheen")) {
        PRISM_GET(sheen, c.object(j, "", "sheen"));
        Manifest::Sheen sh;
        PRISM_GET(file, c.file(*sheen, "/sheen", "file", dir));
        PRISM_GET(format, c.format(*sheen, "/sheen", "format"));
        PRISM_GET(size, c.count(*sheen, "/sheen", "size"));
        PRISM_GET(mipCount, c.count(*sheen, "/sheen", "mipCount"));
        PRISM_GET(roughness, c.roughness(*sheen, "/sheen", "roughness"));
        PRISM_GET(alpha, c.numbers(*sheen, "/sheen", "alpha"));
        if (size == 0) return c.error("/sheen/size", "must be positive");
        if (mipCount == 0 || mipCount > 32 || (size >> (mipCount - 1)) == 0)
            return c.error("/sheen/mipCount", std::to_string(mipCount) + " mips do not fit size " + std::to_string(size));
        if (roughness.size() != mipCount)
            return c.error("/sheen/roughness", "has " + std::to_string(roughness.size()) + " values for " +
                                                   std::to_string(mipCount) + " mips");
        if (alpha.size() != mipCount)
            return c.error("/sheen/alpha", "has " + std::to_string(alpha.size()) + " values for " +
                                               std::to_string(mipCount) + " mips");
        // Charlie's alpha: 0 has no distribution (the bake writes max(roughness^2, 0.07)).
        for (size_t i = 0; i < alpha.size(); ++i)
            if (!(alpha[i] > 0.0f && alpha[i] <= 1.0f))
                return c.error("/sheen/alpha", "expected values in (0, 1], got " + nlohmann::json(alpha[i]).dump() +
                                                   " at " + std::to_string(i));
        PRISM_GET(hash, c.fileHash(*sheen, "/sheen"));
        sh.file = file, sh.hash = hash, sh.format = format, sh.size = size, sh.mipCount = mipCount;
        sh.roughness = roughness, sh.alpha = alpha;
        m.sheen = sh;
    }
    if (j.contains("sheenLut")) {
        PRISM_GET(sl, c.object(j, "", "sheenLut"));
        PRISM_GET(file, c.file(*sl, "/sheenLut", "file", dir));
        PRISM_GET(format, c.format(*sl, "/sheenLut", "format"));
        PRISM_GET(size, c.count(*sl, "/sheenLut", "size"));
        if (format != kSheenLutFormat) return c.error("/sheenLut/format", "expected R16G16_SFLOAT");
        if (size == 0) return c.error("/sheenLut/size", "must be positive");
        PRISM_GET(hash, c.fileHash(*sl, "/sheenLut"));
        m.sheenLut = Manifest::SheenLut{file, hash, format, size};
    }
    return m;
}

#undef PRISM_GET


CubeMips toCube(const image::Ktx2Texture& t) {
    CubeMips cube;
    cube.size = t.width;
    for (uint32_t m = 0; m < t.levelCount(); ++m) {
        const uint32_t n = cube.levelSize(m);
        std::vector<float> level(size_t(6) * n * n * 4);
        for (uint32_t f = 0; f < 6; ++f) {
            const image::Image rgba = image::convertChannels(image::textureImage(t, m, 0, f), 4);
            std::copy(rgba.pixels.begin(), rgba.pixels.end(), level.begin() + ptrdiff_t(size_t(f) * n * n * 4));
        }
        cube.levels.push_back(std::move(level));
    }
    return cube;
}

}  // namespace

Result<Manifest> readManifest(const fs::path& path) {
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    // An image in the manifest's place is named as one (it had failed as JSON: "line 1 column 1 ..."), as a
    // scene file's loader names one.
    if (const std::string image = image::describeImageFile(*bytes, path); !image.empty())
        return fail("%s: is %s, not an ibl.json manifest", path.c_str(), image.c_str());
    Json j;
    DuplicateKeys duplicates;  // a hand-edited manifest may repeat a key: the last value is used, with a warning
    try {
        j = Json::parse(bytes->begin(), bytes->end(), std::ref(duplicates));
    } catch (const Json::exception& e) {  // a syntax error, or a number beyond a double
        return fail("%s: invalid JSON: %s", path.c_str(), jsonErrorMessage(e.what()).c_str());
    }
    duplicates.warn(path);
    fs::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    try {
        return parseManifest(j, Checker(path.string()), dir);
    } catch (const Json::exception& e) {  // a numeric conversion out of range, say
        return fail("%s: %s", path.c_str(), e.what());
    }
}

Result<image::Ktx2Texture> readManifestTexture(const fs::path& file, VkFormat format, uint32_t faces, uint32_t size,
                                       uint32_t levels, const std::string& hash) {
    auto bytes = readFile(file);
    if (!bytes) return std::move(bytes).takeError();
    // A damaged file whose sizes still add up (zeroed texels, a flipped byte) decodes as texels: only its hash
    // tells (a zeroed irradiance cube in the cache had rendered 5 dB from the right image without a word).
    if (!hash.empty() && hex64(hash64(*bytes)) != hash)
        return fail("%s: its bytes do not match the hash in the manifest (a damaged file)", file.c_str());
    auto t = image::decodeKtx2(*bytes, file.string());
    if (!t) return std::move(t).takeError();
    if (t->format != format)
        return fail("%s: format %s, the manifest says %s", file.c_str(), image::formatName(t->format),
                    image::formatName(format));
    if (t->faces != faces || t->layers != 0)
        return fail("%s: %u faces and %u layers, expected %u faces and no array", file.c_str(), t->faces, t->layers,
                    faces);
    if (t->width != size || t->height != size)
        return fail("%s: %ux%u, the manifest says %ux%u", file.c_str(), t->width, t->height, size, size);
    if (t->levelCount() != levels)
        return fail("%s: %u mip levels, the manifest says %u", file.c_str(), t->levelCount(), levels);
    // A bake writes no NaN or Inf (it clamps its input and saturates its output), so one here is a damaged file:
    // shaded, each had been a 65504 blotch (or a NaN spreading through the filtering). A scan of the stored bits,
    // about a millisecond for a 256 cube.
    if (const auto bad = image::findNonFinite(*t))
        return fail("%s: level %u face %u holds %llu NaN or Inf samples (a damaged file)", file.c_str(), bad->level,
                    bad->face, (unsigned long long)bad->samples);
    return t;
}

Result<LoadedIbl> loadBakeOutput(const fs::path& dir) {
    auto manifest = readManifest(dir / kManifestFile);
    if (!manifest) return std::move(manifest).takeError();
    LoadedIbl out;
    out.manifest = std::move(*manifest);
    const Manifest& m = out.manifest;
    if (!m.lutOnly) {
        auto spec = readManifestTexture(m.specular->file, m.specular->format, 6, m.specular->size, m.specular->mipCount,
                                        m.specular->hash);
        if (!spec) return std::move(spec).takeError();
        out.specular = toCube(*spec);
        auto irr =
            readManifestTexture(m.irradiance->file, m.irradiance->format, 6, m.irradiance->size, 1, m.irradiance->hash);
        if (!irr) return std::move(irr).takeError();
        out.irradiance = toCube(*irr);
    }
    auto lut = readManifestTexture(m.brdfLut.file, m.brdfLut.format, 1, m.brdfLut.size, 1, m.brdfLut.hash);
    if (!lut) return std::move(lut).takeError();
    const image::Image img = image::textureImage(*lut, 0);
    out.lutSize = m.brdfLut.size;
    out.lut = img.pixels;  // R16G16 decodes to 2 channels (A, B)
    if (m.sheen) {
        auto sheen =
            readManifestTexture(m.sheen->file, m.sheen->format, 6, m.sheen->size, m.sheen->mipCount, m.sheen->hash);
        if (!sheen) return std::move(sheen).takeError();
        out.sheen = toCube(*sheen);
    }
    if (m.sheenLut) {
        auto sl =
            readManifestTexture(m.sheenLut->file, m.sheenLut->format, 1, m.sheenLut->size, 1, m.sheenLut->hash);
        if (!sl) return std::move(sl).takeError();
        out.sheenLutSize = m.sheenLut->size;
        out.sheenLut = image::textureImage(*sl, 0).pixels;  // (DFG, E)
    }
    return out;
}

}  // namespace prism::ibl
