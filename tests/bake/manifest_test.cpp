// The bake output directory without a device: ibl.json's schema and determinism, KTX2 round trips at each
// format's precision, readManifest's error paths, atomic replacement, and the preview sheet's layout.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/files.h"
#include "core/log.h"
#include "ibl/manifest.h"
#include "ibl/preview.h"
#include "image/ktx2.h"
#include "image/pack.h"
#include "test_result.h"
#include "scratch.h"

namespace prism::ibl {
namespace {

using test::syntheticInfo;
using test::syntheticResult;
using Json = nlohmann::json;

using prism::test::scratchDir;

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// Siblings of `dir` that the writer uses as temporaries.
std::vector<std::string> leftovers(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir.parent_path())) {
        const std::string n = e.path().filename().string();
        if (n.find(".tmp-") != std::string::npos || n.find(".old-") != std::string::npos) out.push_back(n);
    }
    return out;
}

std::array<float, 4> expectedTexel(CubeFormat f, const float* t) {
    switch (f) {
        case CubeFormat::Rgba32f: return {t[0], t[1], t[2], t[3]};
        case CubeFormat::Rgba16f: {
            auto h = [](float v) { return image::halfToFloat(image::floatToHalf(v)); };
            return {h(t[0]), h(t[1]), h(t[2]), h(t[3])};
        }
        case CubeFormat::Rgb9e5: {
            auto v = image::unpackRgb9e5(image::packRgb9e5(t[0], t[1], t[2]));
            return {v[0], v[1], v[2], 1.0f};
        }
        case CubeFormat::B10g11r11: {
            auto v = image::unpackB10G11R11(image::packB10G11R11(t[0], t[1], t[2]));
            return {v[0], v[1], v[2], 1.0f};
        }
    }
    return {};
}

// Every texel of `got` equals the format's encoding of `want`, bit for bit; returns the worst relative error
// (which the caller bounds by the format's precision).
double compareCubes(const CubeMips& want, const CubeMips& got, CubeFormat f) {
    EXPECT_EQ(got.size, want.size);
    EXPECT_EQ(got.levels.size(), want.levels.size());
    double worst = 0;
    for (size_t m = 0; m < std::min(want.levels.size(), got.levels.size()); ++m) {
        EXPECT_EQ(got.levels[m].size(), want.levels[m].size()) << "level " << m;
        if (got.levels[m].size() != want.levels[m].size()) continue;
        size_t mismatches = 0;
        for (size_t i = 0; i < want.levels[m].size(); i += 4) {
            const auto e = expectedTexel(f, &want.levels[m][i]);
            for (size_t c = 0; c < 4; ++c) {
                if (got.levels[m][i + c] != e[c]) ++mismatches;
                if (c < 3) worst = std::max(worst, std::abs(double(got.levels[m][i + c]) / want.levels[m][i + c] - 1.0));
            }
        }
        EXPECT_EQ(mismatches, 0u) << cubeFormatName(f) << " level " << m;
    }
    return worst;
}

TEST(BakeOutput, EveryFormatRoundTripsAtItsPrecision) {
    const BakeResult r = syntheticResult();
    // Relative precision of each format's mantissa (half: 11 bits; RGB9E5 shares an exponent, so small channels
    // next to a large one lose more; the synthetic data keeps channel ratios within ~30x).
    const std::pair<CubeFormat, double> cases[] = {{CubeFormat::Rgba32f, 0.0},
                                                   {CubeFormat::Rgba16f, 1.0 / 2048},
                                                   {CubeFormat::Rgb9e5, 0.5},
                                                   {CubeFormat::B10g11r11, 1.0 / 32}};
    for (auto [format, tolerance] : cases) {
        SCOPED_TRACE(cubeFormatName(format));
        const fs::path dir = scratchDir("formats") / cubeFormatName(format);
        BakeOutputInfo info = syntheticInfo();
        info.format = format;
        auto files = writeBakeOutput(dir, r, info);
        ASSERT_TRUE(files) << files.error();
        auto loaded = loadBakeOutput(dir);
        ASSERT_TRUE(loaded) << loaded.error();
        EXPECT_EQ(loaded->manifest.specular->format, vkFormat(format));
        EXPECT_EQ(loaded->manifest.irradiance->format, vkFormat(format));
        EXPECT_LE(compareCubes(r.specular, loaded->specular, format), tolerance) << "specular";
        EXPECT_LE(compareCubes(r.irradiance, loaded->irradiance, format), tolerance) << "irradiance";
        // The LUT is always RG16F.
        ASSERT_EQ(loaded->lutSize, r.lutSize);
        ASSERT_EQ(loaded->lut.size(), r.lut.size());
        for (size_t i = 0; i < r.lut.size(); ++i)
            ASSERT_EQ(loaded->lut[i], image::halfToFloat(image::floatToHalf(r.lut[i]))) << "LUT value " << i;
        // Manifest numbers are exact floats.
        EXPECT_EQ(loaded->manifest.specular->roughness, r.roughness);
        EXPECT_EQ(loaded->manifest.specular->samplesPerMip, r.samplesPerMip);
        EXPECT_EQ(loaded->manifest.irradiance->sh9, r.sh9);
        EXPECT_EQ(loaded->manifest.specular->mipCount, 2u);
        EXPECT_EQ(loaded->manifest.brdfLut.samples, 32u);
        EXPECT_EQ(loaded->manifest.source->file, "sky.hdr");
        EXPECT_EQ(loaded->manifest.source->hash, "0123456789abcdef");
    }
}

