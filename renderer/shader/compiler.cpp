#include "shader/compiler.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <mutex>
#include <sstream>

#include "core/files.h"

namespace prism::shader {

namespace {

// glslang keeps process-wide tables (built-in symbols); they must be set up exactly once, before any compile,
// from whichever thread gets there first (the hot-reload thread or the main one).
void initGlslang() {
    static std::once_flag once;
    std::call_once(once, [] { glslang::InitializeProcess(); });
}

EShLanguage toGlslang(Stage stage) {
    switch (stage) {
        case Stage::Vertex: return EShLangVertex;
        case Stage::Fragment: return EShLangFragment;
        case Stage::Compute: return EShLangCompute;
        case Stage::Geometry: return EShLangGeometry;
    }
    return EShLangCompute;
}

fs::path absoluteNormal(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::absolute(p, ec);
    return (ec ? p : a).lexically_normal();
}

Result<std::string> readText(const fs::path& path) {
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    return std::string(bytes->begin(), bytes->end());
}

// Resolves #include for glslang and records every file it reads. Names handed back to glslang are absolute
// normalised paths, so glslang's messages (and the includer argument of nested includes) carry real paths.
class Includer final : public glslang::TShader::Includer {
public:
    Includer(const std::vector<fs::path>& dirs, std::vector<fs::path>& files) : dirs_(dirs), files_(files) {}

    IncludeResult* includeLocal(const char* header, const char* includer, size_t depth) override {
        if (depth > kMaxDepth) return error("includes nested more than 32 deep (a cycle?)");
        const fs::path parent = fs::path(includer).parent_path();
        localMiss_.clear();
        if (!parent.empty()) {
            if (auto* r = tryOpen(parent / header)) return r;
            localMiss_ = header;
            localMissDir_ = parent;
        }
        return nullptr;  // glslang then calls includeSystem, which reports the miss
    }

    IncludeResult* includeSystem(const char* header, const char* /*includer*/, size_t depth) override {
        if (depth > kMaxDepth) return error("includes nested more than 32 deep (a cycle?)");
        for (const fs::path& dir : dirs_)
            if (auto* r = tryOpen(dir / header)) return r;
        std::string searched;
        if (localMiss_ == header) searched = localMissDir_.string();
        for (const fs::path& dir : dirs_) searched += (searched.empty() ? "" : ", ") + dir.string();
        return error(searched.empty() ? "cannot find the file (no include directories given)"
                                              : "cannot find the file (searched " + searched + ")");
    }

