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

}  // namespace prism::scene
