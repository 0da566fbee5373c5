// The on-disk form of a bake: a directory with ibl.json (the manifest) and KTX2 files, written atomically, and
// its reader for the renderer and the tests.
//
//   DIR/ibl.json          version 1: source file + content hash, conventions, per product the file, format,
//                         size, mips, roughness per mip, SH9, bake settings, timings
//   DIR/specular.ktx2     cube, mip chain, the chosen format (default R16G16B16A16_SFLOAT)
//   DIR/irradiance.ktx2   cube, one level, the chosen format
//   DIR/brdf_lut.ktx2     2D, R16G16_SFLOAT always (R = A scale, G = B bias)
//   DIR/sheen.ktx2        (--sheen) cube, mip chain like specular, the chosen format: Charlie-prefiltered radiance
//   DIR/sheen_lut.ktx2    (--sheen) 2D, R16G16_SFLOAT (R = DFG with Ashikhmin V, G = E with Estevez-Kulla V)
//   DIR/exr/...           with OutputOptions::exr: every face of every mip as float EXR, for inspection
//
// Determinism: with the same input and options every byte of the directory is the same, except the "timings"
// object of ibl.json (no dates, no absolute paths: the source is stored as given, plus its hash).
// Atomicity: the directory is built as DIR.tmp-PID beside DIR and renamed to DIR; an existing DIR is moved aside
// first and removed after the rename. On any error nothing of the new output remains.
#pragma once
#include <vulkan/vulkan_core.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/files.h"
#include "core/result.h"
#include "ibl/bake.h"
#include "image/ktx2.h"

