// Helpers shared by the scene tests: a scratch directory per test, files written into it, log capture, and a
// fake glTF importer (the scene-file tests must not depend on the glTF importer or on glTF files).
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/log.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

namespace prism::scene::test {

namespace fs = std::filesystem;

// build/.../scratch/scene/<suite>.<test>-<pid>, emptied first, removed afterwards.
class ScratchDir {
public:
    ScratchDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = fs::path(PRISM_BINARY_DIR) / "scratch" / "scene" /
                (std::string(info->test_suite_name()) + "." + info->name() + "-" + std::to_string(::getpid()));
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }
    // Writes `text` to path()/name (creating directories) and returns the full path.
    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path p = path_ / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }

private:
    fs::path path_;
};

// Collects warnings and errors while alive.
class LogCapture {
public:
    LogCapture() {
        previous_ = log::setSink([this](log::Level level, std::string_view text) {
            if (level >= log::Level::Warn) messages.emplace_back(text);
        });
    }
    ~LogCapture() { log::setSink(previous_); }
    std::vector<std::string> messages;

private:
    log::Sink previous_;
};

// Stands in for importGltf: a unit sphere (radius 0.5) with two cameras ("front" on +Z, "side" on +X, fov 30
// degrees) and one point light; records the paths it was asked for.
struct FakeGltf {
    std::vector<fs::path> calls;
    float sideAspect = 0;  // the "side" camera's aspectRatio (0: the image's)
    bool sideOrthographic = false;  // "side" orthographic, ymag 2, instead of perspective
    std::string sideName = "side";
    LoadOptions options() {
        LoadOptions o;
        o.importModel = [this](const fs::path& path) -> Result<Model> {
            calls.push_back(path);
            Model m = makeSphere(0.5f, 16);
            Camera front;
            front.name = "front";
            front.yfov = glm::radians(30.0f);
            front.world[3] = glm::vec4(0, 0, 5, 1);
            Camera side = front;
            side.name = sideName;
            side.aspectRatio = sideAspect;
            if (sideOrthographic) {
                side.projection = Projection::Orthographic;
                side.ymag = 2.0f;
                side.xmag = 2.0f;
                side.zfar = 100.0f;
            }
            side.world = glm::mat4(glm::vec4(0, 0, -1, 0), glm::vec4(0, 1, 0, 0), glm::vec4(1, 0, 0, 0),
                                   glm::vec4(5, 0, 0, 1));
            m.cameras = {front, side};
            Light l;
            l.name = "gltf light";
            l.type = LightType::Point;
            l.intensity = 7;
            m.lights.push_back(l);
            return m;
        };
        return o;
    }
};

}  // namespace prism::scene::test
