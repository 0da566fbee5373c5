// Lookup over the generated table. Compiled into prism_shaders (beside the table), not prism_shader.
#include "shader/embedded.h"

#include <algorithm>
#include <cstdlib>

namespace prism::shader {

std::span<const uint32_t> embedded(std::string_view name) {
    const auto table = detail::embeddedTable();
    auto it = std::lower_bound(table.begin(), table.end(), name,
                               [](const EmbeddedShader* s, std::string_view n) { return std::string_view(s->name) < n; });
    if (it == table.end() || std::string_view((*it)->name) != name) return {};
    return {(*it)->words, (*it)->wordCount};
}

std::vector<std::string_view> embeddedNames() {
    std::vector<std::string_view> names;
    for (const EmbeddedShader* s : detail::embeddedTable()) names.emplace_back(s->name);
    return names;
}

Result<CompiledShader> loadShader(std::string_view name, const std::filesystem::path& sourceDir) {
    std::filesystem::path dir = sourceDir;
    if (dir.empty())
        if (const char* env = std::getenv("PRISM_SHADER_DIR"); env && *env) dir = env;
    if (!dir.empty()) {
        CompileOptions options;
        options.includeDirs = {dir};  // the same include root the build uses (shaders/)
        return compileFile(dir / name, options);
    }
    const auto words = embedded(name);
    if (words.empty())
        return fail("shader '%.*s': not embedded (add it to shaders/CMakeLists.txt)", int(name.size()), name.data());
    CompiledShader out;
    out.spirv.assign(words.begin(), words.end());
    out.source = name;
    return out;
}

}  // namespace prism::shader
