// GLSL -> SPIR-V (Vulkan 1.3, SPIR-V 1.6) with the glslang library. Used at build time by prism-shaderc and at
// run time for hot reload, so it needs nothing but the source tree: `#include "..."` is resolved beside the
// including file, then in CompileOptions::includeDirs (usually the repo's shaders/ folder, so that
// "shared/foo.h" and "lib/brdf.glsl" work); `#include <...>` searches includeDirs only.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace prism::shader {

namespace fs = std::filesystem;

enum class Stage { Vertex, Fragment, Compute, Geometry };

// Stage from the file extension: .vert .frag .comp .geom; nullopt for anything else.
std::optional<Stage> stageFromPath(const fs::path& path);
const char* stageName(Stage stage);  // "vertex", "fragment", "compute", "geometry"

struct CompileOptions {
    std::optional<Stage> stage;          // default: from the file extension (compileFile)
    std::vector<fs::path> includeDirs;   // searched after the including file's own folder
    std::vector<std::string> defines;    // "NAME=VALUE", or "NAME" (= 1), as with -D
    bool debugInfo = false;              // OpLine/OpSource (for RenderDoc); changes the words
};

struct CompiledShader {
    std::vector<uint32_t> spirv;    // the module's words
    std::vector<fs::path> files;    // every file read, absolute: the source first, then includes (no repeats)
    std::string warnings;           // "FILE:LINE: warning: ..." lines, empty if none
    std::string source;             // how errors name the source (the path as given, or the source name)
};

// Compiles a file. Errors: one message of "FILE:LINE: error: ..." lines naming the file the problem is in
// (an included file where that is the case), or "FILE: ..." for unreadable files and link errors.
Result<CompiledShader> compileFile(const fs::path& path, const CompileOptions& options = {});

// Compiles source text. `sourceName` names it in errors and, where it has a folder, is where local includes
// are looked for first; `files` lists only the includes read (the source itself is no file).
Result<CompiledShader> compileSource(std::string_view source, const fs::path& sourceName, Stage stage,
                                     const CompileOptions& options = {});

}  // namespace prism::shader