TEST(BakeOutput, DirectoryHoldsTheManifestAndThreeTexturesOfTheRightShape) {
    const fs::path dir = scratchDir("shape") / "out";
    auto files = writeBakeOutput(dir, syntheticResult(), syntheticInfo());
    ASSERT_TRUE(files) << files.error();
    EXPECT_EQ(*files, (std::vector<std::string>{"brdf_lut.ktx2", "ibl.json", "irradiance.ktx2", "specular.ktx2"}));
    size_t entries = 0;
    for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++entries;
    EXPECT_EQ(entries, 4u);

    auto spec = image::readKtx2(dir / "specular.ktx2");
    ASSERT_TRUE(spec) << spec.error();
    EXPECT_EQ(spec->format, VK_FORMAT_R16G16B16A16_SFLOAT);
    EXPECT_EQ(spec->faces, 6u);
    EXPECT_EQ(spec->width, 16u);
    EXPECT_EQ(spec->levelCount(), 2u);
    EXPECT_EQ(spec->keyValues, (std::vector<std::pair<std::string, std::string>>{{"KTXwriter", "prism-bake test"}}));
    auto irr = image::readKtx2(dir / "irradiance.ktx2");
    ASSERT_TRUE(irr) << irr.error();
    EXPECT_EQ(irr->faces, 6u);
    EXPECT_EQ(irr->width, 4u);
    EXPECT_EQ(irr->levelCount(), 1u);
    auto lut = image::readKtx2(dir / "brdf_lut.ktx2");
    ASSERT_TRUE(lut) << lut.error();
    EXPECT_EQ(lut->format, VK_FORMAT_R16G16_SFLOAT);
    EXPECT_EQ(lut->faces, 1u);
    EXPECT_EQ(lut->width, 8u);
    EXPECT_EQ(lut->height, 8u);
}

