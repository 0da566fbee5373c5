#include "passes/debug_views.h"

#include "shared/frame.h"

namespace prism::passes {
namespace {

// Indexed by the kDebug* value.
constexpr const char* kNames[] = {"none",      "base-color", "normal",         "roughness", "metallic",
                                  "occlusion", "emissive",   "depth",          "world-normal",
                                  "tangent-normal", "ibl-only", "direct-only", "shadow"};
static_assert(std::size(kNames) == gpu::kDebugViewCount, "one name per debug view of shaders/shared/frame.h");

}  // namespace

const char* debugViewName(uint32_t view) { return view < std::size(kNames) ? kNames[view] : "?"; }

bool parseDebugView(std::string_view name, uint32_t& view) {
    for (uint32_t i = 0; i < std::size(kNames); ++i)
        if (name == kNames[i]) {
            view = i;
            return true;
        }
    return false;
}

std::string debugViewList() {
    std::string s;
    for (const char* n : kNames) s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
}

uint32_t debugViewCount() { return uint32_t(std::size(kNames)); }

}  // namespace prism::passes