    void releaseInclude(IncludeResult* result) override {
        if (!result) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

private:
    static constexpr size_t kMaxDepth = 32;

    IncludeResult* tryOpen(const fs::path& candidate) {
        std::error_code ec;
        if (!fs::is_regular_file(candidate, ec)) return nullptr;
        const fs::path path = absoluteNormal(candidate);
        auto text = readText(path);
        if (!text) return error(text.error());
        if (std::find(files_.begin(), files_.end(), path) == files_.end()) files_.push_back(path);
        auto* data = new std::string(std::move(*text));
        return new IncludeResult(path.string(), data->data(), data->size(), data);
    }

    // An empty header name tells glslang the include failed; it then reports headerData as the message.
    // glslang appends " for header name: <name>" to it.
    IncludeResult* error(const std::string& why) {
        auto* data = new std::string(why);
        return new IncludeResult("", data->data(), data->size(), data);
    }

    const std::vector<fs::path>& dirs_;
    std::vector<fs::path>& files_;
    std::string localMiss_;
    fs::path localMissDir_;
};

bool isIdentifier(std::string_view s) {
    if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
    return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

Result<std::string> preamble(const fs::path& sourceName, const std::vector<std::string>& defines) {
    // glslang only honours #include with this extension on; enabling it here saves every shader the line.
    std::string text = "#extension GL_GOOGLE_include_directive : enable\n";
    for (const std::string& d : defines) {
        const size_t eq = d.find('=');
        const std::string name = d.substr(0, eq);
        if (!isIdentifier(name))
            return fail("%s: error: bad define '%s' (expected NAME or NAME=VALUE)", sourceName.c_str(), d.c_str());
        const std::string value = eq == std::string::npos ? "1" : d.substr(eq + 1);
        if (value.find('\n') != std::string::npos)
            return fail("%s: error: define '%s' has a newline in its value", sourceName.c_str(), name.c_str());
        text += "#define " + name + " " + value + "\n";
    }
    return text;
}

// glslang's log lines are "ERROR: <file>:<line>: <message>" (or WARNING); we write compiler-style
// "<file>:<line>: error: <message>". Lines without a location (link errors) get the top-level file; the
// closing "N compilation errors" summary is dropped.
struct Diagnostics {
    std::string errors, warnings;
};

// Splits "<file>:<line>: <text>" at the first ":<digits>: " (file names are ours: absolute paths).
bool splitLocation(std::string_view s, std::string_view& file, std::string_view& line, std::string_view& text) {
    for (size_t colon = s.find(':'); colon != std::string_view::npos; colon = s.find(':', colon + 1)) {
        size_t end = colon + 1;
        while (end < s.size() && std::isdigit(static_cast<unsigned char>(s[end]))) ++end;
        if (end > colon + 1 && s.substr(end, 2) == ": ") {
            file = s.substr(0, colon);
            line = s.substr(colon + 1, end - colon - 1);
            text = s.substr(end + 2);
            return !file.empty();
        }
    }
    return false;
}

Diagnostics mapLog(const std::string& log, const std::string& fallbackFile) {
    Diagnostics out;
    std::istringstream in(log);
    std::string raw;
    while (std::getline(in, raw)) {
        while (!raw.empty() && (raw.back() == '\r' || raw.back() == ' ')) raw.pop_back();
        std::string_view line = raw;
        if (line.empty()) continue;
        bool isError = true;
        if (line.rfind("ERROR: ", 0) == 0) line.remove_prefix(7);
        else if (line.rfind("WARNING: ", 0) == 0) line.remove_prefix(9), isError = false;
        if (isError && line.find(" compilation error") != std::string_view::npos &&
            line.find("No code generated") != std::string_view::npos)
            continue;  // glslang's closing summary
        std::string_view file, lineNo, text;
        std::string where;
        if (splitLocation(line, file, lineNo, text)) {
            where = std::string(file) + ":" + std::string(lineNo);
            // glslang writes "'<token>' : <text>"; an empty token only adds noise.
            if (text.rfind("'' :", 0) == 0) text.remove_prefix(4);
            while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
            if (isError && text == "compilation terminated") continue;  // follows a real error
        } else {
            where = fallbackFile;  // link errors carry no location
            text = line;
        }
        (isError ? out.errors : out.warnings) += where + (isError ? ": error: " : ": warning: ") + std::string(text) + "\n";
    }
    return out;
}

std::string chomp(std::string s) {
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
}

Result<CompiledShader> compile(const std::string& source, const fs::path& name, Stage stage,
                               const CompileOptions& options, std::vector<fs::path> files) {
    initGlslang();
    auto pre = preamble(name, options.defines);
    if (!pre) return std::move(pre).takeError();

    const EShLanguage lang = toGlslang(stage);
    glslang::TShader shader(lang);
    const std::string nameText = name.string();
    const char* strings[] = {source.c_str()};
    const int lengths[] = {static_cast<int>(source.size())};
    const char* names[] = {nameText.c_str()};
    shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
    shader.setPreamble(pre->c_str());
    shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
    shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
    shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
    auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
    if (options.debugInfo) {
        messages = static_cast<EShMessages>(messages | EShMsgDebugInfo);
        shader.setDebugInfo(true);
    }

    std::vector<fs::path> dirs;
    for (const fs::path& d : options.includeDirs) dirs.push_back(absoluteNormal(d));
    Includer includer(dirs, files);
    Diagnostics diag;
    if (!shader.parse(GetDefaultResources(), 460, ENoProfile, false, false, messages, includer)) {
        diag = mapLog(shader.getInfoLog(), nameText);
        if (diag.errors.empty()) diag.errors = nameText + ": error: compilation failed\n";
        return fail("%s", chomp(diag.errors).c_str());
    }
    diag = mapLog(shader.getInfoLog(), nameText);

    glslang::TProgram program;
    program.addShader(&shader);
    if (!program.link(messages)) {
        Diagnostics link = mapLog(program.getInfoLog(), nameText);
        if (link.errors.empty()) link.errors = nameText + ": error: link failed\n";
        return fail("%s", chomp(link.errors).c_str());
    }

    CompiledShader out;
    glslang::SpvOptions spv;
    spv.generateDebugInfo = options.debugInfo;
    spv.disableOptimizer = true;  // lavapipe's JIT optimises anyway; unoptimised SPIR-V keeps reflection names
    spv.validate = true;          // SPIRV-Tools validator: catch bad modules here, not in the driver
    spv::SpvBuildLogger logger;
    glslang::GlslangToSpv(*program.getIntermediate(lang), out.spirv, &logger, &spv);
    const std::string spvLog = logger.getAllMessages();
    if (spvLog.find("error") != std::string::npos) {
        std::string text;
        std::istringstream in(spvLog);
        for (std::string line; std::getline(in, line);)
            if (!line.empty()) text += nameText + ": error: SPIR-V: " + line + "\n";
        return fail("%s", chomp(text).c_str());
    }
    if (out.spirv.empty()) return fail("%s: error: glslang produced no SPIR-V", nameText.c_str());
    out.files = std::move(files);
    out.warnings = chomp(diag.warnings);
    out.source = nameText;
    return out;
}

}  // namespace

std::optional<Stage> stageFromPath(const fs::path& path) {
    const std::string ext = path.extension().string();
    if (ext == ".vert") return Stage::Vertex;
    if (ext == ".frag") return Stage::Fragment;
    if (ext == ".comp") return Stage::Compute;
    if (ext == ".geom") return Stage::Geometry;
    return std::nullopt;
}

const char* stageName(Stage stage) {
    switch (stage) {
        case Stage::Vertex: return "vertex";
        case Stage::Fragment: return "fragment";
        case Stage::Compute: return "compute";
        case Stage::Geometry: return "geometry";
    }
    return "?";
}

Result<CompiledShader> compileFile(const fs::path& path, const CompileOptions& options) {
    const fs::path abs = absoluteNormal(path);
    std::optional<Stage> stage = options.stage ? options.stage : stageFromPath(abs);
    if (!stage)
        return fail("%s: error: unknown shader stage (use .vert .frag .comp .geom or give the stage)", abs.c_str());
    auto text = readText(abs);
    if (!text) return std::move(text).takeError();
    return compile(*text, abs, *stage, options, {abs});
}

Result<CompiledShader> compileSource(std::string_view source, const fs::path& sourceName, Stage stage,
                                     const CompileOptions& options) {
    // A bare name ("inline.comp") stays as given: it has no folder to search, and is not made absolute so that
    // it is not mistaken for a file in the working directory.
    const fs::path name = sourceName.has_parent_path() ? absoluteNormal(sourceName) : sourceName;
    return compile(std::string(source), name.empty() ? fs::path("<source>") : name, stage, options, {});
}

}  // namespace prism::shader