// A write that fails half way (here the file size limit, as a full disk would) names the file in DIR, where the
// user looks, not the temporary DIR.tmp-PID it was being written to, and leaves neither behind. In a child
// process, since the limit is process-wide.
TEST(BakeOutput, AFailedWriteNamesTheFileInTheOutputDirectory) {
    const fs::path root = scratchDir("full");
    const fs::path dir = root / "out";
    int pipeFds[2];
    ASSERT_EQ(::pipe(pipeFds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        ::close(pipeFds[0]);
        std::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead of killing the process
        const rlimit small{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &small);
        auto files = writeBakeOutput(dir, syntheticResult(), syntheticInfo());
        const std::string message = files ? std::string("written") : files.error();
        (void)!::write(pipeFds[1], message.data(), message.size());
        ::_exit(0);
    }
    ::close(pipeFds[1]);
    std::string message;
    char buf[512];
    for (ssize_t n; (n = ::read(pipeFds[0], buf, sizeof buf)) > 0;) message.append(buf, size_t(n));
    ::close(pipeFds[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_EQ(message.rfind((dir / "specular.ktx2").string() + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find(".tmp-"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(dir));
    size_t left = 0;
    for (const auto& e : fs::directory_iterator(root)) left += e.path().filename().string().find("out") == 0;
    EXPECT_EQ(left, 0u) << "a temporary was left in " << root;
}

TEST(BakeOutput, ManifestHasTheIssueKeysAndConventions) {
    const fs::path dir = scratchDir("keys") / "out";
    ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), syntheticInfo()));
    const Json j = Json::parse(slurp(dir / "ibl.json"));
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["generator"], "prism-bake test");
    EXPECT_EQ(j["source"]["file"], "sky.hdr");
    EXPECT_EQ(j["source"]["width"], 64);
    EXPECT_EQ(j["specular"]["file"], "specular.ktx2");
    EXPECT_EQ(j["specular"]["format"], "R16G16B16A16_SFLOAT");
    EXPECT_EQ(j["specular"]["size"], 16);
    EXPECT_EQ(j["specular"]["mipCount"], 2);
    EXPECT_EQ(j["specular"]["roughness"], Json::parse("[0.0, 1.0]"));
    EXPECT_EQ(j["irradiance"]["file"], "irradiance.ktx2");
    ASSERT_EQ(j["irradiance"]["sh9"].size(), 9u);
    EXPECT_EQ(j["irradiance"]["sh9"][1].dump(), "[0.11,0.060000002,0.01]");  // shortest decimals of the floats
    EXPECT_EQ(j["brdfLut"]["file"], "brdf_lut.ktx2");
    EXPECT_EQ(j["brdfLut"]["format"], "R16G16_SFLOAT");
    EXPECT_EQ(j["settings"]["format"], "rgba16f");
    EXPECT_EQ(j["timings"]["gpuMs"]["prefilter"], 1.5);
    EXPECT_EQ(j["timings"]["wallMs"], 12.5);
    const auto& c = j["conventions"];
    EXPECT_NE(c["equirect"].get<std::string>().find("u = 0.5 + atan2(d.z, d.x) / (2 pi), v = acos(d.y) / pi"),
              std::string::npos);
    EXPECT_NE(c["cubeFaces"].get<std::string>().find("+X, -X, +Y, -Y, +Z, -Z"), std::string::npos);
    EXPECT_NE(c["cubeFaces"].get<std::string>().find("+X (-z, -y, +x)"), std::string::npos);
    EXPECT_NE(c["brdfLut"].get<std::string>().find("R = A (scale on F0), G = B (bias)"), std::string::npos);
    EXPECT_NE(c["sh9"].get<std::string>().find("E(n) / pi = sum_i c_i Y_i(n)"), std::string::npos);
    EXPECT_NE(c["coordinates"].get<std::string>().find("+Y up"), std::string::npos);
}

TEST(BakeOutput, EverythingButTimingsIsByteIdenticalAcrossWrites) {
    const fs::path root = scratchDir("determinism");
    BakeOutputInfo a = syntheticInfo(), b = syntheticInfo();
    b.wallMs = 999.0;
    BakeResult rb = syntheticResult();
    rb.gpuTimes = {{"prefilter", 7.0}, {"brdf lut", 3.0}};
    ASSERT_TRUE(writeBakeOutput(root / "a", syntheticResult(), a));
    ASSERT_TRUE(writeBakeOutput(root / "b", rb, b));
    for (const char* f : {"specular.ktx2", "irradiance.ktx2", "brdf_lut.ktx2"})
        EXPECT_EQ(slurp(root / "a" / f), slurp(root / "b" / f)) << f;
    const std::string ja = slurp(root / "a" / "ibl.json"), jb = slurp(root / "b" / "ibl.json");
    EXPECT_NE(ja, jb);  // the timings differ...
    const size_t cut = ja.find("\"timings\"");
    ASSERT_NE(cut, std::string::npos);
    EXPECT_EQ(ja.substr(0, cut), jb.substr(0, jb.find("\"timings\"")));  // ...and nothing before them
    EXPECT_EQ(ja.find(root.string()), std::string::npos) << "an absolute path leaked into ibl.json";
}

TEST(BakeOutput, ExrFilesCoverEveryFaceAndMip) {
    const fs::path dir = scratchDir("exr") / "out";
    BakeOutputInfo info = syntheticInfo();
    info.exr = true;
    const BakeResult r = syntheticResult();
    auto files = writeBakeOutput(dir, r, info);
    ASSERT_TRUE(files) << files.error();
    EXPECT_EQ(files->size(), 4u + 2 * 6 + 6 + 1);
    for (uint32_t m = 0; m < 2; ++m)
        for (uint32_t f = 0; f < 6; ++f)
            EXPECT_TRUE(fs::exists(dir / "exr" / ("specular_m" + std::to_string(m) + "_f" + std::to_string(f) + ".exr")));
    // Face 3 of mip 1 holds exactly the floats of the result (32-bit EXR).
    auto img = image::readImage(dir / "exr" / "specular_m1_f3.exr");
    ASSERT_TRUE(img) << img.error();
    ASSERT_EQ(img->image.width, 8u);
    const float* want = r.specular.levels[1].data() + 3 * 8 * 8 * 4;
    for (size_t p = 0; p < 64; ++p)
        for (size_t c = 0; c < 3; ++c) ASSERT_EQ(img->image.pixels[p * img->image.channels + c], want[p * 4 + c]);
    auto lut = image::readImage(dir / "exr" / "brdf_lut.exr");
    ASSERT_TRUE(lut) << lut.error();
    EXPECT_EQ(lut->image.at(5, 0, 1), r.lut[11]);  // G of texel (5, 0) = B
    EXPECT_TRUE(fs::exists(dir / "exr" / "irradiance_f5.exr"));
    const Json j = Json::parse(slurp(dir / "ibl.json"));
    EXPECT_EQ(j["exr"]["specular"], "exr/specular_m{mip}_f{face}.exr");
}

TEST(BakeOutput, LutOnlyWritesTheLutAndAManifestWithoutSource) {
    const fs::path dir = scratchDir("lutonly") / "out";
    BakeResult r;
    r.lutSize = 8;
    r.lut = syntheticResult().lut;
    BakeOutputInfo info;
    info.lutOnly = true;
    info.lutSize = 8;
    info.lutSamples = 16;
    auto files = writeBakeOutput(dir, r, info);
    ASSERT_TRUE(files) << files.error();
    EXPECT_EQ(*files, (std::vector<std::string>{"brdf_lut.ktx2", "ibl.json"}));
    auto loaded = loadBakeOutput(dir);
    ASSERT_TRUE(loaded) << loaded.error();
    EXPECT_TRUE(loaded->manifest.lutOnly);
    EXPECT_FALSE(loaded->manifest.specular);
    EXPECT_FALSE(loaded->manifest.source);
    EXPECT_TRUE(loaded->specular.levels.empty());
    EXPECT_EQ(loaded->lut.size(), 128u);
    EXPECT_TRUE(Json::parse(slurp(dir / "ibl.json"))["source"].is_null());
}

// --- readManifest / loadBakeOutput errors ---

struct Broken {
    const char* what;
    std::function<void(Json&)> edit;
    const char* expected;  // substring of the error after "PATH: "
};

TEST(ReadManifest, ErrorsNameTheFileAndTheJsonPath) {
    const fs::path dir = scratchDir("broken") / "out";
    ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), syntheticInfo()));
    const std::string good = slurp(dir / "ibl.json");
    const Broken cases[] = {
        {"no roughness", [](Json& j) { j["specular"].erase("roughness"); }, "/specular/roughness: missing"},
        {"roughness a string", [](Json& j) { j["specular"]["roughness"] = "0 1"; },
         "/specular/roughness: expected an array of numbers"},
        {"roughness with a string", [](Json& j) { j["specular"]["roughness"][1] = "1"; },
         "/specular/roughness: expected an array of numbers"},
        {"roughness too short", [](Json& j) { j["specular"]["roughness"] = {0.0}; },
         "/specular/roughness: has 1 values for 2 mips"},
        {"more mips than the size has", [](Json& j) { j["specular"]["mipCount"] = 33; },
         "/specular/mipCount: 33 mips do not fit size"},
        {"roughness falling", [](Json& j) { j["specular"]["roughness"] = {0.5, 0.25}; },
         "/specular/roughness: expected values from 0 to 1 in rising order, got 0.25 at 1"},
        {"roughness above 1", [](Json& j) { j["specular"]["roughness"][1] = 1.5; },
         "/specular/roughness: expected values from 0 to 1 in rising order, got 1.5 at 1"},
        {"roughness beyond a float", [](Json& j) { j["specular"]["roughness"][1] = 1e39; },
         "/specular/roughness: 1e+39 is outside the float range"},
        {"sh9 beyond a float", [](Json& j) { j["irradiance"]["sh9"][4][1] = -1e39; },
         "/irradiance/sh9: expected 9 [r, g, b] arrays of numbers (each within the float range)"},
        {"version 2", [](Json& j) { j["version"] = 2; }, "/version: unsupported version 2 (this Prism reads 1)"},
        {"version a string", [](Json& j) { j["version"] = "1"; }, "/version: expected an integer"},
        {"no specular", [](Json& j) { j.erase("specular"); }, "/specular: missing"},
        {"specular an array", [](Json& j) { j["specular"] = Json::array(); }, "/specular: expected an object"},
        {"negative size", [](Json& j) { j["irradiance"]["size"] = -4; },
         "/irradiance/size: expected a non-negative integer"},
        {"sh9 of 8", [](Json& j) { j["irradiance"]["sh9"].erase(8); },
         "/irradiance/sh9: expected 9 [r, g, b] arrays of numbers"},
        {"unknown format", [](Json& j) { j["specular"]["format"] = "R8_UNORM"; },
         "/specular/format: unknown format 'R8_UNORM'"},
        {"lut format", [](Json& j) { j["brdfLut"]["format"] = "R16G16B16A16_SFLOAT"; },
         "/brdfLut/format: expected R16G16_SFLOAT"},
        {"escaping file", [](Json& j) { j["brdfLut"]["file"] = "../brdf_lut.ktx2"; },
         "/brdfLut/file: expected a file name inside the bake directory"},
        {"missing file", [](Json& j) { j["irradiance"]["file"] = "nope.ktx2"; }, "/irradiance/file: "},
        {"not an object", [](Json& j) { j = Json::array({1, 2}); }, "/: expected an object"},
    };
    const std::string path = (dir / "ibl.json").string();
    for (const Broken& b : cases) {
        SCOPED_TRACE(b.what);
        Json j = Json::parse(good);
        b.edit(j);
        spit(dir / "ibl.json", j.dump(2));
        auto m = readManifest(dir / "ibl.json");
        ASSERT_FALSE(m);
        EXPECT_EQ(m.error().rfind(path + ": ", 0), 0u) << m.error();
        EXPECT_NE(m.error().find(b.expected), std::string::npos) << m.error();
        EXPECT_EQ(m.error().find('\n'), std::string::npos) << m.error();
    }
    spit(dir / "ibl.json", good.substr(0, good.size() / 2));
    auto truncated = readManifest(dir / "ibl.json");
    ASSERT_FALSE(truncated);
    EXPECT_NE(truncated.error().find(path + ": invalid JSON: line "), std::string::npos) << truncated.error();
    // A number beyond a double is refused by the parser itself (nlohmann throws out_of_range, not parse_error).
    spit(dir / "ibl.json", R"({"version": 1, "specular": {"roughness": [0, 1e999]}})");
    auto overflow = readManifest(dir / "ibl.json");
    ASSERT_FALSE(overflow);
    EXPECT_EQ(overflow.error(), path + ": invalid JSON: number 1e999 is out of range");
    auto missing = readManifest(dir / "none.json");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("none.json"), std::string::npos);
    // "nope.ktx2 does not exist" names the resolved file.
    spit(dir / "ibl.json", good);
    fs::remove(dir / "irradiance.ktx2");
    auto gone = readManifest(dir / "ibl.json");
    ASSERT_FALSE(gone);
    EXPECT_NE(gone.error().find("/irradiance/file: " + (dir / "irradiance.ktx2").string() + " does not exist"),
              std::string::npos)
        << gone.error();
    // A directory there is one, not a file that "does not exist" (irradiance.ktx2 is gone: its entry is the one).
    Json dot = Json::parse(good);
    dot["irradiance"]["file"] = ".";
    spit(dir / "ibl.json", dot.dump(2));
    auto directory = readManifest(dir / "ibl.json");
    ASSERT_FALSE(directory);
    EXPECT_EQ(directory.error(), path + ": /irradiance/file: " + (dir / ".").string() + " is a directory, not a file");
    // An image in the manifest's place is named as one (it had failed as JSON at line 1 column 1).
    ASSERT_TRUE(image::writeExr(dir / "ok.exr", image::Image(4, 2, 3, 1.0f)));
    auto exr = readManifest(dir / "ok.exr");
    ASSERT_FALSE(exr);
    EXPECT_EQ(exr.error(), (dir / "ok.exr").string() + ": is an EXR image, not an ibl.json manifest");
    spit(dir / "sky.hdr", "#?RADIANCE\n");
    auto hdr = readManifest(dir / "sky.hdr");
    ASSERT_FALSE(hdr);
    EXPECT_EQ(hdr.error(), (dir / "sky.hdr").string() + ": is an HDR image, not an ibl.json manifest");
}

