#include "scene/scene.h"

namespace prism::scene {

namespace {
constexpr ToneMapper kToneMappers[] = {ToneMapper::Aces, ToneMapper::KhronosNeutral, ToneMapper::Agx,
                                       ToneMapper::Reinhard, ToneMapper::None};
}

const char* toneMapperName(ToneMapper t) {
    switch (t) {
        case ToneMapper::Aces: return "aces";
        case ToneMapper::KhronosNeutral: return "khronos-neutral";
        case ToneMapper::Agx: return "agx";
        case ToneMapper::Reinhard: return "reinhard";
        case ToneMapper::None: return "none";
    }
    return "?";
}

bool parseToneMapper(const std::string& name, ToneMapper& out) {
    for (ToneMapper t : kToneMappers)
        if (name == toneMapperName(t)) {
            out = t;
            return true;
        }
    return false;
}

std::vector<fs::path> Scene::inputs() const {
    std::vector<fs::path> out;
    if (!file.empty()) out.push_back(file);
    out.insert(out.end(), model.sourceFiles.begin(), model.sourceFiles.end());
    if (environment.source == EnvironmentSource::Hdr) out.push_back(environment.file);
    return out;
}

fs::path inputAt(const Scene& scene, const fs::path& output) {
    for (const fs::path& in : scene.inputs()) {
        std::error_code ec;  // a missing output is no input
        if (fs::equivalent(output, in, ec) && !ec) return in;
    }
    return {};
}

}  // namespace prism::scene