namespace prism::ibl {

inline constexpr int kManifestVersion = 1;
inline constexpr const char* kManifestFile = "ibl.json";
inline constexpr const char* kSpecularFile = "specular.ktx2";
inline constexpr const char* kIrradianceFile = "irradiance.ktx2";
inline constexpr const char* kBrdfLutFile = "brdf_lut.ktx2";
inline constexpr VkFormat kBrdfLutFormat = VK_FORMAT_R16G16_SFLOAT;
inline constexpr const char* kSheenFile = "sheen.ktx2";
inline constexpr const char* kSheenLutFile = "sheen_lut.ktx2";
inline constexpr VkFormat kSheenLutFormat = VK_FORMAT_R16G16_SFLOAT;

// Storage formats for the specular and irradiance cubes (the --format names).
enum class CubeFormat { Rgba16f, Rgba32f, Rgb9e5, B10g11r11 };
const char* cubeFormatName(CubeFormat format);                     // "rgba16f", ...
std::optional<CubeFormat> parseCubeFormat(std::string_view name);  // the names above
VkFormat vkFormat(CubeFormat format);                              // R16G16B16A16_SFLOAT, ...
float cubeFormatMax(CubeFormat format);  // the largest value every channel holds (65504, FLT_MAX, ...); more saturates

struct BakeOutputInfo {
    std::string generator = "prism-bake";  // "prism-bake 0.1.0": manifest "generator" and the KTXwriter key
    // Source (empty file for --lut-only).
    std::string sourceFile;  // as the user gave it: never made absolute (determinism across directories)
    std::string sourceHash;  // hex64(hash64(file bytes))
    uint32_t sourceWidth = 0, sourceHeight = 0;
    uint64_t sourceBadPixels = 0;  // input samples clamped (image::kBadPixelRule); written when not 0
    std::string sourceKind;  // "equirect" or "cube" (a KTX2 cube resampled to an equirect before the bake)
    // Settings actually used (defaults resolved), for the manifest's "settings".
    uint32_t specularSize = 0, irradianceSize = 0, lutSize = 0, lutSamples = 0;
    float rotationDegrees = 0;
    bool lutOnly = false;
    bool sheen = false;  // the manifest says so (settings.sheen) only when set: default manifests are unchanged
    // Output options.
    CubeFormat format = CubeFormat::Rgba16f;
    bool exr = false;
    fs::path preview;  // empty: none. A path inside DIR is written into the new directory.
    // Timings: wall time of everything before writing (read + bake); the write itself is measured inside.
    double wallMs = 0;
};

// Checks, before any GPU work, that DIR can be produced: its parent is an existing writable directory and DIR
// is new, empty or an earlier bake (an ibl.json that prism wrote, beside only files bakes write), neither a
// symbolic link nor a non-directory, and does not hold `input` (the environment baked). Probes by creating and
// removing DIR.tmp-PID. Messages name DIR.
Status checkOutputDirectory(const fs::path& dir, const fs::path& input = {});

// A preview path the bake can write: outside DIR, or directly in it (a sub-folder of DIR is replaced with it).
// Messages name the preview.
Status checkPreviewPath(const fs::path& dir, const fs::path& preview);

// Writes the whole directory atomically (see above). Returns the files written, relative to DIR, sorted
// (the preview as given when it lies outside DIR).
Result<std::vector<std::string>> writeBakeOutput(const fs::path& dir, const BakeResult& result,
                                                 const BakeOutputInfo& info);

// ibl.json, parsed and validated (required keys and types, sizes consistent, files present).
struct Manifest {
    int version = 0;
    std::string generator;
    bool lutOnly = false;
    struct Source {
        std::string file, hash;
        uint32_t width = 0, height = 0;
        uint32_t badPixels = 0;  // optional key: 0 when absent (saturates at UINT32_MAX)
    };
    std::optional<Source> source;  // absent for --lut-only
    struct Specular {
        fs::path file;     // absolute or relative to the current directory (manifest dir / name)
        std::string hash;  // hex64(hash64) of the file's bytes; empty: not recorded (an older bake)
        VkFormat format = VK_FORMAT_UNDEFINED;
        uint32_t size = 0, mipCount = 0;
        std::vector<float> roughness;
        std::vector<uint32_t> samplesPerMip;
    };
    std::optional<Specular> specular;  // present unless lutOnly
    struct Irradiance {
        fs::path file;
        std::string hash;
        VkFormat format = VK_FORMAT_UNDEFINED;
        uint32_t size = 0;
        std::array<std::array<float, 3>, 9> sh9{};
    };
    std::optional<Irradiance> irradiance;  // present unless lutOnly
    struct BrdfLut {
        fs::path file;
        std::string hash;
        VkFormat format = VK_FORMAT_UNDEFINED;
        uint32_t size = 0, samples = 0;
    } brdfLut;
    // Optional (--sheen; absent in other manifests, which stay version 1).
    struct Sheen {
        fs::path file;
        std::string hash;
        VkFormat format = VK_FORMAT_UNDEFINED;
        uint32_t size = 0, mipCount = 0;
        std::vector<float> roughness;  // sheen roughness per mip
        std::vector<float> alpha;      // Charlie alpha per mip, max(roughness^2, 0.07)
    };
    std::optional<Sheen> sheen;  // present with --sheen unless lutOnly
    struct SheenLut {
        fs::path file;
        std::string hash;
        VkFormat format = VK_FORMAT_UNDEFINED;
        uint32_t size = 0;
    };
    std::optional<SheenLut> sheenLut;  // present with --sheen
};

// Errors: "PATH: /json/pointer: problem", e.g. "out/ibl.json: /specular/roughness: expected an array of numbers".
// Keys an object gives twice are one warning ("PATH: keys given twice, the last value used: /generator"), and
// the last value is used.
Result<Manifest> readManifest(const fs::path& path);

// A bake directory read back into memory (float RGBA cubes as in BakeResult; formats without alpha give 1).
struct LoadedIbl {
    Manifest manifest;
    CubeMips specular;    // empty when lutOnly
    CubeMips irradiance;  // empty when lutOnly
    uint32_t lutSize = 0;
    std::vector<float> lut;  // lutSize^2 (A, B) pairs, row 0 = roughness at the first texel centre
    CubeMips sheen;          // empty without manifest.sheen
    uint32_t sheenLutSize = 0;
    std::vector<float> sheenLut;  // sheenLutSize^2 (DFG, E) pairs; empty without manifest.sheenLut
};

// One texture of a bake directory, checked against what the manifest says about it (its bytes' hash where the
// manifest records one, format, size, faces, levels): errors name the file. For readers that want the stored
// texels (gpu/ uploads half floats without a round trip).
Result<image::Ktx2Texture> readManifestTexture(const fs::path& file, VkFormat format, uint32_t faces, uint32_t size,
                                               uint32_t levels, const std::string& hash = {});

// Reads DIR/ibl.json and its KTX2 files; each texture must match the manifest (format, size, faces, mips).
Result<LoadedIbl> loadBakeOutput(const fs::path& dir);

}  // namespace prism::ibl