// A hand-edited manifest whose object repeats a key: one warning naming the keys by JSON pointer, and the
// manifest loads as before (the last value of each); the file as written has no warning.
TEST(ReadManifest, KeysGivenTwiceAreOneWarningAndTheLastValueIsUsed) {
    const fs::path dir = scratchDir("twice") / "out";
    ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), syntheticInfo()));
    struct Warnings {
        std::vector<std::string> lines;
        log::Sink previous = log::setSink([this](log::Level level, std::string_view text) {
            if (level == log::Level::Warn) lines.emplace_back(text);
        });
        ~Warnings() { log::setSink(previous); }
    } captured;
    const std::vector<std::string>& warnings = captured.lines;
    auto good = readManifest(dir / "ibl.json");
    ASSERT_TRUE(good) << good.error();
    EXPECT_EQ(warnings, std::vector<std::string>{});
    std::string text = slurp(dir / "ibl.json");
    ASSERT_EQ(text.rfind("{", 0), 0u);
    text.insert(1, R"("generator": "hand-edited", )");
    const size_t specular = text.find(R"("specular": {)");
    ASSERT_NE(specular, std::string::npos);
    text.insert(specular + std::strlen(R"("specular": {)"), R"("mipCount": 99, )");
    spit(dir / "ibl.json", text);
    auto twice = readManifest(dir / "ibl.json");
    ASSERT_TRUE(twice) << twice.error();
    EXPECT_EQ(twice->generator, good->generator);
    ASSERT_TRUE(twice->specular && good->specular);
    EXPECT_EQ(twice->specular->mipCount, good->specular->mipCount);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], (dir / "ibl.json").string() +
                               ": keys given twice, the last value used: /generator, /specular/mipCount");
}

// The manifest of a bake made before the textures' hashes were recorded (or by hand): the same without them.
void dropHashes(const fs::path& manifest) {
    Json j = Json::parse(slurp(manifest));
    for (const char* product : {"specular", "irradiance", "brdfLut", "sheen", "sheenLut"})
        if (j.contains(product)) j[product].erase("hash");
    spit(manifest, j.dump(2));
}

// Each texture's bytes against the hash its manifest records: texels zeroed, or one byte changed, where every size
// still adds up, are a damaged file (they had been shaded as they were: a zeroed irradiance cube in the renderer's
// cache rendered at 5 dB from the right image, without a word). A malformed hash is an error of the manifest.
TEST(LoadBakeOutput, TexturesThatDoNotMatchTheirHashAreDamaged) {
    const fs::path dir = scratchDir("hashes") / "out";
    ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), syntheticInfo()));
    ASSERT_TRUE(loadBakeOutput(dir));
    const Json j = Json::parse(slurp(dir / "ibl.json"));
    for (const char* product : {"specular", "irradiance", "brdfLut"}) {
        ASSERT_TRUE(j[product].contains("hash")) << product;
        auto bytes = readFile(dir / j[product]["file"].get<std::string>());
        ASSERT_TRUE(bytes);
        EXPECT_EQ(j[product]["hash"], hex64(hash64(*bytes))) << product;
    }
    const std::string irradiance = slurp(dir / "irradiance.ktx2");
    std::string damaged = irradiance;
    damaged[damaged.size() - 3] ^= 0x01;  // a texel's byte: every header field still right
    spit(dir / "irradiance.ktx2", damaged);
    auto loaded = loadBakeOutput(dir);
    ASSERT_FALSE(loaded);
    EXPECT_EQ(loaded.error(),
              (dir / "irradiance.ktx2").string() + ": its bytes do not match the hash in the manifest (a damaged file)");
    spit(dir / "irradiance.ktx2", irradiance);
    ASSERT_TRUE(loadBakeOutput(dir));
    Json bad = j;
    bad["brdfLut"]["hash"] = "XYZ";
    spit(dir / "ibl.json", bad.dump(2));
    auto refused = loadBakeOutput(dir);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error(), (dir / "ibl.json").string() + ": /brdfLut/hash: expected 16 lowercase hex digits");
    // A manifest without hashes: loaded, the texture checked as before.
    dropHashes(dir / "ibl.json");
    EXPECT_TRUE(loadBakeOutput(dir));
}

