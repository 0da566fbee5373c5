// Parameterised IBL tests over environment files: the Debian blender-data HDRIs and a readable test name.
#pragma once
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>

namespace prism::test {

inline constexpr const char* kBlenderWorlds = "/usr/share/blender/datafiles/studiolights/world/";

// "…/studio.exr" -> "studio" (non-alphanumerics become '_', as gtest requires).
inline std::string envCaseName(const ::testing::TestParamInfo<std::string>& info) {
    std::string n = std::filesystem::path(info.param).stem().string();
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
}

}  // namespace prism::test