TEST(LoadBakeOutput, TextureThatDisagreesWithTheManifestIsAnError) {
    const fs::path dir = scratchDir("disagree") / "out";
    ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), syntheticInfo()));
    fs::copy_file(dir / "irradiance.ktx2", dir / "specular.ktx2", fs::copy_options::overwrite_existing);
    auto loaded = loadBakeOutput(dir);
    ASSERT_FALSE(loaded);
    EXPECT_NE(loaded.error().find("specular.ktx2: its bytes do not match the hash"), std::string::npos) << loaded.error();
    dropHashes(dir / "ibl.json");  // the checks a manifest without hashes still gets
    loaded = loadBakeOutput(dir);
    ASSERT_FALSE(loaded);
    EXPECT_NE(loaded.error().find("specular.ktx2: 4x4, the manifest says 16x16"), std::string::npos) << loaded.error();
    spit(dir / "specular.ktx2", "KTX");
    loaded = loadBakeOutput(dir);
    ASSERT_FALSE(loaded);
    EXPECT_NE(loaded.error().find("specular.ktx2"), std::string::npos) << loaded.error();
}

// A NaN or an infinity in a bake's cube (a damaged file: no bake writes one) is an error naming the file, level and
// face, in each float format; it had been read as it was and shaded as a 65504 blotch.
TEST(LoadBakeOutput, NonFiniteTexelsAreAnError) {
    for (CubeFormat format : {CubeFormat::Rgba16f, CubeFormat::Rgba32f, CubeFormat::B10g11r11}) {
        SCOPED_TRACE(cubeFormatName(format));
        for (bool nan : {true, false}) {
            const fs::path dir = scratchDir("nonfinite") / (std::string(cubeFormatName(format)) + (nan ? "-nan" : "-inf"));
            BakeOutputInfo info = syntheticInfo();
            info.format = format;
            ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), info));
            auto t = image::readKtx2(dir / "specular.ktx2");
            ASSERT_TRUE(t) << t.error();
            // The first sample of face 2 of level 1: all ones in its exponent (and a mantissa bit for NaN).
            const size_t at = 2 * t->imageBytes(1);
            switch (format) {
                case CubeFormat::Rgba16f: {
                    const uint16_t bits = nan ? 0x7e00 : 0x7c00;
                    std::memcpy(&t->levels[1][at], &bits, 2);
                    break;
                }
                case CubeFormat::Rgba32f: {
                    const uint32_t bits = nan ? 0x7fc00000u : 0x7f800000u;
                    std::memcpy(&t->levels[1][at], &bits, 4);
                    break;
                }
                default: {  // B10G11R11: R's 11 bits are 5 exponent, 6 mantissa bits
                    uint32_t word;
                    std::memcpy(&word, &t->levels[1][at], 4);
                    word = (word & ~0x7ffu) | (0x1fu << 6) | (nan ? 1u : 0u);
                    std::memcpy(&t->levels[1][at], &word, 4);
                    break;
                }
            }
            ASSERT_TRUE(image::writeKtx2(dir / "specular.ktx2", *t));
            dropHashes(dir / "ibl.json");  // else the hash tells first
            auto loaded = loadBakeOutput(dir);
            ASSERT_FALSE(loaded);
            EXPECT_EQ(loaded.error(), (dir / "specular.ktx2").string() +
                                          ": level 1 face 2 holds 1 NaN or Inf samples (a damaged file)");
        }
    }
}

// --- Atomicity ---

TEST(BakeOutput, ReplacesAnExistingDirectoryWholesale) {
    const fs::path dir = scratchDir("replace") / "out";
    fs::create_directories(dir);
    ASSERT_TRUE(writeBakeOutput(dir, syntheticResult(), syntheticInfo()));  // an earlier bake, and what another
    spit(dir / "sheen_lut.ktx2", "old");                                     // (a --sheen one) left beside it
    spit(dir / "old.png", "old");
    auto files = writeBakeOutput(dir, syntheticResult(), syntheticInfo());
    ASSERT_TRUE(files) << files.error();
    EXPECT_FALSE(fs::exists(dir / "sheen_lut.ktx2"));
    EXPECT_FALSE(fs::exists(dir / "old.png"));
    EXPECT_TRUE(fs::exists(dir / "ibl.json"));
    EXPECT_TRUE(leftovers(dir).empty());
    // A trailing slash names the same directory.
    ASSERT_TRUE(writeBakeOutput(dir.string() + "/", syntheticResult(), syntheticInfo()));
    EXPECT_TRUE(leftovers(dir).empty());
}

TEST(BakeOutput, FailuresLeaveNoOutputAndNoTemporaries) {
    const fs::path root = scratchDir("failures");
    spit(root / "file.txt", "x");
    auto r = writeBakeOutput(root / "file.txt" / "out", syntheticResult(), syntheticInfo());
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("is not a directory"), std::string::npos) << r.error();
    r = writeBakeOutput(root / "no" / "out", syntheticResult(), syntheticInfo());
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("parent directory " + (root / "no").string() + " does not exist"), std::string::npos)
        << r.error();
    r = writeBakeOutput(root / "file.txt", syntheticResult(), syntheticInfo());
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("exists and is not a directory"), std::string::npos) << r.error();
    EXPECT_EQ(slurp(root / "file.txt"), "x");
    // A failure late in the write (the preview's directory is missing): the new directory is not left behind
    // and an existing one is kept.
    ASSERT_TRUE(writeBakeOutput(root / "out", syntheticResult(), syntheticInfo()));
    spit(root / "out" / "keep.png", "keep");
    BakeOutputInfo info = syntheticInfo();
    info.preview = root / "missing" / "p.png";
    r = writeBakeOutput(root / "out", syntheticResult(), info);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("p.png"), std::string::npos) << r.error();
    EXPECT_EQ(slurp(root / "out" / "keep.png"), "keep");
    EXPECT_TRUE(leftovers(root / "out").empty());
    // A result without a LUT is refused before anything is made.
    BakeResult empty;
    r = writeBakeOutput(root / "new", empty, syntheticInfo());
    ASSERT_FALSE(r);
    EXPECT_FALSE(fs::exists(root / "new"));
    EXPECT_TRUE(leftovers(root / "new").empty());
}

TEST(CheckOutputDirectory, AcceptsNewEmptyOrBakeDirectoriesOnly) {
    const fs::path root = scratchDir("check");
    EXPECT_TRUE(checkOutputDirectory(root / "new"));
    EXPECT_FALSE(fs::exists(root / "new"));  // the probe is removed again
    EXPECT_TRUE(leftovers(root / "new").empty());
    fs::create_directories(root / "existing");
    EXPECT_TRUE(checkOutputDirectory(root / "existing"));
    EXPECT_FALSE(checkOutputDirectory("."));
    EXPECT_FALSE(checkOutputDirectory(root / "a" / "b"));
    auto missingParent = checkOutputDirectory(root / "a" / "b");
    EXPECT_EQ(missingParent.error(), (root / "a" / "b").string() + ": parent directory " + (root / "a").string() +
                                         " does not exist");
    // A file where a directory of the path should be (PRISM_CACHE_DIR naming a file) is the cause named: it had
    // said that the directory below it does not exist.
    spit(root / "plain", "x");
    auto underFile = checkOutputDirectory(root / "plain" / "ibl" / "entry");
    ASSERT_FALSE(underFile);
    EXPECT_EQ(underFile.error(), (root / "plain" / "ibl" / "entry").string() + ": " + (root / "plain").string() +
                                     " is a file, not a directory");
    // Replaced whole, so only an empty directory or an earlier bake, never one that holds the input.
    fs::create_directories(root / "user");
    spit(root / "user" / "notes.txt", "keep");
    auto user = checkOutputDirectory(root / "user");
    ASSERT_FALSE(user);
    EXPECT_EQ(user.error(), (root / "user").string() +
                                ": exists and is not a bake directory (no ibl.json; give a new directory or an "
                                "earlier bake's)");
    // Only a manifest of this project's counts ("{}" had let the folder be wiped), beside only what bakes write.
    spit(root / "user" / "ibl.json", "{}");
    auto fake = checkOutputDirectory(root / "user");
    ASSERT_FALSE(fake);
    EXPECT_NE(fake.error().find(": exists and is not a bake directory (its ibl.json is not a prism manifest"),
              std::string::npos) << fake.error();
    spit(root / "user" / "ibl.json", R"({"version": 1, "generator": "prism-bake 0.1.0"})");
    auto noted = checkOutputDirectory(root / "user");
    ASSERT_FALSE(noted);
    EXPECT_NE(noted.error().find(": holds notes.txt, which no bake writes"), std::string::npos) << noted.error();
    fs::rename(root / "user" / "notes.txt", root / "notes.txt");
    fs::create_directories(root / "user" / "exr");
    spit(root / "user" / "exr" / "x.exr", "");
    spit(root / "user" / "preview.png", "");
    spit(root / "user" / "specular.ktx2", "");
    EXPECT_TRUE(checkOutputDirectory(root / "user"));
    fs::create_directories(root / "user" / "exr" / "sub");
    auto deep = checkOutputDirectory(root / "user");
    ASSERT_FALSE(deep);
    EXPECT_NE(deep.error().find(": holds exr/sub, which no bake writes"), std::string::npos) << deep.error();
    fs::remove(root / "user" / "exr" / "sub");
    EXPECT_TRUE(checkOutputDirectory(root / "user"));
    // A bake's own name as a link (to the user's file elsewhere) is no file a bake wrote: said as a link.
    fs::remove(root / "user" / "specular.ktx2");
    fs::create_symlink(root / "notes.txt", root / "user" / "specular.ktx2");
    auto linked = checkOutputDirectory(root / "user");
    ASSERT_FALSE(linked);
    EXPECT_NE(linked.error().find(": holds specular.ktx2 (a symbolic link), which no bake writes"), std::string::npos)
        << linked.error();
    fs::remove(root / "user" / "specular.ktx2");
    EXPECT_TRUE(checkOutputDirectory(root / "user"));
    EXPECT_TRUE(checkOutputDirectory(root / "user", root / "elsewhere.hdr"));
    EXPECT_TRUE(checkOutputDirectory(root / "user", root / "user-2" / "env.hdr"));  // a prefix of the name only
    auto holds = checkOutputDirectory(root / "user", root / "user" / "sub" / ".." / "env.hdr");
    ASSERT_FALSE(holds);
    EXPECT_NE(holds.error().find(": holds the input"), std::string::npos) << holds.error();
    fs::create_directory_symlink(root / "user", root / "link");
    auto link = checkOutputDirectory(root / "link");
    ASSERT_FALSE(link);
    EXPECT_EQ(link.error(), (root / "link").string() + ": is a symbolic link (give the directory it points to)");
    EXPECT_TRUE(fs::exists(root / "notes.txt"));
}

// --- Preview ---

float srgb(float x) { return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f; }

TEST(Preview, SheetHasOneRowPerMipPlusIrradianceAndLut) {
    const BakeResult r = syntheticResult();
    // cell 16, gap 2: 6 columns; rows = 2 specular mips + irradiance + LUT.
    EXPECT_EQ(previewSize(r), (std::pair<uint32_t, uint32_t>{6 * 16 + 7 * 2, 4 * 16 + 5 * 2}));
    const fs::path file = scratchDir("preview") / "sheet.png";
    ASSERT_TRUE(writePreview(file, r));
    auto img = image::readImage(file);
    ASSERT_TRUE(img) << img.error();
    EXPECT_EQ(img->image.width, 110u);
    EXPECT_EQ(img->image.height, 74u);
    EXPECT_EQ(img->image.channels, 3u);
    // The gap is dark grey; the LUT cell (row 3, column 0) shows A in red and B in green as stored.
    EXPECT_NEAR(img->image.at(0, 0, 0), 31 / 255.0f, 1e-6f);
    const uint32_t lutY = 2 + 3 * 18;
    EXPECT_NEAR(img->image.at(2, lutY, 0), 0.0f, 1e-6f);
    EXPECT_NEAR(img->image.at(2, lutY, 1), 63 / 255.0f, 1e-6f);  // B of texel 0 = 63/256
    EXPECT_NEAR(img->image.at(2 + 15, lutY, 0), 7 / 64.0f, 0.5f / 255);  // texel 7: A = 7/64
    EXPECT_FALSE(writePreview(scratchDir("preview") / "sheet.jpg", r));
}

TEST(Preview, ExposurePutsTheLogAverageLuminanceAtMiddleGrey) {
    BakeResult r = syntheticResult();
    for (auto& level : r.specular.levels) std::fill(level.begin(), level.end(), 40.0f);  // any constant
    for (auto& level : r.irradiance.levels) std::fill(level.begin(), level.end(), 40.0f);
    const image::Image sheet = previewImage(r);
    const float expected = srgb(0.18f / 1.18f);  // exposure 0.18 / mean, then Reinhard, then sRGB
    for (uint32_t row = 0; row < 3; ++row)
        for (uint32_t column = 0; column < 6; ++column)
            EXPECT_NEAR(sheet.at(2 + column * 18 + 5, 2 + row * 18 + 7, 1), expected, 1e-5f) << row << " " << column;
}

// A sun of a few texels does not black out the sheet: the key is the log-average luminance, which four texels
// of 1e6 in a sky of 0.5 move by 4% (the arithmetic mean had moved 5000x, the sky then drawn at 0-5/255).
TEST(Preview, ASmallSunDoesNotDarkenTheSheet) {
    BakeResult r = syntheticResult();
    for (auto& level : r.specular.levels) std::fill(level.begin(), level.end(), 0.5f);
    for (size_t t = 0; t < 4; ++t)
        for (size_t c = 0; c < 3; ++c) r.specular.levels[0][t * 4 + c] = 1e6f;  // face 0, row 0
    const image::Image sheet = previewImage(r);
    const float sky = sheet.at(2 + 1 * 18 + 5, 2 + 7, 1);  // face 1 of mip 0: sky alone
    EXPECT_GT(sky, srgb(0.16f / 1.16f));
    EXPECT_LT(sky, srgb(0.18f / 1.18f) + 1e-3f);
}

TEST(Preview, InsideTheOutputDirectoryItGoesIntoTheNewDirectory) {
    const fs::path dir = scratchDir("preview-inside") / "out";
    BakeOutputInfo info = syntheticInfo();
    info.preview = dir / "preview.png";
    auto files = writeBakeOutput(dir, syntheticResult(), info);
    ASSERT_TRUE(files) << files.error();
    EXPECT_TRUE(fs::exists(dir / "preview.png"));
    EXPECT_NE(std::find(files->begin(), files->end(), "preview.png"), files->end());
}

}  // namespace
}  // namespace prism::ibl

// --- Sheen (--sheen): optional products, absent from other manifests ---

namespace prism::ibl {
namespace {

BakeResult withSheen(BakeResult r) {
    r.sheen = test::syntheticCube(16, 2, 2.0f);
    r.sheenRoughness = {0.0f, 1.0f};
    r.sheenAlphas = {sheenAlpha(0.0f), sheenAlpha(1.0f)};
    r.sheenComputeSize = {16, 8};
    r.sheenSourceSize = {16, 16};
    r.sheenLutSize = 8;
    for (uint32_t i = 0; i < 64; ++i) {
        r.sheenLut.push_back(float(i) / 80.0f);
        r.sheenLut.push_back(float(63 - i) / 128.0f);
    }
    return r;
}

TEST(BakeOutput, SheenProductsRoundTripAndAreAbsentWithoutSheen) {
    const fs::path root = scratchDir("sheen");
    BakeOutputInfo info = syntheticInfo();
    info.sheen = true;
    info.exr = true;
    const BakeResult r = withSheen(syntheticResult());
    auto files = writeBakeOutput(root / "on", r, info);
    ASSERT_TRUE(files) << files.error();
    EXPECT_NE(std::find(files->begin(), files->end(), "sheen.ktx2"), files->end());
    EXPECT_NE(std::find(files->begin(), files->end(), "sheen_lut.ktx2"), files->end());
    EXPECT_NE(std::find(files->begin(), files->end(), "exr/sheen_m1_f5.exr"), files->end());
    EXPECT_NE(std::find(files->begin(), files->end(), "exr/sheen_lut.exr"), files->end());
    const Json j = Json::parse(slurp(root / "on" / "ibl.json"));
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["sheen"]["file"], "sheen.ktx2");
    EXPECT_EQ(j["sheen"]["format"], "R16G16B16A16_SFLOAT");
    EXPECT_EQ(j["sheen"]["size"], 16);
    EXPECT_EQ(j["sheen"]["mipCount"], 2);
    EXPECT_EQ(j["sheen"]["roughness"], Json::parse("[0.0, 1.0]"));
    EXPECT_EQ(j["sheen"]["alpha"], Json::parse("[0.07, 1.0]"));
    EXPECT_EQ(j["sheenLut"]["file"], "sheen_lut.ktx2");
    EXPECT_EQ(j["sheenLut"]["format"], "R16G16_SFLOAT");
    EXPECT_EQ(j["sheenLut"]["size"], 8);
    EXPECT_EQ(j["settings"]["sheen"], true);
    EXPECT_EQ(j["exr"]["sheen"], "exr/sheen_m{mip}_f{face}.exr");
    EXPECT_NE(j["conventions"]["sheenLut"].get<std::string>().find("G = E"), std::string::npos);

    auto loaded = loadBakeOutput(root / "on");
    ASSERT_TRUE(loaded) << loaded.error();
    ASSERT_TRUE(loaded->manifest.sheen && loaded->manifest.sheenLut);
    EXPECT_EQ(loaded->manifest.sheen->roughness, r.sheenRoughness);
    EXPECT_EQ(loaded->manifest.sheen->alpha, r.sheenAlphas);
    EXPECT_LE(compareCubes(r.sheen, loaded->sheen, CubeFormat::Rgba16f), 1.0 / 2048);
    ASSERT_EQ(loaded->sheenLutSize, 8u);
    ASSERT_EQ(loaded->sheenLut.size(), r.sheenLut.size());
    for (size_t i = 0; i < r.sheenLut.size(); ++i)
        ASSERT_EQ(loaded->sheenLut[i], image::halfToFloat(image::floatToHalf(r.sheenLut[i]))) << "sheen LUT value " << i;

    // Without --sheen: no sheen key anywhere, byte-identical to a bake that never had sheen data.
    ASSERT_TRUE(writeBakeOutput(root / "off", r, syntheticInfo()));
    ASSERT_TRUE(writeBakeOutput(root / "plain", syntheticResult(), syntheticInfo()));
    const std::string off = slurp(root / "off" / "ibl.json"), plain = slurp(root / "plain" / "ibl.json");
    EXPECT_EQ(off.find("sheen"), std::string::npos);
    EXPECT_EQ(off.substr(0, off.find("\"timings\"")), plain.substr(0, plain.find("\"timings\"")));
    EXPECT_FALSE(fs::exists(root / "off" / "sheen.ktx2"));
    auto old = loadBakeOutput(root / "plain");
    ASSERT_TRUE(old) << old.error();
    EXPECT_FALSE(old->manifest.sheen);
    EXPECT_TRUE(old->sheen.levels.empty() && old->sheenLut.empty());

    // --lut-only --sheen: the sheen LUT without a cube.
    BakeResult lut;
    lut.lutSize = 8;
    lut.lut = r.lut;
    lut.sheenLutSize = 8;
    lut.sheenLut = r.sheenLut;
    BakeOutputInfo lutInfo;
    lutInfo.lutOnly = lutInfo.sheen = true;
    lutInfo.lutSize = 8;
    auto lutFiles = writeBakeOutput(root / "lut", lut, lutInfo);
    ASSERT_TRUE(lutFiles) << lutFiles.error();
    EXPECT_EQ(*lutFiles, (std::vector<std::string>{"brdf_lut.ktx2", "ibl.json", "sheen_lut.ktx2"}));
    auto lutLoaded = loadBakeOutput(root / "lut");
    ASSERT_TRUE(lutLoaded) << lutLoaded.error();
    EXPECT_FALSE(lutLoaded->manifest.sheen);
    EXPECT_TRUE(lutLoaded->manifest.sheenLut);

    // A sheen key that is wrong is an error naming it.
    Json broken = j;
    broken["sheen"]["alpha"] = Json::parse("[0.07]");
    spit(root / "on" / "ibl.json", broken.dump());
    auto bad = readManifest(root / "on" / "ibl.json");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("/sheen/alpha: has 1 values for 2 mips"), std::string::npos) << bad.error();
}

TEST(Preview, SheenAddsOneRowPerSheenMipAndTheSheenLut) {
    const BakeResult plain = syntheticResult(), r = withSheen(syntheticResult());
    const auto [w0, h0] = previewSize(plain);
    const auto [w1, h1] = previewSize(r);
    EXPECT_EQ(w1, w0);
    const uint32_t cell = 16, gap = 2;
    EXPECT_EQ(h1, h0 + 2 * (cell + gap));
    const image::Image sheet = previewImage(r);
    // The sheen LUT sits in the second cell of the last row: its first texel's R is DFG(0) = 0, G = 63/128.
    const uint32_t x = gap + cell + gap, y = h1 - gap - cell;
    EXPECT_NEAR(sheet.at(x, y, 1), 63.0f / 128.0f, 1e-6);
}

// Every number in a good manifest with sheen (sizes, counts, roughness tables, SH9, timings), each replaced by
// values at the edges of its type: the load gives the textures or a one-line error naming the manifest or the
// texture at fault, and never crashes (the asan preset also checks for undefined behaviour, such as a shift by a
// mip count of 33).
TEST(LoadBakeOutput, EveryNumberAtItsEdgesLoadsOrIsAnError) {
    const fs::path dir = scratchDir("numbers") / "out";
    BakeOutputInfo info = syntheticInfo();
    info.sheen = true;
    ASSERT_TRUE(writeBakeOutput(dir, withSheen(syntheticResult()), info));
    const std::string good = slurp(dir / "ibl.json");
    const Json original = Json::parse(good);
    std::vector<Json::json_pointer> numbers;
    auto collect = [&](auto&& self, const Json& j, const Json::json_pointer& at) -> void {
        if (j.is_number()) numbers.push_back(at);
        else if (j.is_object()) for (auto it = j.begin(); it != j.end(); ++it) self(self, *it, at / it.key());
        else if (j.is_array()) for (size_t i = 0; i < j.size(); ++i) self(self, j[i], at / i);
    };
    collect(collect, original, Json::json_pointer());
    ASSERT_GT(numbers.size(), 30u);  // sizes, mip counts, roughness and sample tables, 27 SH9 values, ...
    const Json edges[] = {0, 1, 2, 31, 32, 33, 64, 65535, 4294967295u, 4294967296u, -1, -2147483648,
                          0.5, -0.5, 1e30, -1e30, 1e-30, 1e39, -1e39};
    size_t loaded = 0, refused = 0;
    for (const auto& at : numbers)
        for (const Json& v : edges) {
            Json j = original;
            j[at] = v;
            spit(dir / "ibl.json", j.dump(2));
            auto r = loadBakeOutput(dir);
            if (r) {
                ++loaded;
                continue;
            }
            ++refused;
            SCOPED_TRACE(at.to_string() + " = " + v.dump());
            EXPECT_EQ(r.error().rfind(dir.string() + "/", 0), 0u) << r.error();  // the manifest or a texture
            EXPECT_EQ(r.error().find('\n'), std::string::npos) << r.error();
        }
    std::printf("%zu numbers x %zu values: %zu loaded, %zu refused\n", numbers.size(), std::size(edges), loaded,
                refused);
    // One of them, spelled out: a sheen alpha of 0 (no Charlie distribution).
    Json zeroAlpha = original;
    zeroAlpha["sheen"]["alpha"][0] = 0;
    spit(dir / "ibl.json", zeroAlpha.dump(2));
    auto r = loadBakeOutput(dir);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("/sheen/alpha: expected values in (0, 1], got 0.0 at 0"), std::string::npos) << r.error();
    EXPECT_GT(refused, 0u);
    EXPECT_GT(loaded, 0u);  // timings and SH9 values are free
}

}  // namespace
}  // namespace prism::ibl
